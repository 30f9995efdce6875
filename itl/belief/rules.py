"""Rule blocks of a belief: adding, replacing, removing, compiling — with errors that name the block.

Which derived atoms a belief reports (``Belief.marginals``, the ``query/1`` lines of its program):
every ground instance of a predicate the rules define that ProbLog's engine can *derive* from the
scene — exactly what ``query(pred(_, ...))`` reports in ProbLog — except atoms the rules use as
``evidence`` (constraints, whose value the evidence fixes), plus every ``query/1`` the rules state
themselves.  So ``s :- red(X), cube(X).`` adds ``s``; ``supported(X) :- on(_, X).`` adds only the
supported objects, not a row per object of the scene.

Errors while compiling point into the user's own text: a ProbLog error at line 23 of the belief
program becomes "rules 'shapes' line 2, column 7: ..."; evidence in a block that no model of Δ
satisfies names that block, not the teacher's message.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

from itl.belief.program import RuleSource, block_of_text, evidence_atoms, rule_block_at, rule_heads
from itl.errors import InconsistentEvidence, ItlError, ParseError
from itl.reasoning.ground_program import ProgramError


def fresh_name(rules: Sequence[RuleSource]) -> str:
    used = {r.name for r in rules}
    k = 1
    while f"rules_{k}" in used:
        k += 1
    return f"rules_{k}"


def name_blocks(rules: Sequence[RuleSource]) -> tuple[RuleSource, ...]:
    """Give every unnamed block a fresh name ``rules_1``, ``rules_2``, ...; names must be unique."""
    out: list[RuleSource] = []
    for r in rules:
        if r.name is None:
            r = replace(r, name=fresh_name([*rules, *out]))
        if any(o.name == r.name for o in out):
            raise ItlError(f"two rule blocks are named {r.name!r}")
        out.append(r)
    return tuple(out)


def derivable_atoms(theory: Any, derived: frozenset[tuple[str, int]], exclude: set[str],
                    rules: Sequence[RuleSource] = ()) -> list[str]:
    """Ground instances of the derived predicates that ProbLog's engine derives in some world.  An
    instance with an unbound argument (``r(X) :- cube(O2).``) is an error naming the clause to blame."""
    from problog.engine import UnknownClause
    from problog.errors import ProbLogError
    from problog.logic import Term, Var

    from itl.belief.rule_check import unbound_head_error
    from itl.reasoning.engine_state import engine_call
    from itl.reasoning.ground_program import problog_error

    program = theory._core.program
    out: list[str] = []
    for pred, arity in sorted(derived):
        try:
            with engine_call(program.engine, f"{pred}/{arity}"):
                answers = program.engine.query(program.db, Term(pred, *[None] * arity))
        except UnknownClause:  # its body calls a closed-world relation without facts: never derived
            continue
        except ProbLogError as exc:
            raise problog_error(exc, program.text) from None
        for args in answers:
            if any(a is None for a in args):
                continue
            if any(not isinstance(a, Term) or isinstance(a, Var) or not a.is_ground() for a in args):
                raise unbound_head_error(rules, pred, arity, str(Term(pred, *(a if isinstance(a, Term) else Var("_")
                                                                              for a in args))))
            key = str(Term(pred, *args))
            if key not in exclude and key not in out:
                out.append(key)
    return out


def compile_belief_program(text: str, rules: Sequence[RuleSource], derived: frozenset[tuple[str, int]],
                           order: Any = None) -> Any:
    """Ground and compile the base program (parts 1-3) with a ``query/1`` per derivable derived atom, its
    circuit's variables in ``order`` (a sort key of :mod:`itl.reasoning.vtree`; ``None``: object-major)."""
    from itl.reasoning import Theory
    from itl.reasoning.ground_program import ProgramError

    try:
        theory = Theory.from_problog(text, order_key=order)
        if not derived:
            return theory
        queries = derivable_atoms(theory, derived, evidence_atoms(rules), rules)
        if not queries:
            return theory
        return Theory.from_problog(text + "% derived atoms (user rules)\n" + "".join(f"query({q}).\n" for q in queries),
                                   order_key=order)
    except ProgramError as exc:
        raise _in_block(exc, text, rules) from None
    except InconsistentEvidence as exc:
        raise _evidence_block(exc, rules) from None


def _in_block(exc: Any, text: str, rules: Sequence[RuleSource]) -> ItlError:
    line, col, reason = getattr(exc, "line", None), getattr(exc, "column", None), getattr(exc, "reason", None)
    if line is None or reason is None:
        return exc
    hit = rule_block_at(text, rules, line)
    if hit is None:
        return exc
    src, inner = hit
    where = f"line {inner}" + (f", column {col}" if isinstance(col, int) else "")  # 1-based already
    err = type(exc)(f"{src.label} {where}: {reason}")
    err.reason, err.line, err.column = reason, inner, col
    return err


_EVIDENCE = re.compile(r"^evidence\((.*), (true|false)\)$")


def _evidence_block(exc: InconsistentEvidence, rules: Sequence[RuleSource]) -> InconsistentEvidence:
    culprit = str(exc.culprit or "")
    m = _EVIDENCE.match(culprit)
    src = block_of_text(rules, f"evidence({m.group(1)}") if m else None
    if src is None:
        return exc
    return InconsistentEvidence(f"{src.label}: its evidence leaves no model: {exc}", culprit=src.label)


def with_rules(s: Any, src: RuleSource, relabel: Callable[..., Any]) -> Any:
    """The snapshot with ``src`` added (or replacing the block of the same name), relabelled by
    ``relabel`` (the belief's transition function, passed in so this module does not import it)."""
    rules = list(s.rules)
    if src.name is None:
        if any(r.text == src.text for r in rules):
            return s  # the same text again (a re-run cell): nothing to add
        src = replace(src, name=fresh_name(rules))
    index = next((i for i, r in enumerate(rules) if r.name == src.name), None)
    if index is None:
        rules.append(src)
    elif rules[index] == src:
        return s
    else:
        rules[index] = src
    rules_t = tuple(rules)
    derived = frozenset(rule_heads(rules_t))
    clash = sorted(p for p, a in derived if a == 1 and p in s.vocabulary)
    if clash:
        raise ItlError(f"{src.label}: defines {', '.join(clash)}, which the learner grounds as a symbol")
    _check_delta_keeps_meaning(s, derived)
    from itl.belief.query import snapshot_predicates
    from itl.belief.rule_check import check_block

    check_block(src, rules_t, snapshot_predicates(s) | derived)
    try:
        return relabel(replace(s, rules=rules_t, derived=derived, cache={}), recompile=True)
    except ProgramError as exc:
        if any(str(exc).startswith(r.label) for r in rules_t):
            raise
        # an error at a line of the generated program, or at none: the new block caused it
        raise type(exc)(f"{src.label}: {getattr(exc, 'reason', None) or exc}") from None
    except InconsistentEvidence as exc:
        if exc.culprit == src.label:
            raise
        told = exc.culprit if isinstance(exc.culprit, str) else None
        what = f"the message {told!r}" if told else "what the learner was told (Δ)"
        raise InconsistentEvidence(f"{src.label} contradicts {what}: with these rules no model is left "
                                   "(the belief is unchanged)", culprit=src.label) from None
    except ParseError:
        raise


def defining_block(rules: Sequence[RuleSource], pred: str, arity: int) -> str:
    """The label of the first block whose heads include ``pred/arity`` (for messages)."""
    return next((r.label for r in rules if (pred, arity) in rule_heads([r])), "the rules")


def without_rules(s: Any, name: str, relabel: Callable[..., Any]) -> Any:
    """The snapshot without the block called ``name``, relabelled by ``relabel``."""
    from itl.reasoning.query import UnknownName, hint

    names = [r.name for r in s.rules]
    if name not in names:
        known = ", ".join(repr(n) for n in names) or "none"
        raise UnknownName(f"no rule block named {name!r}{hint(name, [n for n in names if n])} (blocks: {known})")
    rules = tuple(r for r in s.rules if r.name != name)
    derived = frozenset(rule_heads(rules))
    _check_delta_keeps_meaning(s, derived, removing=name)
    return relabel(replace(s, rules=rules, derived=derived, cache={}), recompile=True)


def _check_delta_keeps_meaning(s: Any, derived: frozenset[tuple[str, int]], removing: str | None = None) -> None:
    """Δ may use derived predicates; the rules that define them cannot go (their atoms would change meaning)."""
    lost = {(p, a) for p, a in s.derived if (p, a) not in derived}
    if not lost:
        return
    for f, source in s.delta:
        used = sorted({a.pred for a in f.atoms() if (a.pred, len(a.args)) in lost})
        if used:
            what = f"removing rules {removing!r}" if removing else "this change of the rules"
            raise ItlError(f"{what} would undefine {', '.join(used)}, which the message {source or f} uses")


__all__ = ["compile_belief_program", "defining_block", "derivable_atoms", "fresh_name", "name_blocks", "with_rules", "without_rules"]
