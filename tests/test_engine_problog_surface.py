"""The engine as a ProbLog user sees it: ``Theory`` never shows ProbLog's internal atoms, ``Theory.mpe`` and
``Belief.mpe`` are :class:`MpeWorld` values with the joint and the conditional probability, ``explain`` reads
the MPE world, the rules' probabilistic facts are no "derived atoms", and exact zeros stay zeros (no residue
of 1 − p, no phantom "none chosen" branch of an annotated disjunction that sums to 1).  The tests fail on
the code before these changes (each says how), except the two guards of exact answers that already held
(an AD short of 1 keeps its "none" branch; tiny weights get the exact answer, not ProbLog's log-space one)."""

from __future__ import annotations

import random
from fractions import Fraction

import numpy as np
import pytest

from itl.belief import Belief
from itl.errors import InconsistentEvidence, ItlError
from itl.logic.formula import And, Atom, Const, Or
from itl.reasoning import Theory
from itl.reasoning.mpe_world import MpeWorld
from itl.reasoning.oracle import Oracle
from tests.test_infer_problog_surface import ALARM
from tests.test_reasoning_differential import problog_answer

REL = {"rel": 1e-9, "abs": 1e-12}
PROB_RULES = "0.3::a.\n0.6::r :- a.\n0.2::b.\nb :- r.\n0.4::c. 0.5::c.\nquery(b). query(r). query(c).\n"


def test_marginals_and_atoms_never_list_internal_atoms() -> None:
    """Fails before: ``choice(...)`` of the probabilistic rule and ``c#2`` were listed."""
    th = Theory.from_problog(PROB_RULES)
    m = th.marginals()
    assert set(m) == {"a", "b", "c", "r"} and set(th.atoms) == {"a", "b", "c"} == set(th.weights)
    want = {**problog_answer(PROB_RULES), "a": 0.3}  # (c: the query's, the or of its two facts)
    for k, v in m.items():
        assert v == pytest.approx(want[k], **REL), k
    assert th.entropy() == pytest.approx(sum(-p * np.log(p) - (1 - p) * np.log(1 - p)
                                             for p in (m["a"], m["b"], m["c"])), **REL)


def test_theory_mpe_is_an_mpe_world_with_joint_and_conditional() -> None:
    """Fails before: a bare tuple (world with choice atoms, conditional probability)."""
    th = Theory.from_problog(ALARM)
    world = th.mpe()
    assert isinstance(world, MpeWorld)
    assert world.assignment == {"burglary": True, "earthquake": False, "p_alarm1": True, "p_alarm2": True,
                                "p_alarm3": False}
    assert world.derived == {}  # (the queries are probabilistic facts; alarm is evidence, no query)
    assert world.probability == pytest.approx(0.36288, **REL)  # `problog mpe` prints 0.36288
    p_e = Fraction(7, 10) * (Fraction(2, 10) * Fraction(9, 10) + Fraction(8, 10) * Fraction(8, 10)) \
        + Fraction(3, 10) * Fraction(2, 10) * Fraction(1, 10)
    assert world.conditional == pytest.approx(float(Fraction(36288, 100000) / p_e), **REL)
    assert th.evidence_probability() == pytest.approx(float(p_e), **REL)
    rules = Theory.from_problog(PROB_RULES).mpe()
    assert set(rules.assignment) == {"a", "b", "c"} and set(rules.derived) == {"r"}
    assert "<b>MPE world</b>" in rules._repr_html_()


def test_mpe_assignment_never_lists_internal_atoms() -> None:
    assert set(Theory.from_problog(PROB_RULES).mpe_assignment()) == {"a", "b", "c"}


def test_negative_literal_forced_false_is_exactly_zero() -> None:
    """``n0 :- \\+ x0.`` where Δ forces x0: P(n0) is 0 exactly (a contradiction), where 1 − P(x0) left
    2.2e-16 before (P(x0) read as 0.9999999999999998 for these weights)."""
    ws = [0.56, 0.11, 0.37, 0.17]
    text = "".join(f"{w}::x{i}.\n" for i, w in enumerate(ws)) + "n0 :- \\+ x0.\nquery(n0).\n"
    x = [Atom(f"x{i}", ()) for i in range(4)]
    th = Theory.from_problog(text).conjoin(And((x[0], Or((x[1], x[2], x[3])))))
    assert th.marginals()["n0"] == 0.0  # exact: n0 is false in every model of Δ


@pytest.mark.parametrize("seed", range(6))
def test_forced_negative_literals_are_exact_zeros_on_random_weights(seed: int) -> None:
    rng = random.Random(seed)
    x = [Atom(f"x{i}", ()) for i in range(4)]
    for _ in range(40):  # (seed 2 meets a residue of 1 − p on the old reading at its 38th draw)
        ws = [round(rng.uniform(0.05, 0.95), 2) for _ in range(4)]
        text = "".join(f"{w}::x{i}.\n" for i, w in enumerate(ws)) + "n0 :- \\+ x0.\nquery(n0).\n"
        th = Theory.from_problog(text).conjoin(And((x[0], Or((x[1], x[2], x[3])))))
        assert th.marginals()["n0"] == 0.0  # exact: n0 is false in every model of Δ


AD = "0.57::d(1); 0.31::d(2); 0.12::d(3).\n"


def test_ad_summing_to_one_in_decimal_has_no_none_branch() -> None:
    """The floats of 0.57 + 0.31 + 0.12 sum to 0.9999999999999999: before, the "none chosen" branch kept
    1.1e-16 (``none`` printed 1.110223e-16 where ProbLog prints 0, and the evidence below was consistent)."""
    th = Theory.from_problog(AD + "none :- \\+ d(1), \\+ d(2), \\+ d(3).\nquery(none). query(d(1)).\n")
    m = th.marginals()
    assert m["none"] == 0.0  # exact: the AD's weights sum to 1, so some member is chosen
    assert m["d(1)"] == pytest.approx(0.57, **REL)
    assert float(Oracle(AD + "none :- \\+ d(1), \\+ d(2), \\+ d(3).\nquery(none).\n").marginals()["none"]) == 0.0  # exact: the oracle's Fraction 0
    with pytest.raises(InconsistentEvidence):  # as ProbLog: inconsistent evidence
        Theory.from_problog(AD + "low :- d(X).\nevidence(low,false).\nquery(d(1)).\n").marginals()


def test_ad_short_of_one_keeps_its_none_branch() -> None:
    th = Theory.from_problog("0.5::d(1); 0.3::d(2).\nnone :- \\+ d(1), \\+ d(2).\nquery(none).\n")
    assert th.marginals()["none"] == pytest.approx(0.2, **REL)


def test_tiny_weights_get_the_exact_answer() -> None:
    """ProbLog's log-space evaluation rounds 5e-10 to 0 (answers 0 and 1); the exact answer, which
    ``problog --nologspace`` gives too, is 1/3 and 2/3 (docs/commands.md says so)."""
    text = "5e-10::a. 1e-9::b. c :- a. c :- b. evidence(c).\nquery(a). query(b).\n"
    m = Theory.from_problog(text).marginals()
    want = Oracle(text).marginals()
    assert m["a"] == pytest.approx(float(want["a"]), rel=1e-6) and m["b"] == pytest.approx(float(want["b"]), rel=1e-6)
    assert m["a"] == pytest.approx(1 / 3, rel=1e-6)


# -- the belief ------------------------------------------------------------------------------------------
ON_RULES = """0.6::on(o1,o2). 0.7::on(o2,o4). 0.5::on(o3,o4).
above(X,Y) :- on(X,Y).
above(X,Z) :- on(X,Y), above(Y,Z).
plain(X) :- object(X), \\+ red(X).
"""


@pytest.fixture
def stacked() -> Belief:
    b = Belief(["o1", "o2", "o3", "o4"], [[.7, .2], [.1, .7], [.6, .1], [.9, .8]], tau=0.7)
    b.extend_vocabulary(["red", "cube"])
    b.add_rules(ON_RULES, name="stack")
    b.update(Atom("red", (Const("o2"),)))
    return b


def test_belief_mpe_separates_the_rules_facts_and_names_both_probabilities(stacked: Belief) -> None:
    """Fails before: the rules' facts were in ``derived``, and ``probability`` was the conditional one."""
    world = stacked.mpe()
    assert world.facts == {"on(o1,o2)": True, "on(o2,o4)": True, "on(o3,o4)": False} or \
        set(world.facts) == {"on(o1,o2)", "on(o2,o4)", "on(o3,o4)"}
    assert not set(world.facts) & set(world.derived)
    assert set(world.derived) >= {"above(o1,o4)", "plain(o2)"} and not any(k.startswith("on(") for k in world.derived)
    oracle = Oracle(stacked.theory.program_text, weights=stacked.weights("grounded"))
    assert world.conditional == pytest.approx(float(oracle.mpe_value()), **REL)
    assert world.probability == pytest.approx(float(oracle.mpe_value() * oracle.z), **REL)
    html = stacked._repr_html_()
    facts_at, derived_at = html.index("probabilistic facts of the rules"), html.index("derived atoms (rule heads)")
    assert "on(o1,o2)" in html[facts_at:derived_at] and "on(o1,o2)" not in html[derived_at:]
    assert "probabilistic facts of the rules" in world._repr_html_()


def test_explain_reads_the_mpe_world(stacked: Belief) -> None:
    """Fails before: explain said MAP false (it averaged over on/2) while the MPE world has it true."""
    world = stacked.mpe()
    for atom in ("above(o1,o4)", "above(o1,o2)", "on(o1,o2)", "plain(o1)"):
        value = world.facts.get(atom, world.derived.get(atom))
        assert stacked.explain(atom).map_value is value, atom


def test_belief_mpe_given_text_and_its_errors(stacked: Belief) -> None:
    """Fails before: ``given="red(o1)"`` was refused with the message of ``update``."""
    world = stacked.mpe(given="red(o1)")
    assert world.assignment["red(o1)"] is True
    same = stacked.mpe(given=Atom("red", (Const("o1"),)))
    assert same.assignment == world.assignment
    assert same.conditional == pytest.approx(world.conditional, **REL)
    with pytest.raises(ItlError, match=r"mpe\(given=\.\.\.\) takes a ground formula"):
        stacked.mpe(given=3)
    with pytest.raises(ItlError, match=r"map_assignment\(given=\.\.\.\)"):
        stacked.map_assignment(given=["red(o1)"])
    with pytest.raises(ItlError, match=r"mpe\(given=\.\.\.\).*redd"):
        stacked.mpe(given="redd(o1)")
