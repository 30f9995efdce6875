"""MAP_w(b) with a stated, canonical tie rule.

With all weights 0.5 many complete assignments are equally probable.  The engine's plain
max-product pass is deterministic but breaks ties by the circuit's structure ("first maximal
branch"), which changes when the circuit does.  The belief promises instead:

    among the most probable assignments, take the one that is lexicographically smallest with
    false < true, atoms in object-major order (all atoms of o1 in vocabulary order, then o2, ...).

This is one max-product pass whose values are (log weight, true atoms as a bit-vector in this
order) and one top-down decode (:mod:`itl.reasoning.maxproduct`); the lexicographic order is
compatible with the product over a decision's prime and sub, so the pass is exact for any vtree
and any atom order.  Probabilities within a relative :data:`TIE_RTOL` of each other count as equal
— the relative tolerance of the one tie rule of docs/method.md (Decisions and ties); its absolute
floor does not apply, as unnormalised weights have no scale.  Log weights are sums of ≤ a few
hundred float logs, whose rounding (~1e-13 relative) is far below it, while genuinely different
assignments of a belief differ by whole weight ratios.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from itl.reasoning.mpe_world import MpeWorld
from itl.ties import RTOL as TIE_RTOL

TIE_RULE = ("ties between equally probable assignments go to false, atom by atom in object-major order "
            "(o1's atoms first, each object's atoms in vocabulary order)")


def canonical_mpe(theory: Any, weights: Mapping[str, float], order: Sequence[str]) -> dict[str, bool]:
    """The MPE over ``order`` (the grounded atoms), ties broken as in :data:`TIE_RULE`.

    Other probabilistic atoms of the theory (e.g. members of a user's annotated disjunction) take
    part in the maximisation but are not reported; atoms of ``order`` the theory lacks are skipped.
    """
    known = set(theory.atoms)
    keys = [k for k in order if k in known]
    assign = theory.mpe_assignment(weights=weights, prefer_false=keys, tol=TIE_RTOL)
    return {k: bool(assign[k]) for k in keys}


def mpe_world(theory: Any, weights: Mapping[str, float], order: Sequence[str]) -> MpeWorld:
    """The canonical MPE (:func:`canonical_mpe`) as a belief shows it: ``assignment`` the grounded atoms
    (``order``), ``facts`` the rules' own probabilistic facts and AD members, ``derived`` the rule heads; its
    joint ``probability`` P(world, Δ) and ``conditional`` P(world | Δ)."""
    known = set(theory.atoms)
    keys = [k for k in order if k in known]
    world = theory.mpe(weights=weights, prefer_false=keys, tol=TIE_RTOL)
    grounded = set(keys)
    facts = {a: v for a, v in world.assignment.items() if a not in grounded}
    derived = {a: v for a, v in world.derived.items() if a not in grounded and a not in facts}
    return MpeWorld({k: world.assignment[k] for k in keys}, derived, world.probability, world.conditional, facts)


__all__ = ["TIE_RULE", "MpeWorld", "canonical_mpe", "mpe_world"]
