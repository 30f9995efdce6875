"""ProbLog-native surface of beliefs and theories: queries/evidence in ProbLog text (checked against the
`problog` command on the same text), rule blocks, errors on their reproducers, the to_problog round trip,
explanations, --mpe, frames and HTML."""

from __future__ import annotations

import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from itl.belief import Belief
from itl.cli import main
from itl.errors import InconsistentEvidence, ItlError, ParseError, SceneDescriptionError
from itl.experiments.thesis import worked_example as we
from itl.logic.formula import Atom, Const, Not, Or, conj
from itl.logic.lf_parser import parse_formula
from itl.reasoning import Theory
from itl.reasoning.entropy import binary_entropy
from itl.reasoning.query import UnknownName

ROOT = Path(__file__).resolve().parent.parent


def _problog_exe() -> str:
    local = Path(sys.executable).parent / "problog"
    return str(local) if local.exists() else (shutil.which("problog") or "problog")


def problog(text: str, tmp_path: Path, *args: str) -> str:
    path = tmp_path / "prog.pl"
    path.write_text(text)
    out = subprocess.run([_problog_exe(), *args, str(path)], capture_output=True, text=True, timeout=120,
                         cwd=tmp_path)  # `problog mpe` writes a scratch file `resulttable` into its cwd
    assert out.returncode == 0, out.stderr
    return out.stdout


def problog_marginals(text: str, tmp_path: Path) -> dict[str, float]:
    """``problog --format prolog FILE``: the command's results at full precision."""
    res = {}
    for line in problog(text, tmp_path, "--format", "prolog").splitlines():
        m = re.match(r"^problog_result\((.*), ([^,]+)\)\.$", line)
        assert m, line
        res[m.group(1)] = float(m.group(2))
    return res


PROGRAM = """\
0.3::red(a). 0.6::red(b). 0.7::cube(a). 0.2::cube(b). 0.4::small(a).
s :- red(X), cube(X).
cuboid(X) :- cube(X).
q(X) :- red(X), \\+ cube(X).
"""


@pytest.fixture()
def b23() -> Belief:
    return we.build_belief("b23")


# ---- queries against the problog command --------------------------------------------------------

@pytest.mark.parametrize("evidence", [None, "red(a)", "\\+ cube(b), small(a)"])
def test_theory_query_equals_problog(tmp_path, evidence) -> None:
    th = Theory.from_problog(PROGRAM)
    ev_lines = ""
    if evidence == "red(a)":
        ev_lines = "evidence(red(a), true).\n"
    elif evidence:
        ev_lines = "evidence(cube(b), false).\nevidence(small(a), true).\n"
    ref = problog_marginals(PROGRAM + ev_lines + "query(s). query(cuboid(X)). query(q(X)). "
                            "both :- \\+ red(a), cube(b). query(both).\n", tmp_path)
    assert th.query("s", evidence=evidence) == pytest.approx(ref["s"], abs=1e-9)  # an atom without arguments
    assert th.query("\\+ red(a), cube(b)", evidence=evidence) == pytest.approx(ref["both"], abs=1e-9)
    for pred in ("cuboid", "q"):
        table = th.query(f"{pred}(X)", evidence=evidence)
        got = dict(zip(table["query"], table["probability"], strict=True))
        want = {k: v for k, v in ref.items() if k.startswith(pred + "(")}
        # ProbLog drops instances that its evidence propagation makes impossible; we keep them, at 0
        assert set(want) <= set(got) and list(table.columns) == ["X", "query", "probability"]
        assert all(got[k] == 0.0 for k in set(got) - set(want))  # exact: instances the evidence rules out: the engine's 0
        if evidence is None:
            assert set(got) == set(want)
        for k, v in want.items():
            assert got[k] == pytest.approx(v, abs=1e-9)
    as_dict = {"red(a)": True} if evidence == "red(a)" else None
    if as_dict:
        assert th.query("s", evidence=as_dict) == pytest.approx(ref["s"], abs=1e-9)


def test_belief_query_equals_problog(b23, tmp_path) -> None:
    b23.add_rules("s :- red(X), cube(X).\nsupported(X) :- on(_, X).\non(o4, o1).\n", name="extra")
    text = b23.to_problog()
    ref = problog_marginals(text + "evidence(blue(o1), true).\nhas_red_cube(X) :- red(X), cube(X).\n"
                            "query(has_red_cube(X)).\n", tmp_path)
    assert b23.query("s", evidence="blue(o1)") == pytest.approx(ref["s"], abs=1e-9)
    table = b23.query("red(X), cube(X)", evidence={"blue(o1)": True})
    got = dict(zip(table["X"], table["probability"], strict=True))
    assert set(got) == set(b23.objects)
    for o, p in got.items():  # ProbLog omits instances its evidence propagation rules out; they are 0 here
        assert p == pytest.approx(ref.get(f"has_red_cube({o})", 0.0), abs=1e-9)
    # ground text and LF formulas agree; con takes ProbLog text
    assert b23.con("\\+ red(o1), cube(o2)") == pytest.approx(
        b23.con(conj(Not(Atom("red", (Const("o1"),))), Atom("cube", (Const("o2"),)))), abs=1e-15)
    assert b23.query("cube(o4)") == 1.0  # exact: Δ entails cube(o4): the engine returns 1.0 when φ ∧ Δ is Δ
    # a unary derived predicate reports only the instances ProbLog derives
    assert b23.query("supported(X)")["query"].tolist() == ["supported(o1)"]


# ---- names and typos -------------------------------------------------------------------------------

def test_typos_are_errors_with_hints(b23) -> None:
    with pytest.raises(UnknownName, match=r"unknown predicate 'cubiod/1' \(did you mean 'cube'\?\)"):
        b23.con(parse_formula("cubiod(o1)"))
    with pytest.raises(UnknownName, match="cubiod"):
        b23.query("cube(X), cubiod(X)")
    with pytest.raises(UnknownName, match="evidence 'rde\\(o1\\)'.*'red'"):
        b23.query("cube(o1)", evidence="rde(o1)")
    th = Theory.from_problog("0.3::red(a). 0.5::cube(a). rc(X) :- red(X), cube(X).\n")
    assert th.probability("rc(a)") == pytest.approx(0.15, abs=1e-12)
    with pytest.raises(UnknownName, match=r"'rde\(a\)' \(did you mean 'red\(a\)'"):
        th.with_weights({"rde(a)": 0.2})
    with pytest.raises(UnknownName, match="unknown predicate 'purple/1'"):
        th.conjoin(parse_formula("purple(a)"))
    with pytest.raises(UnknownName, match="'red' is defined with 1 argument"):
        th.query("red(a, b)")
    with pytest.raises(ParseError, match="column"):
        th.query("red(a")


# ---- rule blocks ---------------------------------------------------------------------------------------

def test_rules_by_path_string_and_named_blocks(b23, tmp_path, monkeypatch) -> None:
    rules = tmp_path / "my_rules.pl"
    rules.write_text("cuboid(X) :- cube(X).\n")
    monkeypatch.chdir(tmp_path)
    b23.add_rules("my_rules.pl")
    assert [r.name for r in b23.rules()] == ["my_rules.pl"]
    assert b23.con("cuboid(o1)") == pytest.approx(b23.con("cube(o1)"), abs=1e-15)
    with pytest.raises(ItlError, match="'missing.pl' not found"):
        b23.add_rules("missing.pl")
    # a re-run cell: the same named block replaces itself; P(big(o2)) stays 0.8 (not 0.96)
    for _ in range(2):
        b23.add_rules("0.8::big(X) :- cube(X).", name="big")
        assert b23.marginals()["big(o2)"] == pytest.approx(0.8, abs=1e-12)
    b23.add_rules("0.5::big(X) :- cube(X).", name="big")
    assert b23.marginals()["big(o2)"] == pytest.approx(0.5, abs=1e-12)
    # unnamed: the exact same text is not added twice
    b23.add_rules("tall(X) :- cube(X).")
    b23.add_rules("tall(X) :- cube(X).")
    assert [r.name for r in b23.rules()] == ["my_rules.pl", "big", "rules_1"]
    b23.remove_rules("big")
    assert "big(o2)" not in b23.marginals() and [r.name for r in b23.rules()] == ["my_rules.pl", "rules_1"]
    with pytest.raises(UnknownName, match="no rule block named 'bgi'"):
        b23.remove_rules("bgi")


def test_derived_atoms_reported(b23) -> None:
    b23.add_rules("s :- red(X), cube(X).\nsupported(X) :- on(_, X).\non(o4, o1).\n"
                  "clash :- object(X), red(X), blue(X).\nevidence(clash, false).\n")
    m = b23.marginals()
    assert m["s"] == pytest.approx(1.0, rel=1e-9, abs=1e-12)  # no arguments; red(o2) ∧ cube(o2) is known
    assert [k for k in m if k.startswith("supported")] == ["supported(o1)"]
    assert "clash" not in m  # an evidence atom: its value is fixed by the evidence


@pytest.mark.parametrize("with_rules", [False, True])
def test_marginals_of_some_atoms_are_those_of_all(b23, with_rules: bool) -> None:
    """The entropy of a decision reads the task's atoms only; the numbers are the full query's, bit for
    bit, also beside the derived atoms of rules (which the full query evaluates too)."""
    if with_rules:
        b23.add_rules("s :- red(X), cube(X).\nrc(X) :- red(X), \\+ cube(X).\n")
        assert {"s", "rc(o1)"} <= set(b23.marginals())
    some = list(reversed(b23.atoms()))[::3]
    part = b23.marginals("base", atoms=some)
    whole = b23.marginals("base")
    assert list(part) == some and part == {a: whole[a] for a in some}
    assert b23.marginals("grounded", atoms=some) == {a: b23.marginals("grounded")[a] for a in some}
    # the entropy reads the grounded atoms' values, bit for bit those of the marginals, whichever comes first
    grounded = list(b23.weights("grounded"))  # the scene's atoms, in the order the entropy sums them
    for first in ("entropy", "marginals"):
        b = b23.hypothetical(b23.delta[0][0]) if first == "entropy" else b23
        if first == "marginals":
            b.marginals("grounded")
        h = b.entropy()
        m = b.marginals("grounded", atoms=grounded)
        assert h.hex() == float(binary_entropy(np.array([m[a] for a in grounded])).sum()).hex()
    some_h = b23.entropy(atoms=some)  # over some atoms, summed in their order: the same formula on those values
    m = b23.marginals("grounded", atoms=some)
    assert some_h.hex() == float(binary_entropy(np.array([m[a] for a in some])).sum()).hex()
    assert b23.entropy(atoms=[]) == 0.0  # exact: the sum over no atoms is 0
    with pytest.raises(ItlError, match=r"entropy of red\(o9\): not grounded atoms of the belief"):
        b23.entropy(atoms=["red(o9)"])
    with pytest.raises(ItlError, match="takes a list of atom names, not the string 'red"):
        b23.entropy(atoms="red(o1)")
    with pytest.raises(ItlError, match=r"marginals of s, red\(o9\): not grounded atoms of the belief"):
        b23.marginals(atoms=["s", "red(o9)", some[0]])
    with pytest.raises(ItlError, match="takes a list of atom names, not the string 'red"):
        b23.marginals(atoms="red(o1)")


def test_rule_errors_point_into_the_users_text(b23) -> None:
    before = b23.marginals()
    with pytest.raises(ParseError) as exc:
        b23.add_rules("cuboid(X) :- cube(X),", name="shapes")
    assert str(exc.value) == "rules 'shapes' line 1, column 22: Incomplete statement"
    with pytest.raises(ItlError) as exc:
        b23.add_rules("cuboid(X) :- cube(X).\nquery(cuboidd(o1)).\n", name="shapes")
    assert str(exc.value).startswith("rules 'shapes' line 2, column 7: No clauses found for 'cuboidd/1' "
                                     "(did you mean cuboid/1 or cube/1?")
    # the rule, not the teacher's message, is the culprit
    with pytest.raises(InconsistentEvidence) as exc:
        b23.add_rules("evidence(red(o4), true).", name="wrong")
    assert exc.value.culprit == "rules 'wrong'" and str(exc.value).startswith("rules 'wrong' contradicts the message")
    assert b23.marginals() == before and b23.rules() == ()


# ---- the program -----------------------------------------------------------------------------------------

def test_program_display_and_resolved(b23) -> None:
    shown = b23.program()
    first = shown.splitlines()[1]
    assert first.startswith("% display only:") and "nn(grounder, [o3]) :: red(o3)." in shown
    resolved = b23.program(resolved=True)
    assert "nn(" not in resolved
    assert [ln for ln in resolved.splitlines() if ln.startswith("query(")] == [f"query({a})." for a in b23.marginals()]


def _random_belief(data) -> Belief:
    n = data.draw(st.integers(2, 3), label="objects")
    objects = [f"o{i + 1}" for i in range(n)]
    x = np.array(data.draw(st.lists(st.lists(st.floats(0.05, 1.0), min_size=2, max_size=2), min_size=n, max_size=n)))
    b = Belief(objects, x, tau=0.7, vocabulary=["red", "cube"])
    atoms = [Atom(p, (Const(o),)) for o in objects for p in ("red", "cube")]
    for _ in range(data.draw(st.integers(0, 2), label="messages")):
        lits = data.draw(st.lists(st.tuples(st.sampled_from(atoms), st.booleans()), min_size=1, max_size=3))
        f = Or(tuple(a if v else Not(a) for a, v in lits))
        try:
            b.update(f, source=str(f))
        except InconsistentEvidence:
            pass
    if data.draw(st.booleans(), label="rules"):
        b.add_rules("s :- red(X), cube(X).\n0.7::big(X) :- cube(X).\n", name="r")
    return b


@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_to_problog_round_trip(tmp_path, data, capsys) -> None:
    b = _random_belief(data)
    path = tmp_path / "belief.pl"
    text = b.to_problog(path)
    assert path.read_text() == text
    want = b.marginals()
    got = problog_marginals(text, tmp_path)
    assert set(got) == set(want)
    for k, v in want.items():
        assert got[k] == pytest.approx(v, abs=1e-9), k
    capsys.readouterr()
    assert main(["infer", str(path), "--format", "json"]) == 0
    import json

    ours = json.loads(capsys.readouterr().out)
    assert set(ours) == set(want) and all(abs(ours[k] - want[k]) <= 1e-9 for k in want)


# ---- inspection ------------------------------------------------------------------------------------------

def test_mpe_joint_and_conditional_like_problog(tmp_path, capsys) -> None:
    # every atom relevant (queried), so `problog mpe` maximises over the same atoms as we do
    text = PROGRAM + "evidence(red(a), true).\nquery(red(_)). query(cube(_)). query(small(_)).\n"
    ref = problog(text, tmp_path, "mpe")
    joint_ref = float(ref.strip().splitlines()[-1].split(":")[1])
    prog = tmp_path / "mpe.pl"
    prog.write_text(text)
    assert main(["infer", str(prog), "--mpe", "--format", "json"]) == 0
    import json

    res = json.loads(capsys.readouterr().out)
    assert list(res["assignment"]) == sorted(res["assignment"])
    assert res["probability"] == pytest.approx(joint_ref, abs=1e-12)
    # conditional = joint / P(evidence), P(red(a)) = 0.3
    assert res["conditional"] == pytest.approx(res["probability"] / 0.3, abs=1e-12)


def test_explain(b23) -> None:
    e = b23.explain("cube(o4)")
    effects = {i: eff for i, _, eff, _ in e.messages}
    assert effects[2] == "forces true" and effects[1] == "constrains"
    assert e.base_weight == 0.5 and e.grounded_weight == b23.grounded_weights["cube(o4)"]  # exact: the configured prior and the stored grounded weight, read back
    assert e.con_grounded == pytest.approx(1.0, rel=1e-9, abs=1e-12) and e.map_value is True and e.disagreement is None
    assert "Δ2 'the one blue cube -> {o4}': forces true" in str(e)
    # where MAP and the thresholded marginal differ, the two competing joint assignments are given
    m, mp = b23.marginals(), b23.map_assignment()
    differ = [a for a in b23.atoms() if mp[a] != (m[a] > 0.5)]
    assert differ  # blue(o1) in b23 under w_g: CON < 0.5 but true in MAP
    e = b23.explain(differ[0])
    assert e.disagreement and e.map_world == mp
    assert e.map_probability == pytest.approx(b23.con(conj(*(Atom(k[:k.index("(")], (Const(k[k.index("(") + 1:-1]),))
                                                           if v else Not(Atom(k[:k.index("(")], (Const(k[k.index("(") + 1:-1]),)))
                                                           for k, v in mp.items()))), abs=1e-12)
    assert e.flipped_world[differ[0]] != mp[differ[0]] and e.flipped_probability <= e.map_probability
    b23.add_rules("cuboid(X) :- cube(X).", name="shapes")
    assert ("shapes", "defines", "cuboid(X) :- cube(X)") in b23.explain("cuboid(o1)").rules
    with pytest.raises(UnknownName, match="did you mean"):
        b23.explain("cubee(o1)")


def test_theory_inspection_and_frames(b23) -> None:
    th = b23.theory
    assert th.size > 0 and th.node_count > 0
    dot = b23.to_dot()
    assert dot.startswith("digraph sdd {") and "cube(o1)" in dot and dot.count("shape=circle") == th.node_count
    assert "<table>" in th._repr_html_() and "circuit size" in th._repr_html_()
    html = b23._repr_html_()
    assert all(o in html for o in b23.objects) and all(p in html for p in b23.vocabulary)
    frame = b23.to_frame()
    assert set(frame["atom"]) == set(b23.marginals())
    row = frame.set_index("atom").loc["red(o1)"]
    assert row.con_base == pytest.approx(0.4, abs=1e-12) and row.base_weight == 0.5  # exact: the configured prior read back
    assert row.grounded_weight == b23.grounded_weights["red(o1)"] and frame["map"].dtype == bool
    mem = b23.to_frame("memory")
    assert list(mem.columns) == ["scene", "object", "x_1", "x_2", "y_red", "y_cube", "y_blue"] and len(mem) == 4
    protos = b23.to_frame("prototypes").set_index("symbol")
    zp, zn = b23.prototypes.of("cube")
    assert (protos.loc["cube", "z_pos_1"], protos.loc["cube", "z_neg_2"]) == (zp[0], zn[1])
    assert math.isclose(we.table_4_1_frame().query("belief == 'b23' and atom == 'cube(o1)'")["con"].item(), 0.2,
                        abs_tol=1e-12)


def test_named_blocks_survive_save_and_load(b23, tmp_path) -> None:
    b23.add_rules("0.8::big(X) :- cube(X).", name="big")
    b23.save(tmp_path / "m.json")
    back = Belief.load(tmp_path / "m.json")
    assert [r.name for r in back.rules()] == ["big"]
    back.add_rules("0.8::big(X) :- cube(X).", name="big")  # still replaces, not duplicates
    assert back.marginals() == pytest.approx(b23.marginals(), abs=1e-12)


# ---- a ProbLog user's first hour: constants, block checks, no engine dump -----------------------------

def _small() -> Belief:
    return Belief(["o1", "o2", "o3", "o4"], [[.7, .2], [.1, .7], [.6, .1], [.9, .8]], vocabulary=["red", "cube"],
                  tau=0.7)


def test_derived_atoms_over_other_constants_are_queryable(tmp_path) -> None:
    b = _small()
    b.add_rules("0.3::size(X,small); 0.5::size(X,big) :- object(X).\n"
                "n(N) :- findall(X, red(X), L), length(L, N).\n", name="c")
    m = b.marginals()
    assert b.query("size(o1,big)") == pytest.approx(m["size(o1,big)"], abs=1e-12) == pytest.approx(0.5, abs=1e-12)
    assert b.con("size(o2,small)") == pytest.approx(0.3, abs=1e-12)
    table = b.query("size(o1,S)")
    assert dict(zip(table["S"], table["probability"], strict=True)) == pytest.approx({"small": 0.3, "big": 0.5})
    # n(k) = P(exactly k of the four objects are red), by enumeration over the red/1 weights
    w = [b.grounded_weights[f"red(o{i})"] for i in range(1, 5)]
    for k in range(5):
        exact = sum(math.prod(w[i] if bits >> i & 1 else 1 - w[i] for i in range(4))
                    for bits in range(16) if bin(bits).count("1") == k)
        assert b.query(f"n({k})") == pytest.approx(exact, abs=1e-12) == pytest.approx(m[f"n({k})"], abs=1e-12)
    assert b.query("n(7)") == 0.0  # exact: the engine's 0 of an underivable goal; a number is never an object; n(7) is simply not derivable
    assert str(b.explain("size(o1,big)")).startswith("size(o1,big): CON_w_b = 0.5000")
    frame = b.to_frame()
    assert frame.set_index("atom").loc["size(o1,big)", "con_grounded"] == pytest.approx(0.5, abs=1e-12)
    # an unknown object (or a constant nobody mentions) is still an error naming the scene's objects
    for bad in ("size(o9,big)", "size(o1,huge)", "red(big)"):
        with pytest.raises(SceneDescriptionError, match=r"is not an object of the scene \(objects: o1, o2, o3, o4\)"):
            b.query(bad)


def _one_line(exc: BaseException) -> None:
    assert "\n" not in str(exc) and "InvalidEngineState" not in str(exc) and "=====" not in str(exc)


BAD_BLOCKS = [
    ("q(X) :- cubee(X).", UnknownName, "rules 'b' line 1, column 9: No clauses found for 'cubee/1' "
                                       "(did you mean cube/1 or cuboid/1?; or, for a symbol the learner has not met yet, "
                                       "b.extend_vocabulary(['cubee']) first)"),
    ("cuboid(X) :- cube(X).\nbig(X) :- cuboidd(X).", UnknownName,
     "rules 'b' line 2, column 11: No clauses found for 'cuboidd/1' (did you mean cuboid/1 or cube/1?"),
    ("p(X) :- findall(Y, (cube(Y), rde(Y)), X).", UnknownName,
     "rules 'b' line 1, column 30: No clauses found for 'rde/1' (did you mean red/1?"),
    ("p :- red(o1, o2).", UnknownName,
     "rules 'b' line 1, column 6: No clauses found for 'red/2' ('red' is defined with 1 argument)"),
    ("t :- cube(o1).\nr(X) :- cube(O2).", ItlError,
     "rules 'b' line 2: r/1 is derived with X unbound: no atom of the body of 'r(X) :- cube(O2)' (outside \\+) "
     "binds X; bind it, e.g. with object(X)"),
    ("q(X) :- \\+ red(X).", ItlError,
     "rules 'b' line 1: q/1 is derived with X unbound: no atom of the body of 'q(X) :- \\+red(X)' (outside \\+) "
     "binds X; bind it, e.g. with object(X)"),
    ("ok.\nlt(X, Y) :- X < Y.", ItlError, "rules 'b' line 2, column 15: Invalid argument types for call to '</2'"),
    ("0.5::p(X) :- cube(o1).", ItlError, "rules 'b' line 1, column 6: Encountered a non-ground probabilistic clause"),
]


@pytest.mark.parametrize(("text", "error", "message"), BAD_BLOCKS)
def test_refused_blocks_are_one_line_in_the_block(capfd, text, error, message) -> None:
    b = _small()
    b.add_rules("cuboid(X) :- cube(X).", name="a")
    before, program = b.marginals(), b.program(resolved=True)
    with pytest.raises(error) as exc:
        b.add_rules(text, name="b")
    assert str(exc.value).startswith(message)
    _one_line(exc.value)
    out, err = capfd.readouterr()
    assert out == "" and err == ""  # ProbLog's stack dump never reaches the user
    assert b.marginals() == before and b.program(resolved=True) == program and [r.name for r in b.rules()] == ["a"]
    # the engine is still usable: a query with variables (which runs ProbLog's engine) answers
    assert list(b.query("cuboid(X)")["X"]) == ["o1", "o2", "o3", "o4"]


def test_closed_world_relation_in_a_body_and_unknown_fail(capfd) -> None:
    b = _small()
    # above/2 is a spatial relation with no fact in this scene: the rule is never derived, nothing breaks
    b.add_rules("high(X) :- above(X, Y).\nz(X) :- cube(X).", name="h")
    assert b.query("high(o1)") == 0.0 and b.query("z(o1)") == pytest.approx(b.query("cube(o1)"), abs=1e-12)  # exact: high(o1) is underivable: the engine's 0
    assert b.query("high(o2)") == 0.0 and len(b.query("z(X)")) == 4  # exact: high(o2) is underivable: the engine's 0
    with pytest.raises(UnknownName, match=r"'blue/1' \(did you mean cube/1\?; or, .*extend_vocabulary\(\['blue'\]\)"):
        b.add_rules("clash :- object(X), red(X), blue(X).")
    b.add_rules(":- unknown(fail).\nzz :- nothing.", name="u")  # undefined calls fail, as ProbLog is told
    assert b.query("zz") == 0.0  # exact: zz is underivable: the engine's 0
    assert capfd.readouterr() == ("", "")


def test_nonground_negation_query_is_one_line(capfd) -> None:
    b = _small()
    b.add_rules("cuboid(X) :- cube(X).\nbig(X) :- cuboid(X), red(X).", name="shapes")
    for _ in range(2):  # the second time too: the failed call left the engine clean
        with pytest.raises(ItlError, match=r"without a value for X .*bind X first, e.g. 'object\(X\), \\\+ red\(X\)'"):
            b.query("\\+ red(X)")
    assert capfd.readouterr() == ("", "")
    # bound first, it is an ordinary query: P(¬red(o)) per object
    table = b.query("object(X), \\+ red(X)")
    assert list(table["probability"]) == pytest.approx([1 - b.grounded_weights[f"red({o})"] for o in b.objects])


def test_readme_typo_example_and_rules_file_still_work(capfd) -> None:
    b = _small()
    with pytest.raises(UnknownName) as exc:
        b.add_rules("cuboid(X) :- cube(X).\nbig(X) :- cuboidd(X).\n", name="shapes")
    _one_line(exc.value)
    assert capfd.readouterr() == ("", "")
    b.add_rules("cuboid(X) :- cube(X).\nbig(X) :- cuboid(X).\n", name="shapes")
    assert b.query("big(o1)") == pytest.approx(b.query("cube(o1)"), abs=1e-12)


def test_evidence_as_a_list() -> None:
    b = _small()
    as_dict = b.query("red(o1)", evidence={"cube(o1)": True, "red(o2)": False})
    assert b.query("red(o1)", evidence=[("cube(o1)", True), ("red(o2)", False)]) == as_dict
    assert b.query("red(o1)", evidence=["cube(o1)", "red(o2)"]) == b.query("red(o1)", evidence="cube(o1), red(o2)")
    th = Theory.from_problog(PROGRAM)
    assert th.query("s", evidence=[("red(a)", True)]) == th.query("s", evidence="red(a)")
    with pytest.raises(ItlError, match=r"evidence item 3: expected an atom"):
        b.query("red(o1)", evidence=[3])
    with pytest.raises(InconsistentEvidence):
        b.query("red(o1)", evidence=[("cube(o1)", True), ("cube(o1)", False)])


def test_extend_vocabulary_with_a_derived_symbol_warns() -> None:
    b = _small()
    b.add_rules("blue(o1).", name="facts")
    with pytest.warns(UserWarning, match=r"'blue' is defined by rules 'facts', so it is derived, not grounded"):
        b.extend_vocabulary(["blue", "green"])
    assert b.vocabulary == ("red", "cube", "green") and b.query("blue(o1)") == 1.0  # exact: a fact of the rules: the engine's 1.0 (φ ∧ Δ is Δ)


def test_render_dot_without_graphviz_says_what_is_missing(monkeypatch) -> None:
    import builtins
    import types

    from itl.reasoning.dot import render_dot

    dot = _small().to_dot()
    real_import = builtins.__import__

    def no_graphviz(name, *args, **kwargs):
        if name == "graphviz":
            raise ImportError("No module named 'graphviz'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_graphviz)
    with pytest.raises(ItlError, match=r"needs the graphviz Python package, which is not installed \(pip install"):
        render_dot(dot)
    monkeypatch.setattr(builtins, "__import__", real_import)

    class ExecutableNotFound(RuntimeError):
        pass

    def version() -> None:
        raise ExecutableNotFound("failed to execute PosixPath('dot')")

    fake = types.SimpleNamespace(ExecutableNotFound=ExecutableNotFound, version=version)
    monkeypatch.setitem(sys.modules, "graphviz", fake)
    with pytest.raises(ItlError, match=r"needs Graphviz's dot program, which is not on PATH"):
        render_dot(dot)
