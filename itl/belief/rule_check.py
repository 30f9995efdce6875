"""Checking a rule block against the belief's program before it is compiled.

ProbLog reports a call of an undefined predicate only when grounding reaches it, and then at a line
of the generated belief program — or not at all (a rule whose body is never reached is silently
false).  So every goal of a new block (rule bodies, ``query/1``, ``evidence/1,2``, goals inside
``findall``/``\\+``/``call``...) is checked here against what the program defines: the vocabulary,
``object/1``, the observed and spatial relations (closed world), the heads of all blocks, library
predicates the blocks load and ProbLog's builtins.  An unknown one is an error naming the block, its
line and column in the block, and the closest defined names.  A block that switches ProbLog to
``:- unknown(fail).`` is not checked (undefined calls then fail, as the user asked).

The module also finds the clause to blame when ProbLog derives a rule's head with a variable left
unbound (``r(X) :- cube(O2).``).
"""

from __future__ import annotations

import difflib
import functools
import re
from collections.abc import Iterable, Iterator, Sequence
from typing import Any

from itl.belief.program import RuleSource
from itl.errors import ItlError
from itl.reasoning.query import UnknownName

# goal positions of ProbLog's control constructs and meta-predicates: (name, arity) -> argument indices
_META = {(",", 2): (0, 1), (";", 2): (0, 1), ("\\+", 1): (0,), ("not", 1): (0,), ("->", 2): (0, 1),
         ("*->", 2): (0, 1), ("once", 1): (0,), ("call", 1): (0,), ("forall", 2): (0, 1), ("findall", 3): (1,),
         ("findall", 4): (1,), ("aggregate_all", 3): (1,), ("bagof", 3): (1,), ("setof", 3): (1,), ("^", 2): (1,)}
_NEGATION = {("\\+", 1), ("not", 1)}
DIRECTIVE = "_directive"  # the head ProbLog's parser gives a ``:- goal.`` directive


def line_col(text: str, location: object) -> tuple[int | None, int | None]:
    """1-based (line, column) in ``text`` of a ProbLog term's ``location`` (a character offset)."""
    pos = location[1] if isinstance(location, tuple) and len(location) == 2 else location
    if not isinstance(pos, int):
        return None, None
    line = text.count("\n", 0, pos) + 1
    return line, pos - (text.rfind("\n", 0, pos) + 1) + 1


def _clauses(src: RuleSource) -> list[Any]:
    from problog.program import PrologString

    return list(PrologString(src.text))


def _goals(term: Any) -> Iterator[Any]:
    """The atoms a goal calls, descending into control constructs and meta-predicates."""
    from problog.logic import Constant, Term, Var

    if isinstance(term, Var) or not isinstance(term, Term):
        return
    if isinstance(term, Constant):
        yield term  # a number in goal position: reported as not a goal
        return
    key = (str(term.functor), term.arity)
    if key[0] == "call" and term.arity > 1 and isinstance(term.args[0], Term) and not isinstance(term.args[0], Var):
        g = term.args[0]
        yield from _goals(g.with_args(*g.args, *term.args[1:]))
        return
    if key in _META:
        for i in _META[key]:
            yield from _goals(term.args[i])
        return
    yield term


def _block_goals(src: RuleSource) -> Iterator[Any]:
    from problog.logic import AnnotatedDisjunction, Clause, Term

    for c in _clauses(src):
        if isinstance(c, AnnotatedDisjunction | Clause):
            yield from _goals(c.body)
        elif isinstance(c, Term) and c.functor in ("query", "evidence") and c.arity in (1, 2):
            yield from _goals(c.args[0])


def _directives(rules: Sequence[RuleSource]) -> Iterator[Any]:
    """The goals of the blocks' ``:- goal.`` directives (ProbLog parses them as ``_directive :- goal``)."""
    from problog.logic import Clause

    for src in rules:
        for c in _clauses(src):
            if isinstance(c, Clause) and c.head.functor == DIRECTIVE:
                yield c.body


@functools.lru_cache(maxsize=64)
def _rule_database(rules: tuple[RuleSource, ...]) -> Any:
    """ProbLog's database of the rule texts alone (their clauses, loaded libraries, builtins)."""
    from problog.engine import DefaultEngine
    from problog.program import PrologString

    return DefaultEngine().prepare(PrologString("\n".join(r.text for r in rules)))


def check_block(src: RuleSource, rules: Sequence[RuleSource], known: set[tuple[str, int]]) -> None:
    """Refuse ``src`` (one of ``rules``) when it calls a predicate that nothing defines; ``known``: the
    predicates of the belief's generated program (vocabulary, object/1, relations)."""
    from problog.errors import ProbLogError
    from problog.logic import Constant

    rules = tuple(rules)
    if any(str(d) == "unknown(fail)" for d in _directives(rules)):
        return
    try:
        db = _rule_database(rules)
    except ProbLogError:
        return  # a directive that fails: compiling reports it, at its line
    for goal in _block_goals(src):
        line, col = line_col(src.text, getattr(goal, "location", None))
        where = f"{src.label} line {line}, column {col}" if line is not None else src.label
        if isinstance(goal, Constant):
            raise ItlError(f"{where}: {goal} is a number, not a goal")
        name, arity = str(goal.functor), goal.arity
        if (name, arity) in known or db.get_builtin(goal.signature) is not None or _defines(db, goal):
            continue
        user = known | {(str(n.functor), int(n.arity)) for _, n in db.enum_nodes()
                        if type(n).__name__ == "define" and n.children}
        raise UnknownName(f"{where}: No clauses found for '{name}/{arity}'{_suggest(name, arity, user)}")


def _defines(db: Any, goal: Any) -> bool:
    """Whether the database has clauses for the goal's predicate (a call alone leaves an empty define)."""
    from problog.logic import Term

    node = db.find(Term(goal.functor, *[None] * goal.arity))
    if node is None:
        return False
    n = db.get_node(node)
    if type(n).__name__ == "define":
        return bool(n.children)
    return bool(n)  # a call of an undefined predicate leaves an empty placeholder


def _suggest(name: str, arity: int, defined: Iterable[tuple[str, int]]) -> str:
    defined = set(defined)
    other = sorted(a for p, a in defined if p == name)
    if other:
        n = " or ".join(map(str, other))
        return f" ('{name}' is defined with {n} argument{'s' if other != [1] else ''})"
    names = sorted({f"{p}/{a}" for p, a in defined})
    close = difflib.get_close_matches(f"{name}/{arity}", names, n=3, cutoff=0.6)
    symbol = arity == 1 and name[:1].islower() and name.replace("_", "a").isalnum()
    unmet = f"b.extend_vocabulary([{name!r}]) first" if symbol else ""
    if close:
        more = f"; or, for a symbol the learner has not met yet, {unmet}" if unmet else ""
        return " (did you mean " + " or ".join(close) + f"?{more})"
    return f" (not a symbol the learner knows yet: {unmet})" if unmet else ""


_NUMBER = re.compile(r"^-?\d+(\.\d+)?([eE][-+]?\d+)?$")


def is_number(text: str) -> bool:
    """Whether an argument is a number (never an object id: those start with a letter)."""
    return bool(_NUMBER.match(text))


@functools.lru_cache(maxsize=64)
def rule_constants(rules: tuple[RuleSource, ...]) -> frozenset[str]:
    """Every constant (name or number) the rule texts mention as an argument."""
    from problog.logic import Constant, Term, Var

    out: set[str] = set()

    def walk(t: Any) -> None:
        if isinstance(t, Var) or not isinstance(t, Term):
            return
        for a in t.args:
            if isinstance(a, Constant) or (isinstance(a, Term) and not isinstance(a, Var) and a.arity == 0):
                out.add(str(a))
            walk(a)

    for src in rules:
        for c in _clauses(src):
            walk(c)
    return frozenset(out)


def _binding_vars(term: Any, negated: bool = False) -> set[str]:
    """Variables a goal can bind: those of its atoms outside negation."""
    from problog.logic import Term, Var

    if isinstance(term, Var):
        return set() if negated else {str(term)}
    if not isinstance(term, Term):
        return set()
    neg = negated or (str(term.functor), term.arity) in _NEGATION
    out: set[str] = set()
    for a in term.args:
        out |= _binding_vars(a, neg)
    return out


def _variables(term: Any) -> list[str]:
    from problog.logic import Term, Var

    if isinstance(term, Var):
        return [str(term)]
    return [v for a in (term.args if isinstance(term, Term) else ()) for v in _variables(a)]


def unbound_head_error(rules: Sequence[RuleSource], pred: str, arity: int, answer: str) -> ItlError:
    """The error for a derived predicate that ProbLog derives with an unbound argument, naming the
    clause whose head variable its body does not bind (or the predicate's first clause)."""
    from problog.logic import AnnotatedDisjunction, Clause, Term

    first = None
    for src in rules:
        for c in _clauses(src):
            if isinstance(c, AnnotatedDisjunction):
                heads, body = list(c.heads), c.body
            elif isinstance(c, Clause):
                heads, body = [c.head], c.body
            elif isinstance(c, Term) and c.functor not in ("query", "evidence"):
                heads, body = [c], None
            else:
                continue
            for h in heads:
                if (str(h.functor), h.arity) != (pred, arity) or h.functor == DIRECTIVE:
                    continue
                line, _ = line_col(src.text, getattr(h, "location", None))
                where = f"{src.label} line {line}" if line is not None else src.label
                free = [v for v in dict.fromkeys(_variables(h)) if v not in _binding_vars(body) and v != "_"]
                if free:
                    return ItlError(f"{where}: {pred}/{arity} is derived with {free[0]} unbound: no atom of the body "
                                    f"of '{c}' (outside \\+) binds {free[0]}; bind it, e.g. with object({free[0]})")
                if first is None:
                    first = where
    where = first or f"rules defining {pred}/{arity}"
    return ItlError(f"{where}: ProbLog derives {pred}/{arity} with an unbound argument ({answer}); every head "
                    "variable needs a value from the body")


__all__ = ["check_block", "is_number", "line_col", "rule_constants", "unbound_head_error"]
