"""Differential test: Theory (the SDD fast path) against ProbLog's own pipeline on random programs.

The programs come from :mod:`tests.problog_programs`; the reference is ``get_evaluatable("sdd")``
on the same text.  Either both answer, with the same queries and probabilities within 1e-9, or both
refuse the program, ours with an ItlError of the matching kind.
"""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from problog import get_evaluatable
from problog.errors import InconsistentEvidenceError, InvalidValue, ProbLogError
from problog.program import PrologString

from itl.errors import InconsistentEvidence, ItlError
from itl.reasoning import Theory
from itl.reasoning.ground_program import ProgramError
from tests.problog_programs import program

TOL = 1e-9
PRELUDE = ":- unknown(fail).\n"  # atoms without clauses are false (as in ProbLog with this flag)


def problog_answer(text: str) -> dict[str, float] | ProbLogError:
    try:
        # as the `problog` command: evidence propagated before the queries are grounded
        result = get_evaluatable("sdd").create_from(PrologString(text), propagate_evidence=True).evaluate()
    except ProbLogError as exc:
        return exc
    except AssertionError:  # ProbLog 2.3.0 asserts on a TRUE child of an or-node (some cycles)
        assume(False)
    return {str(k): float(v) for k, v in result.items()}


def itl_answer(text: str) -> dict[str, float] | ItlError:
    try:
        th = Theory.from_problog(text)
        marg = th.marginals()
    except ItlError as exc:
        return exc
    return {q: marg[q] for q in th.queries}


def check_same(text: str, *, same_kind: bool = False) -> None:
    """Same answers, or both refuse; ``same_kind``: for the same reason (a program with two defects
    may be refused for either, so random programs only require a refusal)."""
    ref, got = problog_answer(text), itl_answer(text)
    if isinstance(ref, ProbLogError):
        assert isinstance(got, ItlError), f"ProbLog refuses ({ref}), itl answers {got}\n{text}"
        if same_kind and isinstance(ref, InconsistentEvidenceError):
            assert isinstance(got, InconsistentEvidence), f"{ref} vs {got!r}\n{text}"
        elif same_kind and isinstance(ref, InvalidValue):
            assert isinstance(got, ProgramError), f"{ref} vs {got!r}\n{text}"
        return
    assert not isinstance(got, ItlError), f"itl refuses ({got}), ProbLog answers {ref}\n{text}"
    assert got.keys() == ref.keys(), text
    for q, p in ref.items():
        assert got[q] == pytest.approx(p, abs=TOL), f"{q}: itl {got[q]} vs ProbLog {p}\n{text}"


# the reproducers of issue 14 (E1-E3, E6) and the shapes behind them
KNOWN = [
    "0.3::a. 0.4::a. query(a).",
    "0.3::a. a :- b. 0.5::b. query(a).",
    "0.3::a; 0.4::b. 0.5::a. query(a).",
    "0.6::a; 0.5::b. query(a).",  # over-weight AD of which ProbLog grounds one member: answered
    "0.6::a; 0.5::b. query(a). query(b).",  # ... and both: refused
    "z. evidence(z,false). query(z).",
    "0.0::a. evidence(a,true). query(a).",
    "1.0::a. 0.5::b. b :- \\+a. query(b).",
    "0.5*0.6::a. (1-0.2)::a. query(a).",
    "0.3::p(k1). p(X) :- q(X). 0.5::q(k1). 0.5::q(k2). query(p(X)).",
    "0.4::a. a :- b. b :- a. 0.2::b. evidence(b, false). query(a).",
    "0.3::c. r :- c. c :- r. 0.5::r. query(c). query(r).",
]


@pytest.mark.parametrize("text", KNOWN)
def test_known_programs_match_problog(text: str) -> None:
    check_same(PRELUDE + text, same_kind=True)


def test_a_cycle_problog_cannot_break_is_one_clear_error() -> None:
    # ProbLog 2.3.0 fails with an AssertionError on this program (a TRUE child of an or-node)
    text = PRELUDE + "p(k1).\np(X) :- q(X).\n0.75*0.0::q(k1).\nq(X) :- p(X).\nevidence(q(k1), false).\n"
    got = itl_answer(text)
    assert isinstance(got, ItlError)


def test_belief_marginal_of_an_atom_with_a_fact_and_a_rule() -> None:
    import numpy as np

    from itl.belief import Belief
    from itl.logic.formula import Atom, Const

    b = Belief(["o1"], np.ones((1, 2)), vocabulary=["cube"])
    b = b.add_rules("0.3::cuboid(o1).\ncuboid(X) :- cube(X).").update(Atom("cube", (Const("o1"),)))
    assert b.marginals("base")["cuboid(o1)"] == pytest.approx(b.con(Atom("cuboid", (Const("o1"),)), "base"))
    assert b.marginals("base")["cuboid(o1)"] == pytest.approx(1.0, abs=TOL)


@settings(max_examples=300, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(program())
@example("0.3::a. 0.4::a. query(a).\n")
def test_random_programs_match_problog(text: str) -> None:
    check_same(PRELUDE + text)
