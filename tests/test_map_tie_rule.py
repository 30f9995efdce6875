"""MAP with the tie rule (one max-product pass) against brute-force enumeration in exact Fractions.

The cases are chosen to tie: weights 0.5 (and symmetric pairs 0.25/0.75), symmetric counting
constraints, annotated disjunctions whose members are not reported, user rules with derived atoms,
and tie orders that are *not* the circuit's variable order.
"""

from __future__ import annotations

import random

import numpy as np
import pytest

from itl.belief import Belief
from itl.belief.mpe import TIE_RTOL
from itl.logic.formula import And, Atom, Const, Count, Formula, Implies, Not, Or
from itl.reasoning import Theory
from itl.reasoning.oracle import Oracle


def atom(p: str, o: str) -> Atom:
    return Atom(p, (Const(o),))


def random_formula(rng: random.Random, atoms: list[Atom], depth: int = 2) -> Formula:
    if depth == 0 or rng.random() < 0.3:
        a = rng.choice(atoms)
        return a if rng.random() < 0.6 else Not(a)
    kind = rng.choice(["and", "or", "implies", "count", "count"])
    if kind == "count":  # symmetric: "exactly / at least / at most k of" a few atoms
        args = tuple(rng.sample(atoms, rng.randint(2, min(4, len(atoms)))))
        return Count(args, rng.choice(["==", ">=", "<="]), rng.randint(1, len(args) - 1))
    a, b = random_formula(rng, atoms, depth - 1), random_formula(rng, atoms, depth - 1)
    return {"and": And((a, b)), "or": Or((a, b)), "implies": Implies(a, b)}[kind]


def consistent_theory(rng: random.Random, text: str, atoms: list[Atom], n: int):
    th, formulas = Theory.from_problog(text), []
    while len(formulas) < n:
        f = random_formula(rng, atoms)
        try:
            th2 = th.conjoin(f)
        except Exception:  # noqa: BLE001 - inconsistent draws are redrawn
            continue
        th, formulas = th2, formulas + [f]
    return th, formulas


@pytest.mark.parametrize("seed", range(40))
def test_theory_mpe_tie_rule_equals_enumeration(seed: int) -> None:
    rng = random.Random(seed)
    objs = [f"o{i}" for i in range(1, rng.randint(2, 3) + 1)]
    preds = ["red", "cube", "blue"][: rng.randint(2, 3)]
    atoms = [atom(p, o) for o in objs for p in preds]
    weights = {a.key: rng.choice([0.5, 0.5, 0.5, 0.25, 0.75, 0.1]) for a in atoms}
    text = "".join(f"{w}::{k}.\n" for k, w in weights.items())
    if rng.random() < 0.4:  # an annotated disjunction: members take part, are not reported
        text += "0.25::ad_a; 0.25::ad_b; 0.5::ad_c.\n"
    th, formulas = consistent_theory(rng, text, atoms, rng.randint(1, 3))
    order = [a.key for a in atoms]
    if seed % 2:  # a tie order that is not the circuit's (alphabetical, object-major) order
        rng.shuffle(order)
    oracle = Oracle(text, formulas)
    got = th.mpe_assignment(prefer_false=order, tol=TIE_RTOL)
    assert {k: got[k] for k in order} == oracle.mpe_tie_rule(order)
    # the whole assignment (AD members included) is a most probable total choice
    assert oracle.weight_of(got) == oracle.mpe_value()


@pytest.mark.parametrize("seed", range(12))
def test_many_levels_and_nested_ties_equal_enumeration(seed: int) -> None:
    """Twelve atoms under counting constraints, in a fitted order: many vtree heights, several nodes per
    height, ties nested below ties; the pass (grouped by height) must pick what enumeration picks."""
    from itl.reasoning.vtree import FittedOrder

    rng = random.Random(1000 + seed)
    objs = [f"o{i}" for i in range(1, 5)]
    preds = ["red", "cube", "blue"]
    atoms = [atom(p, o) for o in objs for p in preds]
    weights = {a.key: rng.choice([0.5, 0.5, 0.25, 0.75]) for a in atoms}
    text = "".join(f"{w}::{k}.\n" for k, w in weights.items())
    formulas = [Count(tuple(And((atom(p, o), atom(q, o))) for o in objs), rng.choice(["==", ">=", "<="]),
                      rng.randint(1, 3))
                for p, q in rng.sample([("red", "cube"), ("blue", "red"), ("cube", "blue")], rng.randint(1, 2))]
    th = Theory.from_problog(text, order_key=FittedOrder(formulas))
    for f in formulas:
        th = th.conjoin(f)
    order = [a.key for a in atoms]
    rng.shuffle(order)
    oracle = Oracle(text, formulas)
    got = th.mpe_assignment(prefer_false=order, tol=TIE_RTOL)
    assert {k: got[k] for k in order} == oracle.mpe_tie_rule(order)
    world = th.mpe()  # no tie order: some most probable world, its probability exact
    assert oracle.weight_of(world.assignment) == oracle.mpe_value()


def test_ties_at_half_go_to_false_in_order() -> None:
    th = Theory.from_problog("0.5::a.\n0.5::b.\n0.5::c.\n").conjoin(Count((Atom("a", ()), Atom("b", ()),
                                                                              Atom("c", ())), "==", 1))
    assert th.mpe_assignment(prefer_false=["a", "b", "c"], tol=TIE_RTOL) == {"a": False, "b": False, "c": True}
    assert th.mpe_assignment(prefer_false=["c", "b", "a"], tol=TIE_RTOL) == {"a": True, "b": False, "c": False}


def test_plain_mpe_is_unchanged_without_a_tie_order() -> None:
    """Without prefer_false, Theory.mpe keeps the circuit's first-maximal-branch rule (agents use it)."""
    th = Theory.from_problog("0.3::a.\n0.8::b.\n").conjoin(Or((Atom("a", ()), Not(Atom("b", ())))))
    oracle = Oracle("0.3::a.\n0.8::b.\n", [Or((Atom("a", ()), Not(Atom("b", ()))))])
    world = th.mpe()
    assign, p = world.assignment, world.conditional
    want, pw = oracle.mpe()
    assert assign == want and p == pytest.approx(float(pw), abs=1e-12)


RULES = "cuboid(X) :- cube(X).\n"


@pytest.mark.parametrize("seed", range(20))
def test_belief_map_assignment_equals_enumeration(seed: int) -> None:
    rng = random.Random(seed)
    objs = [f"o{i}" for i in range(1, rng.randint(2, 3) + 1)]
    vocab = ["red", "cube", "blue"][: rng.randint(2, 3)]
    x = np.random.default_rng(seed).normal(size=(len(objs), 2))
    rules = [RULES] if seed % 3 == 0 else []
    b = Belief(objs, x, vocabulary=vocab, rules=rules)  # base weights: all 0.5, every model ties
    atoms = [atom(p, o) for o in objs for p in vocab]
    if rules:
        atoms += [atom("cuboid", o) for o in objs]  # derived atoms in Δ
    n = 0
    while n < rng.randint(1, 3):
        try:
            b.update(random_formula(rng, atoms))
        except Exception:  # noqa: BLE001 - inconsistent draws are redrawn
            continue
        n += 1
    for kind in ("base", "grounded"):
        oracle = Oracle(b.theory.program_text, weights=b.weights(kind))
        assert b.map_assignment(kind) == oracle.mpe_tie_rule(b.atoms())


def test_counting_adds_no_variables() -> None:
    """MAP over the belief's atoms is an MPE over all SDD variables: Count compiles by DP over the
    arguments (no auxiliary variables), derived atoms are functions of the facts, not variables."""
    objs = ["o1", "o2", "o3"]
    b = Belief(objs, np.eye(3), vocabulary=["red", "cube"], rules=[RULES])
    b.update(Count(tuple(atom("cuboid", o) for o in objs), "==", 2))
    b.update(Count(tuple(And((atom("red", o), atom("cube", o))) for o in objs), ">=", 1))
    assert sorted(at.name for at in b.theory._comp.atomics) == sorted(b.atoms())
