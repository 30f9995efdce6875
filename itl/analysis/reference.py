"""Analysis of a referential expression with the teacher's pointing: ξ_base and ξ_sem (docs/method.md, Analyses).

ξ_base(r, D) says only that the designated objects satisfy φ.  ξ_sem adds what the quantifier
entails about the rest of the scene, which is where FSA gets its extra evidence ("the one red
cube" at o2 ⇒ no other object is a red cube).  If |D| is a size the quantifier can designate,
the models of ξ_sem(r, D) are exactly the models in which D is a referent of r.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable, Sequence

from itl.errors import SceneDescriptionError
from itl.logic.formula import Formula, RefExpr
from itl.logic.propositional import instantiate_ref
from itl.logic.simplify import mk_and, mk_count, mk_not


def check_designated(designated: Iterable[str], objects: Collection[str]) -> list[str]:
    """The designated ids, de-duplicated in order; SceneDescriptionError for an id that is not an object."""
    out = list(dict.fromkeys(designated))
    for o in out:
        if o not in objects:
            raise SceneDescriptionError(f"referent {o!r} is not an object of the scene (objects: {', '.join(objects)})")
    return out


def xi_base(ref: RefExpr, designated: Iterable[str], objects: Sequence[str]) -> Formula:
    """∧_{o∈D} φ[x/o]."""
    d = check_designated(designated, objects)
    return mk_and(*(instantiate_ref(ref, o, objects) for o in d))


def rest_of_scene(ref: RefExpr, designated: Iterable[str], objects: Sequence[str]) -> Formula:
    """What ``Q`` entails about the non-designated objects (⊤ for a, exactly, at least, at most)."""
    d = set(check_designated(designated, objects))
    others = [instantiate_ref(ref, o, objects) for o in objects if o not in d]
    q = ref.quantifier
    if q.kind in ("the", "both", "every"):
        return mk_and(*(mk_not(phi) for phi in others))
    if q.kind == "all_but":
        return mk_count(others, "==", q.n)  # type: ignore[arg-type]
    if q.kind == "of_the":
        return mk_count(others, "==", q.m - q.n)  # type: ignore[operator]
    return mk_and()


def xi_sem(ref: RefExpr, designated: Iterable[str], objects: Sequence[str]) -> Formula:
    """ξ_base(r, D) ∧ the quantifier's consequences for the objects outside D."""
    d = check_designated(designated, objects)
    return mk_and(xi_base(ref, d, objects), rest_of_scene(ref, d, objects))


def xi(ref: RefExpr, designated: Iterable[str], objects: Sequence[str], semantic: bool = True) -> Formula:
    """ξ_sem when ``semantic`` (an agent with FSA), else ξ_base.

    Remembered for an object *tuple* (as ``Belief.objects``): a decision builds ξ for every candidate
    referent of the act and again for the question on the same expression."""
    if not isinstance(objects, tuple):
        return (xi_sem if semantic else xi_base)(ref, designated, objects)
    d = tuple(designated)
    key = (ref, d, objects, semantic)
    hit = _XI.get(key)
    if hit is None:
        if len(_XI) >= _XI_LIMIT:
            _XI.clear()
        hit = _XI[key] = (xi_sem if semantic else xi_base)(ref, d, objects)
    return hit


_XI: dict[tuple[RefExpr, tuple[str, ...], tuple[str, ...], bool], Formula] = {}
_XI_LIMIT = 4096
