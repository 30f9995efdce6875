"""Issue 14's reproducers: each gives ProbLog's answer or one clear error line (exit 1, no traceback)."""

from __future__ import annotations

import contextlib
import json
import os
import subprocess
import sys
from itertools import combinations
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from itl.cli import main
from itl.errors import ItlError
from itl.logic.quantifiers import Quantifier
from itl.logic.semantics import (
    ReferentLimit,
    first_referent_set,
    is_referent_set,
    referent_count,
    referent_sets,
)

SCENE = str(Path(__file__).parent / "data" / "scene_small.json")
ITL = [sys.executable, "-c", "import sys; from itl.cli import main; sys.exit(main())"]


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(capsys, argv: list[str], fragment: str) -> str:
    code, _, err = run(capsys, *argv)
    assert code == 1, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert fragment in lines[0], lines[0]
    return lines[0]


def problog_marginals(text: str) -> dict[str, float]:
    from problog import get_evaluatable
    from problog.program import PrologString

    return {str(k): float(v) for k, v in get_evaluatable("sdd").create_from(PrologString(text)).evaluate().items()}


# -- E1-E6: itl infer ------------------------------------------------------------------------------
@pytest.mark.parametrize("text", [
    "0.3::a. 0.4::a. query(a).",  # E1
    "0.3::a. a :- b. 0.5::b. query(a).",
    "0.3::a; 0.4::b. 0.5::a. query(a).",
    "0.6::a; 0.5::b. query(a).",  # E3, one member grounded: ProbLog answers
])
def test_infer_gives_problogs_answer(capsys, tmp_path, text: str) -> None:
    prog = tmp_path / "p.pl"
    prog.write_text(text + "\n")
    code, out, _ = run(capsys, "infer", str(prog), "--format", "json")
    assert code == 0
    got, ref = json.loads(out), problog_marginals(text)
    assert got.keys() == ref.keys()
    assert all(got[q] == pytest.approx(p, abs=1e-12) for q, p in ref.items())


@pytest.mark.parametrize("text, fragment", [
    ("1.5::a. query(a).", "probability 1.5 of a is not in [0, 1] (line 1, column 1)"),  # E2
    ("-0.2::a. query(a).", "probability -0.2 of a is not in [0, 1]"),
    ("0.6::a; 0.5::b. query(a). query(b).", "annotated disjunction weights sum to 1.1 > 1 (members a, b)"),  # E3
    ("t(0.3)::b. query(b).", "non-numeric probability t(0.3) of b (line 1, column 1): Unknown function 't'/1"),  # E4
    ("z. evidence(z,false).", "no model is left after evidence(z, false)"),  # E6
    ("0.0::a. evidence(a,true). query(a).", "evidence(a, true) has probability zero"),
    ("a :- " + ", ".join(["b"] * 20000) + ".\nb.\nquery(a).", "nested too deeply"),
])
def test_infer_bad_programs_one_line(capsys, tmp_path, text: str, fragment: str) -> None:
    prog = tmp_path / "p.pl"
    prog.write_text(text + "\n")
    one_line_error(capsys, ["infer", str(prog)], fragment)


@pytest.mark.parametrize("text", ["a. query(a).", ""])
def test_mpe_without_probabilistic_atoms(capsys, tmp_path, text: str) -> None:  # E5: as `problog mpe`
    prog = tmp_path / "p.pl"
    prog.write_text(text)
    code, out, _ = run(capsys, "infer", str(prog), "--mpe", "--format", "json")
    assert code == 0 and json.loads(out) == {"assignment": {}, "probability": 1.0, "conditional": 1.0}  # exact: an empty world's probability is the empty product


def test_map_assignment_without_vocabulary() -> None:
    from itl.belief import Belief

    assert Belief(["o1", "o2"], np.eye(2)).map_assignment() == {}


# -- files: size, encoding, nesting ------------------------------------------------------------
def test_non_utf8_inputs(capsys, tmp_path) -> None:
    prog = tmp_path / "p.pl"
    prog.write_bytes(b"\xff\xfe0.3::a.\n")
    one_line_error(capsys, ["infer", str(prog)], "not UTF-8 text (byte 0xff at line 1, column 1)")
    scene = tmp_path / "s.json"
    scene.write_bytes(b'{"objects": ["o\xe9"]}')
    one_line_error(capsys, ["refer", "--scene", str(scene), "a red cube"], "not UTF-8 text (byte 0xe9")


def test_endless_scene_is_capped() -> None:
    proc = subprocess.run([*ITL, "refer", "--scene", "/dev/zero", "a red cube"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1 and "larger than the input limit of 64 MiB" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_deep_json_scene(capsys, tmp_path) -> None:
    scene = tmp_path / "deep.json"
    scene.write_text("[" * 100_000)
    one_line_error(capsys, ["refer", "--scene", str(scene), "a red cube"], "JSON nested more than 100 levels deep")


@pytest.mark.parametrize("lf", [
    "<_a_q x. " + "(" * 200 + "red(x)" + ")" * 200 + ">",
    "<_a_q x. " + "~" * 800 + "red(x)>",
])
def test_deep_lf(capsys, lf: str) -> None:
    one_line_error(capsys, ["refer", "--scene", SCENE, "--lf", lf], "nested more than 100 levels deep")


def test_unexpected_errors_are_one_line_unless_debugging(capsys, monkeypatch) -> None:
    import itl.cli.refer_cmd as refer_cmd

    def boom(_args):
        raise RuntimeError("something unforeseen\nsecond line")

    monkeypatch.setattr(refer_cmd, "run", boom)
    line = one_line_error(capsys, ["refer", "--scene", SCENE, "a red cube"], "internal error: RuntimeError")
    assert "something unforeseen" in line and "ITL_DEBUG" in line
    monkeypatch.setenv("ITL_DEBUG", "1")
    with pytest.raises(RuntimeError):
        main(["refer", "--scene", SCENE, "a red cube"])


# -- referents: limits and counts -------------------------------------------------------------
def _scene(tmp_path: Path, n: int) -> str:
    objs = [f"o{i}" for i in range(1, n + 1)]
    path = tmp_path / f"red{n}.json"
    path.write_text(json.dumps({"objects": objs, "labels": {o: ["red", "cube"] for o in objs}}))
    return str(path)


def test_huge_referents_are_counted_not_enumerated(capsys, tmp_path) -> None:
    s60, s20 = _scene(tmp_path, 60), _scene(tmp_path, 20)
    one_line_error(capsys, ["refer", "--scene", s60, "at least 1 red cube"],
                   f"the referent has {2 ** 60 - 1} sets, more than 10000 to print; use --count")
    code, out, _ = run(capsys, "refer", "--scene", s60, "--count", "at least 1 red cube")
    assert code == 0 and json.loads(out) == {"count": 2 ** 60 - 1}
    one_line_error(capsys, ["refer", "--scene", s20, "at most 30 red cubes"], f"has {2 ** 20} sets")
    with pytest.raises(ReferentLimit, match="more than the limit"):
        referent_sets(Quantifier("at_least", 1), {f"o{i}" for i in range(60)})


def _boxed_scene(tmp_path: Path, n: int) -> str:
    """An ``itl scene``-format file of ``n`` blocks on a grid (relations come from the boxes)."""
    kinds = [["red", "cube", "plain"], ["green", "cylinder", "dotted"]]
    recs = [{"id": f"o{i}", "labels": kinds[i % 2], "bbox": [30 * (i % 16), 30 * (i // 16), 30 * (i % 16) + 20,
                                                              30 * (i // 16) + 20]} for i in range(1, n + 1)]
    path = tmp_path / f"boxed{n}.json"
    path.write_text(json.dumps({"domain": "blocks", "seed": 0, "objects": recs}))
    return str(path)


def test_scene_objects_are_capped(capsys, tmp_path) -> None:
    """Relations are computed over every pair of objects: a scene above the limit is refused in one line
    naming the file and the limit, before any relation is computed; 32 objects are answered."""
    from itl.inputs import MAX_SCENE_OBJECTS

    expr = "the one red cube to the left of every dotted cylinder"
    for scene in (_boxed_scene(tmp_path, MAX_SCENE_OBJECTS + 1), _scene(tmp_path, MAX_SCENE_OBJECTS + 1)):
        for argv in (["refer", "--scene", scene, expr], ["refer", "--count", "--scene", scene, expr],
                     ["analyse", "--scene", scene, "--referent", "o1", "a red cube"]):
            line = one_line_error(capsys, argv, f"above the limit of {MAX_SCENE_OBJECTS} per scene")
            assert scene in line and f"{MAX_SCENE_OBJECTS + 1} objects" in line
    from itl.logic.model import load_scene

    scene = _boxed_scene(tmp_path, 32)
    model = load_scene(scene)
    cylinders = [o for o in model.objects if o in model.unary["dotted"] and o in model.unary["cylinder"]]
    fits = [o for o in model.objects if o in model.unary["red"] and o in model.unary["cube"]
            and all((o, c) in model.binary.get("left", ()) for c in cylinders)]
    assert len(fits) == 2  # the grid's first column: o16 and o32
    code, out, _ = run(capsys, "refer", "--scene", scene, "the two red cubes to the left of every dotted cylinder")
    assert code == 0 and json.loads(out) == {"referent": [fits]}
    code, out, _ = run(capsys, "refer", "--scene", scene, expr)
    assert code == 0 and json.loads(out) == {"referent": []}


@pytest.mark.parametrize("argv, fragment", [
    (["--objects", "500", "--scenes", "synthetic"], "--objects 500 is above the limit of 32 objects per scene"),
    (["--objects", "30-33", "--scenes", "synthetic"], "--objects 30-33 is above the limit of 32 objects per scene"),
    (["--objects", "30-33"], "--objects 30-33 is above the limit of 32 objects per scene"),
    (["--objects", "3-5"], "--objects 3-5: the MuJoCo scenes hold 4 to 32 blocks"),
    (["--sweep", "objects=4-6,40-41", "--scenes", "synthetic"], "--objects 40-41 is above the limit"),
])
def test_experiment_objects_are_capped(capsys, tmp_path, argv: list[str], fragment: str) -> None:
    out = tmp_path / "exp"
    one_line_error(capsys, ["experiment", "resolution", "--runs", "1", "--tasks", "2", "--no-progress",
                            *argv, "--out", str(out)], fragment)
    assert not out.exists()


def _quantifiers() -> list[Quantifier]:
    out = [Quantifier("a"), Quantifier("every"), Quantifier("both")]
    out += [Quantifier(k, n) for k in ("the", "exactly", "at_most", "at_least", "all_but") for n in range(4)]
    return out + [Quantifier("of_the", n, m) for m in range(5) for n in range(m + 1)]


def test_counts_membership_and_first_set_agree_with_enumeration() -> None:
    objs = [f"o{i}" for i in range(5)]
    subsets = [frozenset(c) for k in range(6) for c in combinations(objs, k)]
    for q in _quantifiers():
        for size in range(6):
            cands = frozenset(objs[:size])
            sets = referent_sets(q, cands)
            assert referent_count(q, size) == len(sets), (q, size)
            assert all(is_referent_set(q, cands, s) == (s in sets) for s in subsets), (q, size)
            first = min(sets, key=lambda s: (len(s), sorted(objs.index(o) for o in s))) if sets else None
            assert first_referent_set(q, cands, objs) == first, (q, size)


# -- experiments: arguments, signals, resume ------------------------------------------------------
@pytest.mark.parametrize("argv, fragment", [
    (["--agents", "sem,sem"], "agents sem named more than once"),
    (["--seed", "-1"], "seed must be a non-negative integer, got -1"),
    (["--prior", "zzz=0.3"], "priors for zzz: no task of this protocol uses it"),
    (["--out", ""], "--out is empty"),
])
def test_experiment_arguments_refused_up_front(capsys, tmp_path, argv: list[str], fragment: str) -> None:
    base = ["experiment", "resolution", "--scenes", "synthetic", "--runs", "1", "--tasks", "2", "--no-progress"]
    if "--out" not in argv:
        argv = [*argv, "--out", str(tmp_path / "exp")]
    one_line_error(capsys, base + argv, fragment)
    assert not (tmp_path / "exp").exists()


def _experiment(tmp_path: Path):
    from itl.experiments.protocols.resolution import ResolutionConfig
    from itl.experiments.run.runner import run_experiment

    config = ResolutionConfig(runs=2, tasks=3, tasks_per_scene=1, objects=(3, 4), scenes="synthetic", seed=5)
    out = tmp_path / "exp"
    return config, out, run_experiment(config, out, progress=False)


@pytest.mark.parametrize("damage", ["empty csv", "truncated csv", "damaged txt", "incomplete config"])
def test_resume_redoes_damaged_runs(tmp_path, damage: str) -> None:
    from itl.experiments.run.runner import run_experiment

    config, out, first = _experiment(tmp_path)
    csv, txt = out / "runs" / "run_001.csv", out / "runs" / "run_001.txt"
    if damage == "empty csv":
        csv.write_text("")
    elif damage == "truncated csv":
        csv.write_text(csv.read_text()[:120])
    elif damage == "damaged txt":
        txt.write_bytes(b"\xff\x00 partial")
    else:
        cfg = out / "config.json"
        cfg.write_text(cfg.read_text()[:40])
    again = run_experiment(config, out, progress=False)
    pd.testing.assert_frame_equal(first, again)
    assert json.loads((out / "config.json").read_text()) == config.to_dict()


def test_resume_redoes_runs_edited_after_they_finished(tmp_path, capsys) -> None:
    """A digit edited in runs/run_000.csv keeps the file well-formed; its checksum shows the change, so
    the run is redone (a warning names the file) and results.csv keeps its bytes."""
    from itl.experiments.run.runner import run_experiment

    config, out, first = _experiment(tmp_path)
    results = (out / "results.csv").read_bytes()
    csv = out / "runs" / "run_000.csv"
    frame = pd.read_csv(csv, keep_default_na=False)
    frame.loc[0, "reward"] += 7
    csv.write_text(frame.to_csv(index=False, lineterminator="\n"))
    capsys.readouterr()
    again = run_experiment(config, out, progress=False)
    err = capsys.readouterr().err
    assert f"warning: {csv} differs from its checksum in run_000.sha256; redoing run 0" in err
    pd.testing.assert_frame_equal(first, again)
    assert (out / "results.csv").read_bytes() == results  # exact: same machine, same arithmetic: the contract's byte-identity
    assert subprocess.run(["sha256sum", "--quiet", "-c", "run_000.sha256", "run_001.sha256"],
                          cwd=out / "runs").returncode == 0


@pytest.mark.parametrize("bbox, fragment", [
    ([float("nan"), 0, 10, 10], "objects[1] ('o2').bbox: x0 is nan; coordinates must be finite and non-negative"),
    ([20, -5, 30, 10], "objects[1] ('o2').bbox: y0 is -5; coordinates must be finite and non-negative"),
    ([20, 0, float("inf"), 10], "objects[1] ('o2').bbox: x1 is inf"),
    ([30, 0, 20, 10], "objects[1] ('o2').bbox: [30, 0, 20, 10] is not [x0, y0, x1, y1] with x0 <= x1"),
])
def test_bad_boxes_are_named(capsys, tmp_path, bbox, fragment: str) -> None:
    recs = [{"id": "o1", "labels": ["red", "cube"], "bbox": [0, 0, 10, 10]},
            {"id": "o2", "labels": ["cube"], "bbox": bbox}]
    path = tmp_path / "scene.json"
    path.write_text(json.dumps({"domain": "blocks", "seed": 0, "objects": recs}))
    one_line_error(capsys, ["refer", "--scene", str(path), "the one red cube to the left of a cube"], fragment)


@pytest.mark.parametrize("bad", ["O2", "_x", "1", "Red"])
def test_names_must_be_problog_constants(capsys, tmp_path, bad: str) -> None:
    """An upper-case or '_' start is a ProbLog variable: such ids and labels are refused, stating the rule."""
    rule = "names must start with a lower-case letter and hold only letters, digits and underscores"
    path = tmp_path / "scene.json"
    for scene, where in (({"objects": ["o1", bad], "labels": {"o1": ["red", "cube"]}}, "objects[1]"),
                         ({"objects": ["o1"], "labels": {"o1": ["cube", bad]}}, "labels['o1'][1]")):
        path.write_text(json.dumps(scene))
        one_line_error(capsys, ["analyse", "--scene", str(path), "--referent", "o1", "--marginals", "the one cube"],
                       f"{where}: {bad!r} is not a valid ")
        one_line_error(capsys, ["refer", "--scene", str(path), "a cube"], rule)


def test_sigterm_stops_the_workers(tmp_path) -> None:
    import signal
    import time

    out = tmp_path / "exp"
    proc = subprocess.Popen([*ITL, "experiment", "resolution", "--scenes", "synthetic",
                             "--runs", "4", "--tasks", "400", "--workers", "2", "--no-progress", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "CI": os.environ.get("CI", "")})
    try:
        deadline = time.time() + 120
        children: list[int] = []
        while time.time() < deadline and len(children) < 3:  # two workers and the resource tracker
            time.sleep(0.5)
            children = _children(proc.pid)
        assert children, "no worker started"
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)  # would hang if a child kept the pipes open
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 128 + signal.SIGTERM and "terminated by SIGTERM" in err
    deadline = time.time() + 10  # they have closed the pipes already; allow them a moment to exit
    while time.time() < deadline and any(_alive(c) for c in children):
        time.sleep(0.2)
    assert not any(_alive(c) for c in children)


def test_sigkilled_driver_leaves_no_workers(tmp_path) -> None:
    """SIGKILL reaches no handler: the workers notice the driver is gone and exit (the resource tracker,
    whose pipe they held open, follows), instead of computing on for minutes."""
    import signal
    import time

    import psutil

    proc = subprocess.Popen([sys.executable, "-m", "itl", "experiment", "resolution", "--scenes", "synthetic",
                             "--runs", "4", "--tasks", "400", "--workers", "2", "--no-progress",
                             "--out", str(tmp_path / "exp")], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    children: list[psutil.Process] = []
    try:
        driver = psutil.Process(proc.pid)
        deadline = time.time() + 120
        while time.time() < deadline:
            children = driver.children(recursive=True)
            if sum("spawn_main" in " ".join(c.cmdline()) for c in children) == 2 and len(children) >= 3:  # exact: a count of worker processes
                break
            time.sleep(0.3)
        assert len(children) >= 3, f"workers did not start: {children}"
        time.sleep(1.0)  # the workers are computing their runs
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
        _, alive = psutil.wait_procs(children, timeout=5)
        assert not alive, f"still running 5 s after the driver was killed: {alive}"
    finally:
        for c in children:
            with contextlib.suppress(psutil.Error):
                c.kill()
        if proc.poll() is None:
            proc.kill()


def _children(pid: int) -> list[int]:
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True, text=True).stdout
    return [int(p) for p in out.split()]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    stat = Path(f"/proc/{pid}/stat")
    return stat.exists() and stat.read_text().split()[2] != "Z"


# -- scenes, analyse, memory files, embeddings, writes -------------------------------------------
def test_itl_scene_format_is_read_by_refer(capsys, tmp_path) -> None:
    recs = [{"id": "o1", "kind": "block", "labels": ["red", "cube"], "bbox": [0, 0, 10, 10]},
            {"id": "o2", "kind": "block", "labels": ["blue", "cube"], "bbox": [20, 0, 30, 10]}]
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps({"domain": "blocks", "seed": 1, "objects": recs}))
    code, out, _ = run(capsys, "refer", "--scene", str(scene), "the red cube")
    assert code == 0 and json.loads(out) == {"referent": [["o1"]]}
    code, out, _ = run(capsys, "refer", "--scene", str(scene), "--lf", "<_a_q x. _a_q y.(blue(y), left(x, y))>")
    assert code == 0 and json.loads(out) == {"referent": [["o1"]]}  # relations from the boxes


def test_empty_problog_name(capsys) -> None:
    one_line_error(capsys, ["analyse", "--scene", SCENE, "--referent", "o1", "--problog", "", "a red cube"],
                   "--problog is empty")


@pytest.mark.parametrize("embeddings, fragment", [
    ([[1.0, 2.0], [3.0]], "rows of different lengths"),
    ([["a", "b"], ["c", "d"]], "numeric 2-D array"),
])
def test_bad_embeddings(embeddings, fragment: str) -> None:
    from itl.belief import Belief
    from itl.grounding.support import EmbeddingError

    with pytest.raises(EmbeddingError, match=fragment):
        Belief(["o1", "o2"], embeddings)


def test_huge_embeddings_keep_finite_weights_and_round_trip(tmp_path) -> None:
    from itl.belief import Belief
    from itl.logic.formula import Atom, Const

    x = np.array([[1e200, 1.0], [1.0, 1e200]])
    b = Belief(["o1", "o2"], x, vocabulary=["cube"]).update(Atom("cube", (Const("o1"),)))
    small = Belief(["o1", "o2"], x / 1e200, vocabulary=["cube"]).update(Atom("cube", (Const("o1"),)))
    w = b.grounded_weights
    assert all(np.isfinite(v) for v in w.values())
    assert w == pytest.approx(small.grounded_weights, abs=1e-12)  # cosines do not depend on scale
    b.save(tmp_path / "m.json")
    again = Belief.load(tmp_path / "m.json")
    assert again.grounded_weights == w and again.marginals() == b.marginals()


@pytest.mark.parametrize("mutate, fragment", [
    (lambda sc: sc["rules"][0].__setitem__("text", 5), "rules[0].text must be a string"),
    (lambda sc: sc.__setitem__("rules", {}), "'rules' must be a list"),
    (lambda sc: sc.__setitem__("delta", {}), "'delta' must be a list"),
])
def test_malformed_saved_scene(tmp_path, mutate, fragment: str) -> None:
    from itl.belief import Belief
    from itl.belief.persistence import MemoryFileError

    b = Belief(["o1"], np.ones((1, 2)), vocabulary=["cube"], rules=["c(X) :- cube(X)."])
    path = tmp_path / "m.json"
    b.save(path)
    doc = json.loads(path.read_text())
    mutate(doc["scene"])
    path.write_text(json.dumps(doc))
    with pytest.raises(MemoryFileError, match=fragment.replace("[", r"\[").replace("]", r"\]")):
        Belief.load(path)


def test_save_writes_through_symlinks_and_refuses_devices(tmp_path) -> None:
    from itl.belief import Belief

    b = Belief(["o1"], np.ones((1, 2)), vocabulary=["cube"])
    real, link = tmp_path / "real.json", tmp_path / "link.json"
    real.write_text("old")
    link.symlink_to(real)
    b.save(link)
    assert link.is_symlink() and json.loads(real.read_text())["format"] == "itl-belief"
    with pytest.raises(ItlError, match="not a regular file"):
        b.save("/dev/null")
    assert Path("/dev/null").is_char_device()


@pytest.mark.parametrize("argv, message", [
    (["bench", "decision", "--objects", "abc"], "--objects: expected comma-separated positive whole numbers, got 'abc'"),
    (["bench", "map", "--objects", "0"], "--objects: expected comma-separated positive whole numbers, got '0'"),
    (["experiment", "fruit", "--runs", "0"], "runs must be positive"),
    (["experiment", "rearrangement", "--runs", "0"], "runs must be positive"),
    (["experiment", "rearrangement", "--theta", "train"],
     "use thesis (default) or the theta.json of `itl train dialogue`"),
    (["experiment", "fruit", "--eig-samples", "-1"], "eig-samples must be a non-negative integer (0: exact), got -1"),
    (["train", "encoder", "--steps", "0"], "--steps: expected a positive whole number, got 0"),
    (["train", "encoder", "--blocks-scenes", "0", "--fruit-scenes", "0"],
     "--blocks-scenes/--fruit-scenes: expected non-negative counts, not both 0"),
    (["train", "encoder", "--steps", "1000000000000"], "--steps 1000000000000 is above the limit of 1,000,000"),
    (["train", "encoder", "--blocks-scenes", "10000000000"], "--blocks-scenes 10000000000 is above the limit of 1,000,000"),
    (["bench", "separability", "--fruit-seeds", "abc"], "--fruit-seeds: expected seeds such as 100-179, or none; got 'abc'"),
    (["bench", "separability", "--picture", "/nonexistent/d/x.png"], "--picture: no folder /nonexistent/d to write x.png into"),
    (["experiment", "resolution", "--featurizer", "learned", "--featurizer-dir", "/nonexistent/enc"],
     "/nonexistent/enc: no such encoder weights file"),
])
def test_zero_or_malformed_counts_are_refused_before_any_work(tmp_path, capsys, argv, message):
    out = tmp_path / "out"
    extra = ["--out", str(out)] if argv[0] in ("experiment", "train") else []
    code, _, err = run(capsys, *argv, *extra)
    assert code == 1 and err.strip().endswith(message) and len(err.strip().splitlines()) == 1
    assert not out.exists()


@pytest.mark.parametrize("argv", [
    ["experiment", "resolution", "--runs", "100000000"],
    ["experiment", "dialogue", "--runs", "100000000"],
    ["experiment", "rearrangement", "--runs", "100000000", "--priors", "default"],
    ["reproduce", "relational", "--runs", "100000000"],
    ["reproduce", "chapter-5", "--train-tasks", "1000000000"],
    ["experiment", "resolution", "--tasks", "1000000000"],
])
def test_huge_counts_are_one_line_and_write_nothing(capsys, tmp_path, argv) -> None:
    """A huge --runs would build that many jobs before any work: refused at once, nothing written."""
    out = tmp_path / "out"
    assert main([*argv, "--out", str(out), "--scenes", "synthetic", "--no-progress"]) == 1
    err = capsys.readouterr().err.strip()
    assert "above the limit" in err and "\n" not in err
    assert not out.exists()


def test_ctrl_c_says_interrupted(capsys, monkeypatch) -> None:
    """A bare KeyboardInterrupt (Ctrl-C) is reported as one line saying so, exit 130."""
    import itl.cli.reproduce_cmd as reproduce_cmd

    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(reproduce_cmd, "_chapter_5", interrupted)
    assert main(["reproduce", "chapter-5", "--out", "unused"]) == 130
    assert capsys.readouterr().err.strip() == "itl reproduce: interrupted"


@pytest.mark.parametrize("argv, fragment", [
    (["--objects", "40"], "--objects: a blocks scene holds 4 to 32 objects, got 40"),
    (["--objects", "3"], "--objects: a blocks scene holds 4 to 32 objects, got 3"),
    (["--domain", "fruit", "--objects", "12"], "--objects: a fruit scene holds 4 to 10 objects, got 12"),
])
def test_chat_scene_size_is_checked_before_anything_starts(capsys, tmp_path, argv, fragment) -> None:
    script = tmp_path / "lines.txt"
    script.write_text("Show me the one red cube.\n")
    out = tmp_path / "pictures"
    one_line_error(capsys, ["chat", *argv, "--script", str(script), "--out", str(out)], fragment)
    assert not out.exists()


def test_table_5_2_refuses_no_workers(capsys, tmp_path) -> None:
    out = tmp_path / "t52"
    one_line_error(capsys, ["reproduce", "table-5.2", "--out", str(out), "--workers", "0"],
                   "--workers must be at least 1, got 0")
    assert not out.exists()  # refused before any work
