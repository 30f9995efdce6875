"""``itl infer`` answers as the ``problog`` command on files that consult others, on programs whose
grounding evidence propagation prunes, and on programs from ProbLog's own test suite; the reference
is ProbLog's pipeline as the command runs it (evidence propagated)."""

from __future__ import annotations

import random

import pytest
from problog import get_evaluatable
from problog.errors import ProbLogError
from problog.logic import Term
from problog.program import PrologFile

from itl.cli import main
from itl.errors import ItlError
from itl.reasoning import Theory
from itl.reasoning.ground_program import parse_term
from itl.reasoning.oracle import Oracle

TOL = 1e-9


def infer_lines(capsys, path) -> list[str]:
    assert main(["infer", str(path)]) == 0, capsys.readouterr().err
    return capsys.readouterr().out.splitlines()


def problog_lines(path) -> list[str]:
    """What the ``problog`` command prints for the file (same format as ``itl infer``)."""
    result = get_evaluatable("sdd").create_from(PrologFile(str(path)), propagate_evidence=True).evaluate()
    res = {str(k): float(v) for k, v in result.items()}
    width = max((len(q) for q in res), default=0)
    return [f"{q:>{width}}:\t{p:<10.8g}" for q, p in sorted(res.items())]


def test_consult_of_itself_loads_the_clauses_once(tmp_path, capsys):
    prog = tmp_path / "consult_self.pl"
    prog.write_text(":- consult('consult_self.pl').\n0.5::a.\nquery(a).\n")
    assert infer_lines(capsys, prog) == problog_lines(prog) == ["a:\t0.5       "]


def test_mutual_consult_loads_each_file_once(tmp_path, capsys):
    (tmp_path / "A.pl").write_text(":- consult('B.pl').\n0.5::a.\nquery(a).\n")
    (tmp_path / "B.pl").write_text(":- consult('A.pl').\n0.4::b.\nc :- a, b.\nquery(c).\n")
    lines = infer_lines(capsys, tmp_path / "A.pl")
    assert lines == problog_lines(tmp_path / "A.pl") == ["a:\t0.5       ", "c:\t0.2       "]


def test_relative_consult_resolves_against_the_files_folder(tmp_path, capsys, monkeypatch):
    sub = tmp_path / "b"
    sub.mkdir()
    (sub / "main.pl").write_text(":- consult('part.pl').\nquery(p).\n")
    (sub / "part.pl").write_text("0.3::p.\n")
    monkeypatch.chdir(tmp_path)  # the working directory is not the file's folder
    assert infer_lines(capsys, "b/main.pl") == problog_lines("b/main.pl") == ["p:\t0.3       "]


def test_use_module_of_itself_answers(tmp_path, capsys):
    prog = tmp_path / "um.pl"
    prog.write_text(":- use_module('um.pl').\n0.5::a.\nquery(a).\n")
    assert infer_lines(capsys, prog) == problog_lines(prog) == ["a:\t0.5       "]


def test_missing_consulted_file_is_one_line(tmp_path, capsys):
    prog = tmp_path / "m.pl"
    prog.write_text(":- consult('nowhere.pl').\nquery(a).\n")
    assert main(["infer", str(prog)]) == 1
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "nowhere.pl" in err


# ProbLog's test program findall_with_anonymous (restated): findall/3 over a goal with an anonymous
# variable, as the body of a probabilistic rule whose head carries the resulting list.
FINDALL_ANONYMOUS = """
pair(N, Y) :- between(1, 3, N), letter(Y).
letter(x).
letter(y).
0.4::collected(L) :- findall(N, pair(N, _), L).
query(collected(_)).
"""


def test_findall_with_anonymous_variable(tmp_path, capsys):
    prog = tmp_path / "findall.pl"
    prog.write_text(FINDALL_ANONYMOUS)
    lines = infer_lines(capsys, prog)
    assert lines == problog_lines(prog) == ["collected([1, 1, 2, 2, 3, 3]):\t0.4       "]
    marg = Theory.from_problog(FINDALL_ANONYMOUS).marginals()
    oracle = Oracle(FINDALL_ANONYMOUS).marginals()
    assert marg["collected([1, 1, 2, 2, 3, 3])"] == pytest.approx(float(oracle["collected([1, 1, 2, 2, 3, 3])"]), abs=TOL)


@pytest.mark.parametrize("key", ["f([1, 2])", "f([a], b)", "g([])", "left(o1,o2)", "n(-3, x)", "f(g(a),b)"])
def test_atom_strings_parse_as_problog_parses_them(key):
    """A list argument is one argument (it was split at its commas into names such as ``[1``)."""
    term = parse_term(key)
    assert term == Term.from_string(key) and term.arity == Term.from_string(key).arity


# evidence propagation prunes the grounding before a negative cycle or an undefined atom is reached,
# and drops the query instances the evidence rules out (a query with none left is listed unbound)
PRUNED = {
    "negative_cycle": "dom(b). 0.866::h(1); 0.083::h(d); 0.043::h(b). s1 :- s2. s2 :- s1. t :- t.\n"
                      "t :- dom(X), h(X), \\+s1. evidence(h(b), false). query(t).\n",
    "undefined_behind_false": "0.2::y. q :- y, h. query(q). evidence(y,false).\n",
    "instance_ruled_out": "0.5::h(c). 0.4::h(d). f(X) :- h(X). evidence(h(c), false). query(f(X)).\n",
    "no_instance_left": "0.5::h(c). f(X) :- h(X). evidence(h(c), false). query(f(X)).\n",
    "through_a_rule": "0.3::a. 0.4::b. c :- a, b. evidence(c). 0.5::d. e :- d, a. query(e). query(a).\n",
    "ad_member_ruled_out": "0.3::h(1); 0.5::h(2). evidence(h(2)). g(X) :- h(X). query(g(X)). query(h(1)).\n",
}


@pytest.mark.parametrize("name", sorted(PRUNED))
def test_evidence_propagation_as_the_problog_command(tmp_path, capsys, name):
    prog = tmp_path / f"{name}.pl"
    prog.write_text(PRUNED[name])
    assert infer_lines(capsys, prog) == problog_lines(prog)


def test_pruned_programs_listing_and_numbers():
    """The listing the command prints, and numbers checked by enumeration where the program has no
    negative cycle (the enumerator grounds as the engine does)."""
    th = Theory.from_problog(PRUNED["no_instance_left"])
    assert th.queries == ["f(X2)"] and th.marginals()["f(X2)"] == 0.0  # exact: no instance is left: the engine's 0
    text = PRUNED["through_a_rule"]
    oracle = Oracle(text).marginals()
    marg = Theory.from_problog(text).marginals()
    assert {q: marg[q] for q in ("a", "e")} == pytest.approx({q: float(oracle[q]) for q in ("a", "e")}, abs=TOL)
    assert marg["e"] == pytest.approx(0.5, abs=TOL) and marg["a"] == pytest.approx(1.0, abs=TOL)


def _evidence_program(rng: random.Random) -> str:
    """ADs (some with a body), a rule over their heads, evidence on members and rule heads."""
    lines = []
    for _ in range(rng.randint(1, 2)):
        heads = rng.sample(["h(1)", "h(2)", "h(3)", "k(1)", "k(2)"], rng.randint(2, 3))
        body = " :- b" if rng.random() < 0.3 else ""
        lines.append("; ".join(f"{rng.choice([0.1, 0.2, 0.3, 0.4])}::{h}" for h in heads) + body + ".")
    lines.append(f"{rng.choice([0.2, 0.6])}::b.")
    lines.append("g(X) :- h(X)." if rng.random() < 0.7 else "g(X) :- h(X), \\+k(X).")
    for _ in range(rng.randint(1, 2)):
        lines.append(f"evidence({rng.choice(['h(1)', 'h(2)', 'h(3)', 'k(1)', 'b', 'g(2)'])}, "
                     f"{rng.choice(['true', 'false'])}).")
    lines += [f"query({q})." for q in rng.sample(["g(X)", "h(1)", "h(2)", "k(X)", "b", "h(X)"], 2)]
    return ":- unknown(fail).\n" + "\n".join(lines) + "\n"


def test_seeded_evidence_on_ads_as_the_problog_command(tmp_path):
    """Same listing and numbers as the command (evidence propagated), and numbers as enumeration."""
    rng = random.Random(1)
    answered = 0
    for i in range(150):
        text = _evidence_program(rng)
        prog = tmp_path / f"e{i}.pl"
        prog.write_text(text)
        try:
            ref = problog_lines(prog)
        except ProbLogError:
            with pytest.raises(ItlError):
                Theory.from_problog(text).marginals()
            continue
        th = Theory.from_problog(text)
        marg = {q: th.marginals()[q] for q in th.queries}
        width = max((len(q) for q in marg), default=0)
        assert [f"{q:>{width}}:\t{p:<10.8g}" for q, p in sorted(marg.items())] == ref, text
        oracle = Oracle(text).marginals()
        for q, p in marg.items():
            assert p == pytest.approx(float(oracle[q]), abs=TOL), f"{q}\n{text}"
        answered += 1
    assert answered >= 100
