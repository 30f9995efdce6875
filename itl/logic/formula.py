"""Formula trees: the one representation every layer of itl shares.

Terms are variables or constants; formulas are atoms, the connectives, generalized quantifiers
``Q x.(restrictor, body)`` and, after propositionalisation, compact counting constraints
``Count(args, op, k)`` ("exactly/at least/at most k of args hold").  All nodes are immutable and
hashable so they can be used as cache keys by the reasoning engine.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import Any, Literal

from itl.logic.atoms import atom_key, parse_atom_key
from itl.logic.quantifiers import Quantifier
from itl.logic.symbols import ASCII, UNICODE

OBJECT = "object"  # the special predicate true of every object


@dataclass(frozen=True, slots=True)
class Var:
    name: str

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True, slots=True)
class Const:
    name: str

    def __str__(self) -> str:
        return self.name


Term = Var | Const


def _hash_cached(cls: type) -> type:
    """Remember a node's hash once computed (the dataclass's own value, over the compared fields).

    Formulas are dictionary keys all the way down (the compiler's memo, the decision's hypothetical
    entropies, the simplifier's de-duplication); a frozen dataclass recomputes its hash over the whole
    subtree on every lookup, which made hashing a large share of an update.  The remembered hash is
    not pickled: string hashes differ between processes (a worker recomputes it)."""
    plain = cls.__hash__
    names = tuple(f.name for f in fields(cls) if f.name != "_hash")

    def __hash__(self: Any) -> int:
        h = self._hash
        if h is None:
            h = plain(self)
            object.__setattr__(self, "_hash", h)
        return h

    def __getstate__(self: Any) -> list[Any]:
        return [getattr(self, n) for n in names]

    def __setstate__(self: Any, state: Sequence[Any]) -> None:
        for n, v in zip(names, state, strict=True):
            object.__setattr__(self, n, v)
        object.__setattr__(self, "_hash", None)

    cls.__hash__, cls.__getstate__, cls.__setstate__ = __hash__, __getstate__, __setstate__  # type: ignore[method-assign]
    return cls


class Formula:
    """Base class of formula nodes (see subclasses)."""

    __slots__ = ()

    def children(self) -> tuple[Formula, ...]:
        """The direct subformulas, left to right (the generic traversal: see :func:`fold`)."""
        return ()

    def rebuild(self, children: Sequence[Formula]) -> Formula:
        """The same node over new ``children`` (same length as :meth:`children`); leaves return self."""
        return self

    def truth(self, values: Iterator[bool]) -> bool:
        """Truth of a connective from its children's truth values, consumed lazily (short-circuit)."""
        raise TypeError(f"{type(self).__name__} has no truth function of its children")

    def free_vars(self) -> frozenset[Var]:
        out: frozenset[Var] = frozenset()
        for child in self.children():
            out |= child.free_vars()
        return out

    def atoms(self) -> Iterator[Atom]:
        """All atom occurrences, left to right (may repeat)."""
        for child in self.children():
            yield from child.atoms()

    def predicates(self) -> set[tuple[str, int]]:
        return {(a.pred, len(a.args)) for a in self.atoms()}

    def substitute(self, mapping: Mapping[Var, Term]) -> Formula:
        """Capture-avoiding for our use: quantified variables shadow the mapping."""
        return self.rebuild(tuple(c.substitute(mapping) for c in self.children()))

    def is_ground(self) -> bool:
        return not self.free_vars() and not any(isinstance(t, Var) for a in self.atoms() for t in a.args)

    def __and__(self, other: Formula) -> Formula:
        return And((self, other))

    def __or__(self, other: Formula) -> Formula:
        return Or((self, other))

    def __invert__(self) -> Formula:
        return Not(self)

    def __str__(self) -> str:  # thesis notation
        return to_string(self)

    # binding strength in LF text (higher binds tighter); connectives override it
    _level = 5

    def _text(self, sym: Mapping[str, str]) -> str:
        raise TypeError(f"cannot print {type(self).__name__}")


@dataclass(frozen=True, slots=True)
class Top(Formula):
    """The true formula (empty conjunction)."""

    def truth(self, values: Iterator[bool]) -> bool:
        return True

    def _text(self, sym: Mapping[str, str]) -> str:
        return sym["true"]


@dataclass(frozen=True, slots=True)
class Bottom(Formula):
    """The false formula (empty disjunction)."""

    def truth(self, values: Iterator[bool]) -> bool:
        return False

    def _text(self, sym: Mapping[str, str]) -> str:
        return sym["false"]


TRUE = Top()
FALSE = Bottom()


@_hash_cached
@dataclass(frozen=True, slots=True)
class Atom(Formula):
    pred: str
    args: tuple[Term, ...]
    _hash: int | None = field(default=None, init=False, repr=False, compare=False)

    def free_vars(self) -> frozenset[Var]:
        return frozenset(t for t in self.args if isinstance(t, Var))

    def atoms(self) -> Iterator[Atom]:
        yield self

    def substitute(self, mapping: Mapping[Var, Term]) -> Formula:
        return Atom(self.pred, tuple(mapping.get(t, t) if isinstance(t, Var) else t for t in self.args))

    @property
    def key(self) -> str:
        """ProbLog-style ground name, e.g. ``red(o1)`` or ``left(o1,o2)`` (:mod:`itl.logic.atoms`)."""
        return atom_key(self.pred, *(t.name for t in self.args))

    @classmethod
    def from_key(cls, key: str) -> Atom:
        """The ground atom a key names (arguments are constants)."""
        pred, args = parse_atom_key(key)
        return cls(pred, tuple(Const(a) for a in args))

    def _text(self, sym: Mapping[str, str]) -> str:
        return f"{self.pred}({', '.join(t.name for t in self.args)})" if self.args else self.pred


@_hash_cached
@dataclass(frozen=True, slots=True)
class Not(Formula):
    arg: Formula
    _hash: int | None = field(default=None, init=False, repr=False, compare=False)

    def children(self) -> tuple[Formula, ...]:
        return (self.arg,)

    def rebuild(self, children: Sequence[Formula]) -> Formula:
        return Not(children[0])

    def truth(self, values: Iterator[bool]) -> bool:
        return not next(values)

    def _text(self, sym: Mapping[str, str]) -> str:
        if isinstance(self.arg, Quantified):  # the thesis writes a negated quantifier neg(Q x.(φ, ψ))
            return f"neg({self.arg._text(sym)})"
        return sym["not"] + _operand(self.arg, 4, sym)


@_hash_cached
@dataclass(frozen=True, slots=True)
class And(Formula):
    args: tuple[Formula, ...]
    _hash: int | None = field(default=None, init=False, repr=False, compare=False)

    def children(self) -> tuple[Formula, ...]:
        return self.args

    def rebuild(self, children: Sequence[Formula]) -> Formula:
        return And(tuple(children))

    def truth(self, values: Iterator[bool]) -> bool:
        return all(values)

    _level = 4

    def _text(self, sym: Mapping[str, str]) -> str:
        return _nary(self, sym["and"], sym["true"], sym)


@_hash_cached
@dataclass(frozen=True, slots=True)
class Or(Formula):
    args: tuple[Formula, ...]
    _hash: int | None = field(default=None, init=False, repr=False, compare=False)

    def children(self) -> tuple[Formula, ...]:
        return self.args

    def rebuild(self, children: Sequence[Formula]) -> Formula:
        return Or(tuple(children))

    def truth(self, values: Iterator[bool]) -> bool:
        return any(values)

    _level = 3

    def _text(self, sym: Mapping[str, str]) -> str:
        return _nary(self, sym["or"], sym["false"], sym)


@_hash_cached
@dataclass(frozen=True, slots=True)
class Implies(Formula):
    left: Formula
    right: Formula
    _hash: int | None = field(default=None, init=False, repr=False, compare=False)

    def children(self) -> tuple[Formula, ...]:
        return (self.left, self.right)

    def rebuild(self, children: Sequence[Formula]) -> Formula:
        return Implies(children[0], children[1])

    def truth(self, values: Iterator[bool]) -> bool:
        return (not next(values)) or next(values)

    _level = 2

    def _text(self, sym: Mapping[str, str]) -> str:
        return f"{_operand(self.left, 2, sym)} {sym['implies']} {_operand(self.right, 2, sym)}"


@_hash_cached
@dataclass(frozen=True, slots=True)
class Iff(Formula):
    left: Formula
    right: Formula
    _hash: int | None = field(default=None, init=False, repr=False, compare=False)

    def children(self) -> tuple[Formula, ...]:
        return (self.left, self.right)

    def rebuild(self, children: Sequence[Formula]) -> Formula:
        return Iff(children[0], children[1])

    def truth(self, values: Iterator[bool]) -> bool:
        return next(values) == next(values)

    _level = 1

    def _text(self, sym: Mapping[str, str]) -> str:
        return f"{_operand(self.left, 1, sym)} {sym['iff']} {_operand(self.right, 1, sym)}"


@_hash_cached
@dataclass(frozen=True, slots=True)
class Quantified(Formula):
    """Generalized quantifier sentence ``Q x.(rstr, body)``."""

    quantifier: Quantifier
    var: Var
    rstr: Formula
    body: Formula
    _hash: int | None = field(default=None, init=False, repr=False, compare=False)

    def children(self) -> tuple[Formula, ...]:
        return (self.rstr, self.body)

    def free_vars(self) -> frozenset[Var]:
        return (self.rstr.free_vars() | self.body.free_vars()) - {self.var}

    def substitute(self, mapping: Mapping[Var, Term]) -> Formula:
        inner = {v: t for v, t in mapping.items() if v != self.var}
        return Quantified(self.quantifier, self.var, self.rstr.substitute(inner), self.body.substitute(inner))

    def rebuild(self, children: Sequence[Formula]) -> Formula:
        return Quantified(self.quantifier, self.var, children[0], children[1])

    def _text(self, sym: Mapping[str, str]) -> str:
        return f"{self.quantifier.symbol} {self.var.name}.({self.rstr._text(sym)}, {self.body._text(sym)})"


CountOp = Literal["==", ">=", "<="]


@_hash_cached
@dataclass(frozen=True, slots=True)
class Count(Formula):
    """Ground counting constraint: the number of true ``args`` compares to ``k`` by ``op``.

    Propositionalisation emits these instead of an exponential DNF; the engine compiles them by
    dynamic programming over the arguments.
    """

    args: tuple[Formula, ...]
    op: CountOp
    k: int
    _hash: int | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.op not in ("==", ">=", "<="):
            raise ValueError(f"Count: unknown comparison {self.op!r}")
        if self.k < 0:
            raise ValueError(f"Count: negative bound {self.k}")

    def children(self) -> tuple[Formula, ...]:
        return self.args

    def rebuild(self, children: Sequence[Formula]) -> Formula:
        return Count(tuple(children), self.op, self.k)

    def truth(self, values: Iterator[bool]) -> bool:
        n = sum(values)
        return n == self.k if self.op == "==" else n >= self.k if self.op == ">=" else n <= self.k

    def _text(self, sym: Mapping[str, str]) -> str:
        return f"#[{', '.join(a._text(sym) for a in self.args)}] {sym[self.op]} {self.k}"


@dataclass(frozen=True, slots=True)
class RefExpr:
    """Referential expression ``<Q x.φ>``: φ has exactly the free variable x."""

    quantifier: Quantifier
    var: Var
    rstr: Formula

    def __str__(self) -> str:
        return to_string(self)

    # the LF is what a reader wants to see (notebooks, REPL, containers' reprs); it parses back to
    # this tree with itl.logic.notation.parse_lf_refexpr, unlike the dataclass's field dump
    def __repr__(self) -> str:
        return to_string(self)

    def _repr_pretty_(self, p: Any, cycle: bool) -> None:
        p.text(to_string(self))


def fold(f: Formula, fn: Callable[[Formula, tuple[Any, ...]], Any]) -> Any:
    """Bottom-up fold: ``fn(node, results of its children)``, like NLTK expressions' ``visit``.

    ``fold(f, lambda n, kids: n.rebuild(kids))`` rebuilds ``f``; a simplifier passes smarter
    constructors.  Shared subtrees are folded once per occurrence (formulas are trees here).
    """
    return fn(f, tuple(fold(c, fn) for c in f.children()))


def to_string(f: Formula | RefExpr, ascii: bool = False) -> str:
    """LF text of a formula or referential expression (thesis notation unless ``ascii``).

    The printer and the parser (:mod:`itl.logic.lf_parser`) are exact inverses on formula trees:
    an operand is parenthesised whenever it binds no tighter than its parent operator, so an n-ary
    ``And`` nested inside an ``And`` stays visible as ``(a ∧ b) ∧ c``.  Precedence, loosest first:
    ↔, →, ∨, ∧, ¬.  A negated quantifier prints as the thesis writes it, ``neg(Q x.(φ, ψ))``.
    """
    sym = ASCII if ascii else UNICODE
    if isinstance(f, RefExpr):
        return f"<{f.quantifier.symbol} {f.var.name}. {f.rstr._text(sym)}>"
    return f._text(sym)


def _operand(f: Formula, parent_level: int, sym: Mapping[str, str]) -> str:
    text = f._text(sym)
    return f"({text})" if f._level <= parent_level else text


def _nary(f: And | Or, op: str, unit: str, sym: Mapping[str, str]) -> str:
    if len(f.args) < 2:  # degenerate n-ary nodes: print their meaning
        return f.args[0]._text(sym) if f.args else unit
    return f" {op} ".join(_operand(a, f._level, sym) for a in f.args)


def conj(*args: Formula) -> Formula:
    """Flattening conjunction; TRUE for no arguments."""
    flat: list[Formula] = []
    for a in args:
        if isinstance(a, And):
            flat.extend(a.args)
        elif not isinstance(a, Top):
            flat.append(a)
    if not flat:
        return TRUE
    return flat[0] if len(flat) == 1 else And(tuple(flat))


def disj(*args: Formula) -> Formula:
    """Flattening disjunction; FALSE for no arguments."""
    flat: list[Formula] = []
    for a in args:
        if isinstance(a, Or):
            flat.extend(a.args)
        elif not isinstance(a, Bottom):
            flat.append(a)
    if not flat:
        return FALSE
    return flat[0] if len(flat) == 1 else Or(tuple(flat))


def content_symbols(ref: RefExpr) -> list[str]:
    """Unary content symbols of an expression, in order of first occurrence (not `object`)."""
    seen: list[str] = []
    for a in ref.rstr.atoms():
        if len(a.args) == 1 and a.pred != OBJECT and a.pred not in seen:
            seen.append(a.pred)
    return seen
