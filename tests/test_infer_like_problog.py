"""``itl infer`` answers as the ``problog`` command on files that consult others, and on programs
from ProbLog's own test suite; the reference numbers are ProbLog's (``get_evaluatable``)."""

from __future__ import annotations

import pytest
from problog import get_evaluatable
from problog.logic import Term
from problog.program import PrologFile

from itl.cli import main
from itl.reasoning import Theory
from itl.reasoning.ground_program import parse_term
from itl.reasoning.oracle import Oracle

TOL = 1e-9


def infer_lines(capsys, path) -> list[str]:
    assert main(["infer", str(path)]) == 0, capsys.readouterr().err
    return capsys.readouterr().out.splitlines()


def problog_lines(path) -> list[str]:
    """What the ``problog`` command prints for the file (same format as ``itl infer``)."""
    result = get_evaluatable("sdd").create_from(PrologFile(str(path))).evaluate()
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
