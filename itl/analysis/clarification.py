"""Answers to the learner's clarification question "is this r?" while pointing at o (docs/method.md, Analyses)."""

from __future__ import annotations

from collections.abc import Sequence

from itl.analysis.reference import check_designated
from itl.logic.formula import Formula, RefExpr
from itl.logic.propositional import instantiate_ref
from itl.logic.simplify import mk_not


def clarification_answer(ref: RefExpr, obj: str, answer: bool, objects: Sequence[str]) -> Formula:
    """Yes ⇒ φ[x/o]; No ⇒ ¬φ[x/o].  The quantifier of r plays no role: o alone is asked about."""
    check_designated([obj], objects)
    phi = instantiate_ref(ref, obj, objects)
    return phi if answer else mk_not(phi)
