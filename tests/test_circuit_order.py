"""The belief's circuit order: fitted to Δ's groups of related predicates and refitted when an Update joins two
(docs/method.md, Inference).  Every number equals the brute-force enumeration and the object-major
order's; only the circuit's size changes."""

from __future__ import annotations

import random

import numpy as np
import pytest

from itl.belief import Belief, BeliefConfig
from itl.benchmarking import workloads
from itl.errors import InconsistentEvidence, ItlError
from itl.logic.formula import And, Atom, Const, Count, Not, Or
from itl.reasoning.vtree import FittedOrder, constrained_groups
from tests.test_belief_update import con, map_model, models, random_formula

TOL = 1e-9


def atom(p: str, o: str) -> Atom:
    return Atom(p, (Const(o),))


def exactly(k: int, objects: list[str], *preds: str) -> Count:
    return Count(tuple(And(tuple(atom(p, o) for p in preds)) for o in objects), "==", k)


OBJS = [f"o{i}" for i in range(1, 5)]


def test_groups_are_what_non_literal_conjuncts_relate() -> None:
    f = And((atom("red", "o1"), Not(atom("blue", "o2")), exactly(1, OBJS, "red", "cube"),
             Or((atom("green", "o1"), atom("cylinder", "o2")))))
    groups = sorted(sorted(g) for g in constrained_groups([f]))
    assert groups == [["cube", "red"], ["cylinder", "green"]]  # blue: a literal only, no group


def test_fits_until_a_formula_joins_two_groups_or_starts_a_second_among_the_rest() -> None:
    delta = [exactly(1, OBJS, "red", "cube"), exactly(2, OBJS, "green")]
    order = FittedOrder(delta)
    assert order.fits(delta)
    assert order.fits([*delta, atom("blue", "o1"), Count((atom("red", "o1"), atom("cube", "o3")), ">=", 1)])
    assert order.fits([*delta, exactly(1, OBJS, "blue")])  # one new group among the rest: still fits
    assert not order.fits([*delta, exactly(1, OBJS, "red", "green")])  # joins two stretches
    assert not order.fits([*delta, exactly(1, OBJS, "red", "blue")])  # a group and the rest
    assert not order.fits([*delta, exactly(1, OBJS, "blue"), exactly(1, OBJS, "grey")])  # two groups in the rest
    # each group has its own stretch, in order of first use; the rest come last, object-major
    names = [f"{p}({o})" for o in OBJS for p in ("blue", "cube", "green", "red")]
    ranked = sorted(names, key=order)
    assert ranked[:8] == [f"{p}({o})" for o in OBJS for p in ("red", "cube")]
    assert ranked[8:12] == [f"green({o})" for o in OBJS]
    assert ranked[12:] == [f"blue({o})" for o in OBJS]


def belief(order: str, objects: list[str], symbols: list[str], seed: int) -> Belief:
    x = np.random.default_rng(seed).normal(size=(len(objects), 3))
    return Belief(objects, x, vocabulary=symbols, config=BeliefConfig(circuit_order=order))


@pytest.mark.parametrize("seed", range(30))
def test_both_orders_give_the_enumerations_numbers(seed: int) -> None:
    rng = random.Random(seed)
    objects = [f"o{i}" for i in range(1, rng.randint(2, 4) + 1)]
    symbols = ["red", "cube", "blue", "green"][: rng.randint(2, 4)]
    fitted, plain = belief("components", objects, symbols, seed), belief("alphabetical", objects, symbols, seed)
    atoms = [f"{p}({o})" for o in objects for p in symbols]
    delta = []
    for _ in range(rng.randint(2, 5)):
        f = random_formula(rng, objects, symbols, depth=3)
        if not models([*delta, f], atoms, dict.fromkeys(atoms, 0.5)):
            for b in (fitted, plain):
                with pytest.raises(InconsistentEvidence):
                    b.update(f)
            continue
        for b in (fitted, plain):
            b.update(f)
        delta.append(f)
        base = con(delta, atoms, dict.fromkeys(atoms, 0.5))
        wg = fitted.grounded_weights
        assert wg == pytest.approx(plain.grounded_weights, abs=1e-12)
        ref = con(delta, atoms, dict(wg))
        for b in (fitted, plain):
            assert b.labels() == pytest.approx(base, abs=TOL)
            assert b.marginals("grounded") == pytest.approx(ref, abs=TOL)
            assert b.map_assignment("grounded") == map_model(delta, atoms, dict(wg))


def test_an_update_that_joins_groups_refits_and_keeps_the_circuit_small() -> None:
    objects = [f"o{i}" for i in range(1, 9)]
    symbols = ["red", "cube", "green", "cylinder"]
    told = [exactly(1, objects, "red", "cube"), exactly(2, objects, "green", "cylinder"),
            exactly(1, objects, "red", "green")]
    fitted, plain = belief("components", objects, symbols, 0), belief("alphabetical", objects, symbols, 0)
    for f in told[:2]:
        fitted.update(f)
        plain.update(f)
    before = fitted.theory
    assert {frozenset(g) for g in before.order_key.groups} >= {frozenset({"red", "cube"}),
                                                              frozenset({"green", "cylinder"})}
    assert plain.theory.order_key is None
    h = fitted.hypothetical(told[2])
    assert h.theory.order_key is not before.order_key  # refitted: the formula joins two stretches
    assert h.marginals() == pytest.approx(plain.hypothetical(told[2]).marginals(), abs=1e-12)
    assert fitted.theory.size < plain.theory.size
    # the refit is kept with the theory: the same answer again reuses it
    assert fitted.hypothetical(told[2]).theory.order_key is h.theory.order_key


def test_the_stress_belief_is_smaller_fitted() -> None:
    w = workloads.make(8, 4, 13, seed=0)
    sizes = {}
    for order in ("components", "alphabetical"):
        b = Belief(w.objects, np.random.default_rng(0).normal(size=(8, 4)), vocabulary=w.predicates,
                   config=BeliefConfig(circuit_order=order))
        for f in [*w.base, w.utterances[0]]:
            b.update(f)
        sizes[order] = b.theory.size
    assert sizes["components"] * 4 < sizes["alphabetical"]


def test_a_belief_with_rules_keeps_the_object_major_order() -> None:
    b = Belief(["o1", "o2"], np.eye(2), vocabulary=["cube", "red"], rules=["cuboid(X) :- cube(X)."])
    b.update(exactly(1, ["o1", "o2"], "red", "cube"))
    assert b.theory.order_key is None


def test_the_order_persists_and_a_bad_one_is_refused(tmp_path) -> None:
    b = belief("alphabetical", ["o1", "o2"], ["red"], 0)
    path = tmp_path / "b.json"
    b.save(path)
    assert Belief.load(path).config.circuit_order == "alphabetical"
    c = belief("components", ["o1", "o2"], ["red"], 0)
    c.save(path)
    assert "circuit_order" not in path.read_text()
    with pytest.raises(ItlError, match="circuit order must be one of components, alphabetical"):
        BeliefConfig(circuit_order="random")
