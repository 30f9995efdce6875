"""Ground formula -> ProbLog clauses: the user-facing, exact text of what the engine compiles.

A formula φ named ``n`` becomes clauses whose least model makes ``n`` true exactly when φ holds,
plus ``evidence(n).``.  Compound subformulas get auxiliary 0-ary heads ``n__1``, ``n__2``, ...
(a Tseitin-style naming, linear in the formula).  Counting constraints are rendered through the
``count_ge/3``, ``count_le/3``, ``count_eq/3`` predicates of ``kb/counting.pl`` (see
:func:`counting_prelude`), which ProbLog grounds as an O(N·K) dynamic programme, never as a DNF.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from functools import cache

from itl.logic.formula import And as AndF
from itl.logic.formula import Atom, Bottom, Count, Formula, Iff, Implies, Not, Or, Top, fold

COUNT_OPS = {"==": "count_eq", ">=": "count_ge", "<=": "count_le"}
_PLAIN = re.compile(r"^[a-z][A-Za-z0-9_]*$")
_NUMBER = re.compile(r"^-?\d+(\.\d+)?$")
PRELUDE_MARK = "count_ge(_, _, K) :- K =< 0."


def term_text(name: str) -> str:
    """A constant or functor as ProbLog reads it back: quoted unless a plain atom or a number."""
    if _PLAIN.match(name) or _NUMBER.match(name):
        return name
    return "'" + name.replace("\\", "\\\\").replace("'", "\\'") + "'"


def atom_text(atom: Atom) -> str:
    """ProbLog text of a ground atom (equal to ``atom.key`` for ordinary lowercase names)."""
    head = term_text(atom.pred)
    if not atom.args:
        return head
    return f"{head}({','.join(term_text(str(t)) for t in atom.args)})"


@cache
def counting_prelude() -> str:
    """Text of ``kb/counting.pl``; a program using rendered Count formulas must include it once."""
    from itl_kb import path

    return path("counting.pl").read_text()


def needs_counting(formula: Formula) -> bool:
    """Whether the rendering of ``formula`` calls the counting predicates."""
    return fold(formula, lambda f, kids: isinstance(f, Count) or any(kids))


class _Renderer:
    def __init__(self, name: str):
        self.name = name
        self.lines: list[str] = []
        self.fresh = 0

    def aux(self) -> str:
        self.fresh += 1
        return f"{self.name}__{self.fresh}"

    def goal(self, f: Formula) -> str:
        """A single body goal equivalent to ``f`` (a literal, or an auxiliary head)."""
        if isinstance(f, Atom):
            return atom_text(f)
        if isinstance(f, Top):
            return "true"
        if isinstance(f, Bottom):
            return "fail"
        if isinstance(f, Not):
            inner = self.goal(f.arg)
            return inner[3:] if inner.startswith("\\+ ") else f"\\+ {inner}"
        head = self.aux()
        self.define(head, f)
        return head

    def bodies(self, f: Formula) -> list[list[str]]:
        """Disjunction of conjunctions of goals equivalent to ``f``, one level deep."""
        if isinstance(f, AndF):
            return [[self.goal(a) for a in f.args]] if f.args else [["true"]]
        if isinstance(f, Or):
            out: list[list[str]] = []
            for a in f.args:
                out.append([self.goal(x) for x in a.args] if isinstance(a, AndF) and a.args else [self.goal(a)])
            return out or [["fail"]]
        if isinstance(f, Implies):
            return self.bodies(Or((Not(f.left), f.right)))
        if isinstance(f, Iff):
            left, right = self.goal(f.left), self.goal(f.right)
            return [[left, right], [_neg(left), _neg(right)]]
        if isinstance(f, Count):
            ident = self.aux()
            for i, arg in enumerate(f.args, start=1):
                self.define(f"count_arg({ident},{i})", arg)
            return [[f"{COUNT_OPS[f.op]}({ident},{len(f.args)},{f.k})"]]
        return [[self.goal(f)]]

    def define(self, head: str, f: Formula) -> None:
        for body in self.bodies(f):
            body = [g for g in body if g != "true"] or ["true"]
            self.lines.append(f"{head}." if body == ["true"] else f"{head} :- {', '.join(body)}.")


def _neg(goal: str) -> str:
    return goal[3:] if goal.startswith("\\+ ") else f"\\+ {goal}"


def formula_to_problog(formula: Formula, name: str, *, evidence: bool = True) -> str:
    """Clauses defining the 0-ary head ``name`` ≡ ``formula`` (ground), then ``evidence(name).``.

    The text calls ``count_*`` predicates when the formula contains a Count; include
    :func:`counting_prelude` once in the program (``program_text`` of a Theory does).
    """
    if not _PLAIN.match(name):
        raise ValueError(f"formula name must be a plain ProbLog atom, got {name!r}")
    r = _Renderer(name)
    r.define(name, formula)
    if evidence:
        r.lines.append(f"evidence({name}).")
    return "\n".join(r.lines) + "\n"


def render_program(base: str | Iterable[str], named: Iterable[tuple[str, Formula]]) -> str:
    """Program text = base program(s) + counting prelude (once, if needed) + rendered formulas."""
    parts = [base] if isinstance(base, str) else list(base)
    named = list(named)
    text = "\n".join(p.rstrip("\n") for p in parts)
    if any(needs_counting(f) for _, f in named) and PRELUDE_MARK not in text:
        text += "\n" + counting_prelude()
    for name, f in named:
        text += "\n" + formula_to_problog(f, name)
    return text if text.endswith("\n") else text + "\n"
