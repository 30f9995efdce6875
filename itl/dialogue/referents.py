"""The candidate referents of an expression that have non-zero probability under the belief.

An answer to "Show me every cube." (or the teacher's feedback to an act) points at r's true referent.
Enumerating all 2^|O| subsets would build a hypothetical belief for each; instead the referent is
decided object by object — φ[x/o] true or false — and a branch is cut as soon as the circuit gives
its partial assignment probability zero (exactly: the conjoined SDD is false) or the quantifier's
size bounds rule it out.  The leaves are exactly the designations D with CON_{w}(ξ_sem(r, D) | b) > 0
(for `every` / `the n`: D is the set of satisfiers; for `a` read as a set: likewise), each with
that probability.  The search costs an apply per visited node (each child conjoins one literal onto its
parent's circuit, :meth:`Belief.refinement`), i.e. O(|leaves|·|O|), and a WMC pass per leaf: when every
literal has a non-zero weight a circuit that is not false has a non-zero WMC, so inner nodes need no pass
(under other weights each node has its pass).

For an expression answered by one object (exploration with `a`, `a` under the ``member`` reading)
the candidates are the objects o with CON(φ[x/o] | b) > 0.

``given`` (a formula ψ) makes every probability joint, CON(ψ ∧ …): the referents of a second expression
jointly with an event about the first (rearrangement's (direct, landmark) pairs), by the same search
started from Δ ∧ ψ.
"""

from __future__ import annotations

from dataclasses import dataclass

from itl.belief.state import Belief, Refinement, WeightKind
from itl.errors import ItlError
from itl.logic.formula import Formula, RefExpr
from itl.logic.propositional import instantiate_ref
from itl.logic.quantifiers import Quantifier
from itl.logic.simplify import mk_not

EXACT_KINDS = ("every", "the", "both")  # quantifiers whose referent is the whole satisfier set


@dataclass(frozen=True)
class CandidateReferent:
    """A designation D (objects in scene order) and CON_w(D is r's referent | b)."""

    objects: tuple[str, ...]
    probability: float


def size_bounds(q: Quantifier, n_objects: int) -> tuple[int, int]:
    """The sizes a referent set of ``q`` may have (as the whole satisfier set)."""
    if q.kind == "every":
        return 1, n_objects
    if q.kind == "the":
        return q.n, q.n  # type: ignore[return-value]
    if q.kind == "both":
        return 2, 2
    raise ItlError(f"no candidate referents for quantifier {q.symbol} (expected one of {', '.join(EXACT_KINDS)})")


def satisfier_sets(belief: Belief, ref: RefExpr, quantifier: Quantifier | None = None,
                   kind: WeightKind = "grounded", given: Formula | None = None) -> list[CandidateReferent]:
    """Every D with CON_w(ψ ∧ ∧_{o∈D} φ[x/o] ∧ ∧_{o∉D} ¬φ[x/o] | b) > 0 whose size ``quantifier`` (default:
    r's) admits, in depth-first order (φ true before false, objects in scene order); ψ = ``given`` or ⊤."""
    q = quantifier or ref.quantifier
    key = ("satisfier-sets", ref, q, kind, given)
    known = belief.query_memo(key)
    if known is not None:  # the act and the question on the same expression ask for the same sets
        return list(known)
    objects = belief.objects
    lo, hi = size_bounds(q, len(objects))
    phis = [instantiate_ref(ref, o, objects) for o in objects]
    negs = [mk_not(phi) for phi in phis]
    out: list[CandidateReferent] = []

    def search(i: int, chosen: tuple[str, ...], prefix: Refinement) -> None:
        if len(chosen) > hi or len(chosen) + (len(objects) - i) < lo:
            return
        if i == len(objects):
            p = prefix.probability  # 0 if any prefix's is: the leaves of pruning at every step
            if p > 0.0:
                out.append(CandidateReferent(chosen, p))
            return
        for truth in (True, False):
            nxt = prefix.conjoin(phis[i] if truth else negs[i])
            if not nxt.excluded:  # the WMC pass is left to the leaves
                search(i + 1, (*chosen, objects[i]) if truth else chosen, nxt)

    root = belief.refinement(kind)
    search(0, (), root if given is None else root.conjoin(given))
    belief.query_memo(key, tuple(out))
    return out


def single_satisfiers(belief: Belief, ref: RefExpr, kind: WeightKind = "grounded", given: Formula | None = None
                      ) -> list[CandidateReferent]:
    """Every object o with CON_w(ψ ∧ φ[x/o] | b) > 0 (the answers that point at one satisfier); ψ = ``given``
    or ⊤."""
    out = []
    root = None if given is None else belief.refinement(kind).conjoin(given)
    for o in belief.objects:
        phi = instantiate_ref(ref, o, belief.objects)
        p = belief.con(phi, kind) if root is None else root.conjoin(phi).probability
        if p > 0.0:
            out.append(CandidateReferent((o,), p))
    return out
