"""Descriptions: the surface structure of a referential expression and its logical form.

A :class:`Description` is what ``[not] Det Mod* Head [PP]`` says: whether it is negated, a
quantifier, the unary symbols in surface order (head last) and optionally a spatial relation to a
landmark description (itself a description, so it may be negated too).  It maps one-to-one onto
the LF shape of docs/method.md, Semantics::

    <Q x. φ(x)>                                       without a PP
    <Q x. Q' x1.(φ'(x1), φ(x) ∧ rel(x, x1))>          with a PP to the landmark <Q' x1. φ'(x1)>
    <Q x. neg(ψ)>                                     "not" before the expression <Q x. ψ>

Negation keeps the quantifier and negates the whole restrictor, as in the thesis's Appendix A:
"not a block above a sphere" = <_a_q x. neg(_a_q x1.(sphere(x1), block(x) ∧ above(x, x1)))>, the
objects that are not a block above a sphere.  A negated landmark negates the landmark's restrictor.
Variables are ``x`` for the referent and ``x1``, ``x2``, ... for landmarks by depth.
"""

from __future__ import annotations

from dataclasses import dataclass

from itl.language.vocabulary import RELATIONS
from itl.logic.formula import And, Atom, Formula, Not, Quantified, RefExpr, Var, conj
from itl.logic.quantifiers import Quantifier


@dataclass(frozen=True, slots=True)
class Description:
    quantifier: Quantifier
    symbols: tuple[str, ...]  # unary predicates of the referent, surface order, head last
    relation: str | None = None  # left, right, front, behind, above or below
    landmark: Description | None = None
    negated: bool = False  # "not" before the expression: the restrictor is negated

    def __post_init__(self) -> None:
        if (self.relation is None) != (self.landmark is None):
            raise ValueError("a description has both a relation and a landmark, or neither")
        if self.relation is not None and self.relation not in RELATIONS:
            raise ValueError(f"unknown spatial relation {self.relation!r}; expected one of {sorted(RELATIONS)}")

    def to_refexpr(self) -> RefExpr:
        """The logical form ``<Q x.φ>``."""
        var, rstr = self._restrictor(0)
        return RefExpr(self.quantifier, var, rstr)

    def _restrictor(self, depth: int) -> tuple[Var, Formula]:
        var = variable(depth)
        atoms = [Atom(s, (var,)) for s in self.symbols]
        if self.landmark is None:
            rstr = conj(*atoms)
        else:
            assert self.relation is not None
            lvar, lrstr = self.landmark._restrictor(depth + 1)
            body = conj(*atoms, Atom(self.relation, (var, lvar)))
            rstr = Quantified(self.landmark.quantifier, lvar, lrstr, body)
        return var, Not(rstr) if self.negated else rstr

    @classmethod
    def from_refexpr(cls, expr: RefExpr) -> Description:
        """Inverse of :meth:`to_refexpr` for LFs of that shape (any variable names)."""
        return _describe(expr.quantifier, expr.var, expr.rstr)


def variable(depth: int) -> Var:
    return Var("x" if depth == 0 else f"x{depth}")


def _describe(quantifier: Quantifier, var: Var, rstr: Formula) -> Description:
    if isinstance(rstr, Not):
        if isinstance(rstr.arg, Not):
            raise ValueError("not a referential expression of the English fragment: a double negation "
                             "(the fragment has 'not' once before an expression)")
        inner = _describe(quantifier, var, rstr.arg)
        return Description(inner.quantifier, inner.symbols, inner.relation, inner.landmark, negated=True)
    if isinstance(rstr, Quantified):
        landmark = _describe(rstr.quantifier, rstr.var, rstr.rstr)
        parts = rstr.body.args if isinstance(rstr.body, And) else (rstr.body,)
        relations = [a for a in parts if isinstance(a, Atom) and len(a.args) == 2]
        if len(relations) != 1 or relations[0].args != (var, rstr.var) or relations[0].pred not in RELATIONS:
            raise ValueError(f"not a referential expression of the English fragment: the body of the embedded "
                             f"quantifier must hold exactly one relation rel({var}, {rstr.var}) with rel in "
                             f"{sorted(RELATIONS)}")
        symbols = _unary_symbols([a for a in parts if a is not relations[0]], var)
        return Description(quantifier, symbols, relations[0].pred, landmark)
    parts = rstr.args if isinstance(rstr, And) else (rstr,)
    return Description(quantifier, _unary_symbols(list(parts), var))


def _unary_symbols(parts: list[Formula], var: Var) -> tuple[str, ...]:
    symbols = []
    for part in parts:
        if not (isinstance(part, Atom) and part.args == (var,)):
            raise ValueError(f"not a referential expression of the English fragment: expected unary atoms "
                             f"p({var}), got a {type(part).__name__}")
        symbols.append(part.pred)
    if not symbols:
        raise ValueError("not a referential expression of the English fragment: no head noun")
    return tuple(symbols)
