"""``Belief.mpe()``: the MPE world with its derived atoms and probability, against enumeration."""

from __future__ import annotations

import random

import numpy as np
import pytest

from itl.belief import Belief
from itl.logic.formula import Atom, Const, Or
from itl.reasoning.oracle import Oracle

RULES = "cuboid(X) :- cube(X).\nstack(X) :- cube(X), \\+red(X).\n"


def atom(p: str, o: str) -> Atom:
    return Atom(p, (Const(o),))


@pytest.mark.parametrize("seed", range(8))
def test_belief_mpe_equals_enumeration(seed: int) -> None:
    rng = random.Random(seed)
    objs = ["o1", "o2"]
    priors = {"red": rng.choice([0.2, 0.4, 0.65]), "cube": rng.choice([0.3, 0.7, 0.8])}
    b = Belief(objs, np.random.default_rng(seed).normal(size=(2, 3)), vocabulary=["red", "cube"], rules=[RULES],
               priors=priors)
    b.update(Or((atom("cube", rng.choice(objs)), atom("red", rng.choice(objs)))))
    shown: set[str] = set()
    for kind in ("base", "grounded"):
        got = b.mpe(kind)
        oracle = Oracle(b.theory.program_text, weights=b.weights(kind))
        assert got.assignment == oracle.mpe_tie_rule(b.atoms()) == b.map_assignment(kind)
        # conditional P(world | Δ); joint P(world, Δ) = conditional · P(Δ), what `problog mpe` prints
        assert got.conditional == pytest.approx(float(oracle.weight_of(got.assignment)), rel=1e-9)
        assert got.probability == pytest.approx(float(oracle.weight_of(got.assignment) * oracle.z), rel=1e-9)
        assert got.derived == oracle.queries_in(got.assignment) and got.facts == {}
        assert set(got.derived) == {f"{p}({o})" for p in ("cuboid", "stack") for o in objs}
        assert got.conditional == pytest.approx(float(oracle.mpe_value()), rel=1e-9)
        shown.update(k for k, v in got.derived.items() if v)
    assert shown  # some derived atom is true in some MPE world (the check above is not vacuous)
