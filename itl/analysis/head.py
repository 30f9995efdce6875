"""The head-only reading of a referential expression: the NAACL 2022 baseline π_head (docs/method.md, Agents).

"the one red cube to the left of every dotted cylinder" read as "the one red cube": the expression's
quantifier over the head's own properties, with every prepositional phrase dropped.  In the LF
``<Q x. Q' x1.(φ'(x1), φ(x) ∧ rel(x, x1))>`` the PP is the embedded quantifier over another variable;
its restrictor (the landmark) goes, and of its body only the conjuncts about x alone (φ(x)) stay.
Conjuncts that mention x only and hold no PP shape (e.g. a negation, once the fragment has one) are
kept as they are.  Messages are read the same way, so an agent switch (``AgentSpec.head_only``) is all
π_head needs: every analysis downstream (Φ(t), ξ, the MAP referent) sees the head-only expression.
"""

from __future__ import annotations

from dataclasses import replace

from itl.logic.formula import OBJECT, And, Atom, Formula, Quantified, RefExpr, Var, conj


def _head_conjuncts(f: Formula, var: Var) -> list[Formula]:
    if isinstance(f, And):
        return [g for c in f.args for g in _head_conjuncts(c, var)]
    if isinstance(f, Quantified) and f.var != var:  # a PP: keep what its body says of the referent alone
        return _head_conjuncts(f.body, var)
    return [f] if f.free_vars() <= {var} else []


def head_only(ref: RefExpr) -> RefExpr:
    """``<Q x. φ_head(x)>``: ``ref`` without its prepositional phrases (``ref`` itself if it has none)."""
    parts = _head_conjuncts(ref.rstr, ref.var) or [Atom(OBJECT, (ref.var,))]
    rstr = conj(*parts)
    return ref if rstr == ref.rstr else RefExpr(ref.quantifier, ref.var, rstr)


def without_pps(message: object) -> object:
    """A teacher message with the head-only reading of each referential expression it carries
    (``ref``, ``target``, ``landmark`` fields); other messages unchanged."""
    fields = {k: head_only(getattr(message, k)) for k in ("ref", "target", "landmark")
              if isinstance(getattr(message, k, None), RefExpr)}
    return replace(message, **fields) if fields else message  # type: ignore[type-var]
