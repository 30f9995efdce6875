"""Variable order and vtree: object-major, so per-object constraints stay local in the circuit.

Counting constraints and per-object conjunctions (``red(o)∧cube(o)``) then compile to circuits of
width O(k) per object instead of exploding, which is the whole speed story of the engine.

Within one object the predicates come alphabetically (:func:`object_major_key`, the default) or,
given the formulas Δ will hold, in order of first use (:func:`first_use_key`): the two predicates of
a conjunct ``red(o)∧cube(o)`` then sit next to each other, which keeps the circuit smaller.  The
order is fixed when a program is compiled, before Δ arrives, so first use needs the formulas up
front (:func:`order_key`).

:func:`components_key` goes one step further: predicates that no formula of Δ relates (no counting
constraint or other non-literal conjunct mentions both, directly or through a chain) form separate
groups, each group gets its own stretch of the order (object-major within it).  An object-major
order interleaves independent counting constraints, so the circuit tracks the product of all their
partial counts; grouped, it tracks each group's counts one after the other, and the sizes add.

Every order gives the same numbers up to float rounding.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING

from pysdd.sdd import Vtree

from itl.errors import UnknownVtreeOrder
from itl.logic.atoms import parse_atom_key

if TYPE_CHECKING:
    from itl.logic.formula import Formula

_DIGITS = re.compile(r"(\d+)")

OrderKey = Callable[[str], object]

#: the predicate order within an object; alphabetical is the engine's default, fitted what a belief uses
#: (:class:`FittedOrder`: the components of Δ, refitted when a formula joins two)
VTREE_ORDERS = ("alphabetical", "first-use", "components", "fitted")


def natural(text: str) -> tuple:
    """``o10`` after ``o9``: digit runs compare as numbers."""
    return tuple(int(p) if p.isdigit() else p for p in _DIGITS.split(text))


@functools.lru_cache(maxsize=65536)
def split_atom(name: str) -> tuple[str, tuple[str, ...]]:
    """``left(o1,o2)`` -> ("left", ("o1", "o2")), ignoring a ``#...`` suffix of ProbLog's names."""
    return parse_atom_key(name.split("#", 1)[0])


@functools.lru_cache(maxsize=65536)
def object_major_key(name: str) -> tuple:
    """Sort key: constant arguments first (natural order), then the predicate."""
    pred, args = split_atom(name)
    return (tuple(natural(a) for a in args), natural(pred))


def first_use_ranks(formulas: Iterable[Formula]) -> dict[str, int]:
    """Each predicate's rank of first use: the atoms under counting constraints read first (formulas in
    order, each left to right: ``#[small(o1)∧red(o1), ...]`` ranks small, then red), then the other
    atoms the same way.  Counted conjuncts are what couples predicates of one object in the circuit."""
    formulas = list(formulas)
    rank: dict[str, int] = {}
    for f in formulas:
        for p in _predicates_in_order(f)[0]:
            rank.setdefault(p, len(rank))
    for f in formulas:
        for p in _predicates_in_order(f)[1]:
            rank.setdefault(p, len(rank))
    return rank


@functools.lru_cache(maxsize=4096)
def _predicates_in_order(formula: Formula) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(the counted predicates, all predicates) of ``formula`` in order of first appearance, left to right
    (remembered: a belief reads its Δ again at every refit)."""
    from itl.logic.formula import Count

    counted: dict[str, None] = {}
    stack: list[Formula] = [formula]
    while stack:  # pre-order, left to right
        f = stack.pop()
        if isinstance(f, Count):
            counted.update(dict.fromkeys(a.pred for a in f.atoms()))
        else:
            stack.extend(reversed(tuple(f.children())))
    return tuple(counted), tuple(dict.fromkeys(a.pred for a in formula.atoms()))


def first_use_key(formulas: Iterable[Formula]) -> OrderKey:
    """Sort key: constant arguments first (natural order), then the predicate's rank of first use
    (:func:`first_use_ranks`); predicates never used come last, in natural order."""
    rank = first_use_ranks(formulas)
    unused = len(rank)

    def key(name: str) -> tuple:
        pred, args = split_atom(name)
        return (tuple(natural(a) for a in args), rank.get(pred, unused), natural(pred))

    return key


def _conjuncts(f: Formula) -> Iterable[Formula]:
    """The top-level conjuncts of ``f`` (a conjunction does not relate its parts)."""
    from itl.logic.formula import And

    stack = [f]
    while stack:
        g = stack.pop()
        if isinstance(g, And):
            stack.extend(g.children())
        else:
            yield g


def predicate_groups(formulas: Iterable[Formula]) -> list[set[str]]:
    """Predicates related by ``formulas``: the connected components of "a conjunct that is not a
    literal mentions both" (a counting constraint relates all the predicates it counts); a predicate of
    literals only is a group of its own."""
    formulas = list(formulas)
    return _connected((sets for f in formulas for sets in relating_sets(f)),
                      (a.pred for f in formulas for a in f.atoms()))


def components_key(formulas: Iterable[Formula]) -> OrderKey:
    """Sort key: the predicate's group (:func:`predicate_groups`, ranked by the group's first use),
    then constant arguments (natural order), then first use within the group.  Predicates of no
    formula come last, object-major, in natural order."""
    formulas = list(formulas)
    first, rank = first_use_key(formulas), first_use_ranks(formulas)
    ranked = sorted(predicate_groups(formulas), key=lambda g: min(rank[p] for p in g))
    group_of = {p: i for i, g in enumerate(ranked) for p in g}
    unused = len(ranked)

    def key(name: str) -> tuple:
        return (group_of.get(split_atom(name)[0], unused), first(name))

    return key


@functools.lru_cache(maxsize=4096)
def relating_sets(formula: Formula) -> tuple[frozenset[str], ...]:
    """The predicates of each top-level conjunct of ``formula`` that is no literal (what the circuit must
    track together: a counting constraint's predicates, a disjunction's); remembered, as a decision asks
    it of the same Δ again and again."""
    from itl.logic.formula import Atom, Not

    return tuple(frozenset(a.pred for a in part.atoms()) for part in _conjuncts(formula)
                 if not (isinstance(part, Atom) or (isinstance(part, Not) and isinstance(part.arg, Atom))))


def constrained_groups(formulas: Iterable[Formula]) -> list[set[str]]:
    """The connected components of the predicates the formulas' non-literal conjuncts relate."""
    return _connected(sets for f in formulas for sets in relating_sets(f))


def _connected(linked: Iterable[Iterable[str]], alone: Iterable[str] = ()) -> list[set[str]]:
    """The connected components of "in one of the ``linked`` sets together" (union-find), plus each
    predicate of ``alone`` that no set links, on its own."""
    parent: dict[str, str] = {}

    def find(p: str) -> str:
        parent.setdefault(p, p)
        while parent[p] != p:
            parent[p] = parent[parent[p]]
            p = parent[p]
        return p

    for preds in linked:
        first = None
        for p in preds:  # (which member roots a group does not matter: groups are sets)
            if first is None:
                first = find(p)
            else:
                parent[find(p)] = find(first)
    for p in alone:
        find(p)
    groups: dict[str, set[str]] = {}
    for p in parent:
        groups.setdefault(find(p), set()).add(p)
    return list(groups.values())



class FittedOrder:
    """The circuit order a belief fits to its Δ: each group of predicates that Δ's non-literal conjuncts
    relate (a counting constraint's predicates, chained) gets its own stretch, ranked by first use, and the
    other predicates share a last stretch; object-major within each.  A stretch that tracks one group's
    partial counts at a time keeps independent constraints' circuit sizes additive.

    :meth:`fits` tells whether the order still suits a larger Δ: every group within one stretch, at most
    one group per stretch.  A new formula breaks it only when it relates two groups, or starts a second
    group among the other predicates; an Update then refits the order (a new circuit for Δ ∧ φ)."""

    __slots__ = ("_first", "block", "groups")

    def __init__(self, formulas: Iterable[Formula]):
        formulas = list(formulas)
        rank = first_use_ranks(formulas)
        groups = sorted(constrained_groups(formulas), key=lambda g: min(rank[p] for p in g))
        self.groups = tuple(frozenset(g) for g in groups)
        self.block: dict[str, int] = {p: i for i, g in enumerate(groups) for p in g}
        self._first = first_use_key(formulas)

    def __call__(self, name: str) -> tuple:
        return (self.block.get(split_atom(name)[0], len(self.groups)), self._first(name))

    def fits(self, formulas: Iterable[Formula]) -> bool:
        """Whether each group of ``formulas`` lies in one stretch and no stretch holds two."""
        rest = len(self.groups)
        seen: set[int] = set()
        for g in constrained_groups(formulas):
            blocks = {self.block.get(p, rest) for p in g}
            if len(blocks) > 1:
                return False
            b = blocks.pop()
            if b in seen:
                return False
            seen.add(b)
        return True


def order_key(order: str, formulas: Iterable[Formula] = ()) -> OrderKey | None:
    """The sort key of a named order (``None``: the default, alphabetical object-major);
    ``formulas`` are what first use reads."""
    if order == "alphabetical":
        return None
    if order == "first-use":
        return first_use_key(formulas)
    if order == "components":
        return components_key(formulas)
    if order == "fitted":
        return FittedOrder(formulas)
    raise UnknownVtreeOrder(f"vtree order: expected one of {', '.join(VTREE_ORDERS)}, got {order!r}")


def build_vtree(
    names: Sequence[str], order_key: OrderKey | None = None, kind: str = "right"
) -> tuple[Vtree, list[int]]:
    """Vtree over variables 1..n (variable i+1 is ``names[i]``) in ``order_key`` order."""
    key = order_key or object_major_key
    order = sorted(range(len(names)), key=lambda i: (key(names[i]), i))
    var_order = [i + 1 for i in order]
    if not var_order:  # PySDD needs at least one variable
        var_order = [1]
    return Vtree(var_count=len(var_order), var_order=var_order, vtree_type=kind), var_order
