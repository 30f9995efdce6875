"""The clause database ProbLog's engine grounds from, with its argument index built on first search: the same
nodes, the same search results in the same order, and no copy when the engine prepares it again.

The ground formula built through it is compared with ProbLog's own pipeline in ``test_program_text.py``.
"""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st
from problog.clausedb import ClauseDB
from problog.engine import DefaultEngine
from problog.logic import Term, Var
from problog.program import PrologString

from itl.reasoning.clause_db import ClauseDatabase, Engine, LazyClauseIndex
from itl.reasoning.ground_program import LABEL, GroundProgram

_ARG = st.sampled_from(["a", "b", "o1", "X", "_", "3", "0.5", "f(a)", "f(X)", "'Q'", "[]", "[a,b]"])
_FACT = st.builds(lambda p, f, args: (f"{p}::" if p else "") + f + (f"({','.join(args)})" if args else "") + ".",
                  st.sampled_from([None, "0.5", "1.0", "t(0.2)"]), st.sampled_from(["p", "q"]),
                  st.lists(_ARG, min_size=2, max_size=2))
_CLAUSE = st.sampled_from(["p(X, Y) :- q(Y, X).", "q(a, b) :- true.", "0.3::p(b, X) :- q(X, a).", "0.4::q(c, c); 0.6::q(c, d)."])


def _problogs(text: str) -> ClauseDB:
    return DefaultEngine().prepare(PrologString(text))


def _nodes(db: ClauseDB) -> list[str]:
    return [repr(n) for _, n in db.enum_nodes()]


@settings(max_examples=200, deadline=None)
@given(st.lists(st.one_of(_FACT, _FACT, _CLAUSE), min_size=1, max_size=12),
       st.lists(st.tuples(st.sampled_from(["p", "q"]), _ARG, _ARG), min_size=1, max_size=6))
def test_nodes_and_searches_are_problogs(lines: list[str], searches: list[tuple[str, str, str]]) -> None:
    text = "\n".join(lines) + "\n"
    ours, theirs = Engine().prepare(PrologString(text)), _problogs(text)
    assert type(ours) is ClauseDatabase
    assert _nodes(ours) == _nodes(theirs)
    for functor, *args in searches:  # a call's bound arguments select the clauses it may match
        pattern = [None if a in ("X", "_") else Term.from_string(a) for a in args]
        node = ours.find(Term(functor, None, None))
        assert node == theirs.find(Term(functor, None, None))
        if node is None or not ours.get_node(node):  # never defined (or only called: an empty head node)
            continue
        mine, problogs = ours.get_node(node).children, theirs.get_node(node).children
        assert isinstance(mine, LazyClauseIndex)
        assert list(mine.find(pattern)) == list(problogs.find(pattern)), (functor, args)


def test_clauses_added_after_a_search_are_found() -> None:
    db = Engine().prepare(PrologString("p(a, b).\np(b, c).\n"))
    clauses = db.get_node(db.find(Term("p", None, None))).children
    assert [db.get_node(i).args for i in clauses.find([Term("b"), None])] == [(Term("b"), Term("c"))]
    db.add_fact(Term("p", Term("b"), Term("d")))
    db.add_fact(Term("p", Term("b"), Var("Z")))  # a variable: ProbLog makes it a clause
    found = [db.get_node(i) for i in clauses.find([Term("b"), None])]
    assert [type(n).__name__ for n in found] == ["fact", "fact", "clause"]
    assert [n.args[1] for n in found[:2]] == [Term("c"), Term("d")]


def test_the_engine_grounds_from_the_database_it_prepared() -> None:
    engine = Engine()
    db = engine.prepare(PrologString("0.5::p(a).\nq(X) :- p(X).\n"))
    assert engine.prepare(db) is db  # no copy of the whole database for each grounding
    gp = GroundProgram("0.5::p(a).\nq(X) :- p(X).\nquery(q(a)).\n")
    assert type(gp.db) is ClauseDatabase and gp.queries == [("q(a)", gp.atom_node("p(a)"))]


def test_fact_names_print_as_problog_prints_them() -> None:
    text = "object(o1).\nobject('O 2').\nleft(o1,[]).\n0.5::red(o1).\n0.5::n(3).\n0.5::f(g(a)).\n0.5::z.\n"
    gp = GroundProgram(text)
    for name, _ in gp.lf.get_names(LABEL):
        fresh = Term(name.functor, *name.args)  # printed by ProbLog's printer
        assert str(name) == str(fresh) and hash(name) == hash(fresh) and name.reprhash == hash(str(fresh))
    assert set(gp._nodes) == {"object(o1)", "object('O 2')", "left(o1,[])", "red(o1)", "n(3)", "f(g(a))", "z"}
