"""``itl parse / refer / analyse``: outputs, and one-line errors (non-zero exit, never a traceback)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from itl.analysis.reference import xi_base, xi_sem
from itl.cli import main
from itl.logic.notation import parse_formula, parse_lf_refexpr

SCENE = str(Path(__file__).parent / "data" / "scene_small.json")
# scene_small: o1 red cube, o2 blue cube, o3 red sphere, o4 green cone; left/right follow o1 < o2 < o3 < o4
OBJECTS = ["o1", "o2", "o3", "o4"]


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_parse_lf_both_spellings(capsys) -> None:
    text = "<_a_q x. _every_q x1.(green(x1) ∧ cone(x1), sphere(x) ∧ left(x, x1))>"
    code, out, _ = run(capsys, "parse", "--lf", text)
    assert code == 0 and out.strip() == text
    code, out, _ = run(capsys, "parse", "--lf", "--ascii", text)
    assert code == 0 and out.strip().isascii()
    assert parse_lf_refexpr(out.strip()) == parse_lf_refexpr(text)


def test_parse_english(capsys) -> None:
    pytest.importorskip("itl.language.parser")
    code, out, _ = run(capsys, "parse", "the one red cube")
    assert code == 0
    assert parse_lf_refexpr(out.strip()) == parse_lf_refexpr("<_the_1_q x. red(x) ∧ cube(x)>")


@pytest.mark.parametrize(
    ("expr", "expected"),
    [
        ("<_the_1_q x. red(x) ∧ cube(x)>", [["o1"]]),
        ("<_the_1_q x. cube(x)>", []),  # two cubes: Russellian failure
        ("<_a_q x. cube(x)>", [["o1"], ["o2"]]),
        ("<_every_q x. red(x)>", [["o1", "o3"]]),
        ("<_a_q x. _every_q x1.(sphere(x1), cube(x) ∧ left(x, x1))>", [["o1"], ["o2"]]),
        ("<_the_1_q x. _every_q x1.(cube(x1), left(x1, x))>", []),  # o3 and o4 are right of both cubes
        ("<_a_q x. _every_q x1.(cube(x1), left(x1, x))>", [["o3"], ["o4"]]),
    ],
)
def test_refer(capsys, expr: str, expected) -> None:
    code, out, _ = run(capsys, "refer", "--scene", SCENE, expr)
    assert code == 0
    assert json.loads(out) == {"referent": expected}


def test_analyse_prints_xi(capsys) -> None:
    expr = "<_the_1_q x. red(x) ∧ cube(x)>"
    ref = parse_lf_refexpr(expr)
    code, out, _ = run(capsys, "analyse", "--scene", SCENE, "--referent", "o1", expr)
    assert code == 0 and parse_formula(out.strip()) == xi_sem(ref, ["o1"], OBJECTS)
    code, out, _ = run(capsys, "analyse", "--scene", SCENE, "--referent", "o1", "--base", "--ascii", expr)
    assert code == 0 and parse_formula(out.strip()) == xi_base(ref, ["o1"], OBJECTS)


def test_analyse_marginals(capsys) -> None:
    code, out, _ = run(capsys, "analyse", "--scene", SCENE, "--referent", "o1", "--marginals",
                       "<_the_1_q x. red(x) ∧ cube(x)>")
    assert code == 0
    data = json.loads(out)
    marg = data["marginals"]
    assert set(marg) == {f"{p}({o})" for p in ("red", "cube") for o in OBJECTS}
    assert marg["red(o1)"] == pytest.approx(1.0, abs=1e-12) and marg["cube(o1)"] == pytest.approx(1.0, abs=1e-12)
    for o in OBJECTS[1:]:  # P(red | ¬(red ∧ cube)) = (1/4) / (3/4)
        assert marg[f"red({o})"] == pytest.approx(1 / 3, abs=1e-12)


def test_analyse_marginals_use_observed_relations(capsys) -> None:
    # "a cube to the left of every sphere" at o3: o3 is left of o4 only, so every sphere is o4 (or o3
    # itself is not left of itself, so o3 is no sphere); sphere(o1), sphere(o2) are ruled out.
    code, out, _ = run(capsys, "analyse", "--scene", SCENE, "--referent", "o3", "--marginals",
                       "<_a_q x. cube(x) ∧ _every_q x1.(sphere(x1), left(x, x1))>")
    assert code == 0
    marg = json.loads(out)["marginals"]
    assert marg["cube(o3)"] == pytest.approx(1.0, abs=1e-12)
    for o in ("o1", "o2", "o3"):
        assert marg[f"sphere({o})"] == pytest.approx(0.0, abs=1e-12)
    assert marg["sphere(o4)"] == pytest.approx(1.0, abs=1e-12)  # every presupposes at least one sphere
    assert marg["cube(o1)"] == pytest.approx(0.5, abs=1e-12)


def test_analyse_problog(capsys) -> None:
    pytest.importorskip("itl.reasoning.render")
    code, out, _ = run(capsys, "analyse", "--scene", SCENE, "--referent", "o1", "--problog", "fsa",
                       "<_the_1_q x. red(x) ∧ cube(x)>")
    assert code == 0 and "evidence(fsa)." in out and "red(o1)" in out
    code, _, err = run(capsys, "analyse", "--scene", SCENE, "--referent", "o1", "--problog", "Bad Name",
                       "<_a_q x. red(x)>")
    assert code != 0 and len(err.strip().splitlines()) == 1


BAD = [
    (["parse", "--lf", "<_the_1_q x. red(x) ∧ ∧ cube(x)>"], f"column {'<_the_1_q x. red(x) ∧ ∧ cube(x)>'.index('∧ cube') + 1}"),
    (["parse", "--lf", "<_few_q x. red(x)>"], "unknown quantifier"),
    (["parse", "--lf", "<_the_-1_q x. red(x)>"], "negative"),
    (["parse", "--lf", "<_a_q x. red(x) ∧ red(x, x)>"], "red"),
    (["parse", ""], "empty"),
    (["refer", "--scene", SCENE, "<_a_q x. left(x)>"], "left"),
    (["refer", "--scene", "/nonexistent/scene.json", "<_a_q x. red(x)>"], "scene.json"),
    (["analyse", "--scene", SCENE, "--referent", "o9", "<_a_q x. red(x)>"], "o9"),
    (["analyse", "--scene", SCENE, "--referent", "o1,", "<_a_q x. red(x)>"], "--referent"),
    (["analyse", "--scene", SCENE, "--referent", "o1,o2", "<_the_1_q x. red(x)>"], "_the_1_q"),
]


@pytest.mark.parametrize(("argv", "fragment"), BAD)
def test_bad_input_is_one_line(capsys, argv: list[str], fragment: str) -> None:
    code, out, err = run(capsys, *argv)
    assert code != 0
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and fragment in lines[0]
    assert "Traceback" not in err


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        ('{"objects": []}', "empty"),
        ('{"objects": ["o1"], "labels": {"o2": ["red"]}}', "labels['o2']"),
        ('{"objects": ["o1"], "relations": {"left": [["o1", "o1", "o1"]]}}', "relations['left'][0]"),
        ("not json", "invalid JSON"),
    ],
)
def test_malformed_scene_file(capsys, tmp_path: Path, content: str, fragment: str) -> None:
    path = tmp_path / "scene.json"
    path.write_text(content)
    code, _, err = run(capsys, "refer", "--scene", str(path), "<_a_q x. red(x)>")
    assert code != 0 and fragment in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("expr", ["the red cube to the left of", "the -1 cubes", "the three", "every cubes"])
def test_bad_english_is_one_line_with_a_column(capsys, expr: str) -> None:
    pytest.importorskip("itl.language.parser")
    code, out, err = run(capsys, "parse", expr)
    assert code != 0 and out == ""
    assert len(err.strip().splitlines()) == 1 and "column" in err


def test_console_script_never_prints_a_traceback() -> None:
    script = "import sys; from itl.cli import main; sys.exit(main())"
    for argv in (["parse", "--lf", "<_a_q x. red(x) ∧>"], ["refer", "--scene", SCENE, "<_a_q x. red(x, x)>"]):
        proc = subprocess.run([sys.executable, "-c", script, *argv], capture_output=True, text=True)
        assert proc.returncode != 0
        assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
