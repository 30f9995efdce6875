"""Analysis of a teacher correction "No. This is r_corr." pointing at o (docs/method.md, Analyses).

The first conjunct ξ(r_corr, {o}) is what the correction says; the second is the coherence
entailment of *when* it is said: right after a pick, o (the picked object) was not one to move —
¬φ_direct[x/o]; right after a place, o (the landmark used) is not the landmark — ¬φ_indirect[x/o];
after "I have finished the task." there is none (o is a direct object still to be moved).  An agent
without FSA of corrections (``with_coherence=False``) keeps only the first conjunct.
"""

from __future__ import annotations

from collections.abc import Sequence

from itl.analysis.reference import xi
from itl.logic.formula import Formula, RefExpr
from itl.logic.propositional import instantiate_ref
from itl.logic.simplify import mk_and, mk_not


def correction(corr: RefExpr, obj: str, objects: Sequence[str], wrong: RefExpr | None = None,
               semantic: bool = True, with_coherence: bool = True) -> Formula:
    """ξ(r_corr, {o}) ∧ ¬φ_wrong[x/o] — ``wrong`` is r_direct after a pick, r_indirect after a place,
    None after "I have finished" (then only ξ(r_corr, {o}))."""
    said = xi(corr, [obj], objects, semantic)
    if wrong is None or not with_coherence:
        return said
    return mk_and(said, mk_not(instantiate_ref(wrong, obj, objects)))
