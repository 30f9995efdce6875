"""Brute-force weighted model enumeration: the exact oracle every faster engine is tested against.

Exponential in the number of atoms that occur in the formula and deliberately simple.  Arithmetic
is in ``Fraction`` (a float weight converts exactly), so results are exact up to the final
conversion to float.  Atoms that do not occur in the formula are independent of it, so their
marginal is their prior weight and they are not enumerated.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from fractions import Fraction
from itertools import product

from itl.errors import InconsistentEvidence, ItlError
from itl.logic.formula import Formula
from itl.logic.propositional import ground_atoms, holds


def _weight(weights: Mapping[str, float | Fraction] | None, key: str) -> Fraction:
    w = Fraction(0.5) if weights is None or key not in weights else Fraction(weights[key])
    if not 0 <= w <= 1:
        raise ItlError(f"weight of {key} must be a probability in [0, 1], not {float(w)}")
    return w


def worlds(atoms: Sequence[str]) -> Iterator[frozenset[str]]:
    """Every subset of ``atoms`` (as the set of true atoms), in a fixed order."""
    for bits in product((False, True), repeat=len(atoms)):
        yield frozenset(a for a, b in zip(atoms, bits, strict=True) if b)


def models(formula: Formula, atoms: Sequence[str]) -> Iterator[frozenset[str]]:
    """The worlds over ``atoms`` in which ``formula`` holds; the formula may use no other atoms."""
    _check_atoms(formula, atoms)
    for world in worlds(atoms):
        if holds(formula, world):
            yield world


def _check_atoms(formula: Formula, atoms: Sequence[str]) -> list[str]:
    present = [a.key for a in ground_atoms(formula)]
    missing = sorted(set(present) - set(atoms))
    if missing:
        raise ItlError(f"formula mentions atoms that are not enumerated: {', '.join(missing)}")
    return present


def probability(formula: Formula, weights: Mapping[str, float | Fraction] | None = None) -> Fraction:
    """P(formula) when each atom it mentions is independently true with its weight (default 0.5), exactly."""
    relevant = list(dict.fromkeys(a.key for a in ground_atoms(formula)))
    w = {a: _weight(weights, a) for a in relevant}
    total = Fraction(0)
    for world in worlds(relevant):
        if holds(formula, world):
            total += _mass(world, relevant, w)
    return total


def _mass(world: frozenset[str], atoms: Sequence[str], w: Mapping[str, Fraction]) -> Fraction:
    mass = Fraction(1)
    for a in atoms:
        mass *= w[a] if a in world else 1 - w[a]
    return mass


def weighted_marginals(formula: Formula, atoms: Sequence[str],
                       weights: Mapping[str, float | Fraction] | None = None) -> tuple[Fraction, dict[str, Fraction]]:
    """(Z, P(atom | formula) for every atom), exactly; Z is the weighted model count of the formula."""
    present = _check_atoms(formula, atoms)
    relevant = list(dict.fromkeys(present))
    w = {a: _weight(weights, a) for a in atoms}
    z = Fraction(0)
    true_mass = {a: Fraction(0) for a in relevant}
    for world in worlds(relevant):
        if not holds(formula, world):
            continue
        mass = _mass(world, relevant, w)
        z += mass
        for a in world:
            true_mass[a] += mass
    if z == 0:
        raise InconsistentEvidence("the formula has no model with non-zero weight", culprit=formula)
    return z, {a: (true_mass[a] / z if a in true_mass else w[a]) for a in atoms}


def marginals_by_enumeration(formula: Formula, atoms: Sequence[str],
                             weights: Mapping[str, float | Fraction] | None = None) -> dict[str, float]:
    """P(atom | formula) for every atom in ``atoms`` (prior weights default to 0.5), as floats."""
    _, marg = weighted_marginals(formula, atoms, weights)
    return {a: float(p) for a, p in marg.items()}
