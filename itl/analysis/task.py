"""The task instruction theory Φ(t) (docs/method.md, Analyses).

"Show me the two red cubes" is read as the sentence ``_the_2_q x.(red(x) ∧ cube(x), object(x))``:
exactly two objects are red cubes.  Rearrangement tasks ("move R1 to the left of R2") add that both
referents are non-empty and disjoint, because one object cannot be both moved and the landmark.
"""

from __future__ import annotations

from collections.abc import Sequence

from itl.logic.formula import OBJECT, Atom, Formula, Quantified, RefExpr
from itl.logic.propositional import instantiate_ref, propositionalise
from itl.logic.simplify import mk_and, mk_not, mk_or


def task_sentence(ref: RefExpr) -> Quantified:
    """``Q x.(φ, object(x))``: the instruction's presupposition as a closed sentence."""
    return Quantified(ref.quantifier, ref.var, ref.rstr, Atom(OBJECT, (ref.var,)))


def nonempty(ref: RefExpr, objects: Sequence[str]) -> Formula:
    """Some object satisfies φ."""
    return mk_or(*(instantiate_ref(ref, o, objects) for o in objects))


def disjoint(first: RefExpr, second: RefExpr, objects: Sequence[str]) -> Formula:
    """No object satisfies both restrictors."""
    return mk_and(*(mk_not(mk_and(instantiate_ref(first, o, objects), instantiate_ref(second, o, objects)))
                    for o in objects))


def task_theory(direct: RefExpr, objects: Sequence[str], indirect: RefExpr | None = None,
                rearrangement: bool | None = None) -> Formula:
    """Φ(t) for a task whose direct object is ``direct`` and whose landmark (if any) is ``indirect``.

    ``rearrangement`` defaults to whether there is an indirect referent; when true the referents
    are required to be non-empty (and disjoint, if there are two).
    """
    refs = [direct] if indirect is None else [direct, indirect]
    parts = [propositionalise(task_sentence(r), objects) for r in refs]
    if rearrangement if rearrangement is not None else indirect is not None:
        parts.extend(nonempty(r, objects) for r in refs)
        if indirect is not None:
            parts.append(disjoint(direct, indirect, objects))
    return mk_and(*parts)
