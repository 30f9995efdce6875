"""Queries and evidence written in ProbLog: ``"cuboid(o1)"``, ``"\\+ red(o1), cube(o2)"``, ``"s"``,
``"cube(X)"``.

The text is read by ProbLog's own parser as the body of a clause, so ``,`` (and), ``;`` (or) and
``\\+`` (not) mean what they mean in ProbLog.  A ground goal becomes a formula that the compiled
circuit answers directly; a goal with variables is first answered *logically* by ProbLog's engine
(which substitutions can the program derive at all?) and every ground instance is then answered on
the circuit — the instances and their probabilities are those the ``problog`` command prints for
``query(q(X)) :- ...``.  Names are checked against the program: an unknown predicate is an error
naming it, with the closest known names as a hint (ProbLog itself stops with "No clauses found").
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from problog.errors import ProbLogError
from problog.logic import And as PlAnd
from problog.logic import Clause, Constant, Term, Var
from problog.logic import Not as PlNot
from problog.logic import Or as PlOr

from itl.errors import ItlError, ParseError
from itl.logic.formula import And, Atom, Bottom, Const, Formula, Not, Or, Top

GOAL_HEAD = "itl_goal__"
_PREFIX = f"{GOAL_HEAD} :- "


class UnknownName(ItlError, KeyError):
    """A query, evidence or weight names a predicate or atom the program does not define."""

    def __str__(self) -> str:  # KeyError would repr() the message
        return str(self.args[0]) if self.args else ""


@dataclass(frozen=True)
class Goal:
    """A parsed ProbLog goal: the term, its variables (in order of appearance) and the user's text."""

    term: Term
    variables: tuple[str, ...]
    text: str

    @property
    def ground(self) -> bool:
        return not self.variables


def parse_goal(text: str, *, what: str = "query") -> Goal:
    """Parse ProbLog goal text (a clause body; a trailing ``.`` is allowed).

    Syntax errors name line and column of ``text`` itself.
    """
    from problog.parser import ParseError as PlParseError
    from problog.program import PrologString

    if not isinstance(text, str):
        raise TypeError(f"{what} must be ProbLog text (str), not {type(text).__name__}")
    body = text.strip()
    if body.endswith("."):
        body = body[:-1]
    if not body.strip():
        raise ParseError(f"empty {what}", text)
    source = _PREFIX + body + "."
    try:
        clauses = list(PrologString(source))
    except PlParseError as exc:
        line, col = _user_location(exc, len(_PREFIX), text)
        raise ParseError(f"{what} {text!r}: {exc.base_message}", text, col, line) from None
    if len(clauses) != 1 or not isinstance(clauses[0], Clause):
        raise ParseError(f"{what} {text!r} must be one goal (atoms joined by ',' ';' '\\+')", text)
    term = clauses[0].body
    names: list[str] = []
    for v in _variables(term):
        if v not in names:
            names.append(v)
    return Goal(term, tuple(names), text)


def _user_location(exc: Any, offset: int, text: str) -> tuple[int | None, int | None]:
    """Line and column of a ProbLog parse error in ``text`` (the source was prefix + text)."""
    loc = getattr(exc, "location", None)
    if not (isinstance(loc, tuple) and len(loc) == 3 and loc[1] is not None):
        return None, None
    line, col = loc[1], loc[2]
    if line == 1:
        col = max(1, col - offset)
    return line, col


def _variables(term: Term) -> Iterable[str]:
    if isinstance(term, Var):
        if str(term) != "_":
            yield str(term)
        return
    for a in getattr(term, "args", ()):
        yield from _variables(a)


def _constant(t: Term, text: str) -> Const:
    if isinstance(t, Constant) or (isinstance(t, Term) and not t.args and not isinstance(t, Var)):
        value = str(t.functor if not isinstance(t, Constant) else t.value)
        return Const(value)
    raise ItlError(f"{text!r}: argument {t} must be a constant (compound arguments are not supported)")


def to_formula(term: Term, text: str = "", bindings: Mapping[str, str] | None = None) -> Formula:
    """A ground ProbLog goal as a formula (``,`` -> ∧, ``;`` -> ∨, ``\\+`` -> ¬)."""
    bindings = bindings or {}
    if isinstance(term, Var):
        if str(term) in bindings:
            raise ItlError(f"{text!r}: a variable cannot stand for a goal")
        raise ItlError(f"{text!r}: {term} is not ground")
    if isinstance(term, PlAnd):
        return And((to_formula(term.args[0], text, bindings), to_formula(term.args[1], text, bindings)))
    if isinstance(term, PlOr):
        return Or((to_formula(term.args[0], text, bindings), to_formula(term.args[1], text, bindings)))
    if isinstance(term, PlNot) or (isinstance(term, Term) and term.functor in ("\\+", "not") and term.arity == 1):
        return Not(to_formula(term.args[0], text, bindings))
    if isinstance(term, Term) and term.arity == 0 and term.functor == "true":
        return Top()
    if isinstance(term, Term) and term.arity == 0 and term.functor == "fail":
        return Bottom()
    if isinstance(term, Constant):
        raise ItlError(f"{text!r}: {term} is a number, not a goal")
    args = []
    for a in term.args:
        if isinstance(a, Var):
            if str(a) not in bindings:
                raise ItlError(f"{text!r}: the variable {a} is not bound")
            args.append(Const(bindings[str(a)]))
        else:
            args.append(_constant(a, text))
    return Atom(str(term.functor), tuple(args))


def goal_atoms(term: Term) -> list[tuple[str, int]]:
    """(predicate, arity) of every atom of a goal, in order."""
    if isinstance(term, PlAnd | PlOr):
        return goal_atoms(term.args[0]) + goal_atoms(term.args[1])
    if isinstance(term, PlNot) or (isinstance(term, Term) and term.functor in ("\\+", "not") and term.arity == 1):
        return goal_atoms(term.args[0])
    if isinstance(term, Var | Constant) or (term.arity == 0 and term.functor in ("true", "fail")):
        return []
    return [(str(term.functor), term.arity)]


# ---- names --------------------------------------------------------------------------------------

def defined_predicates(program: Any) -> set[tuple[str, int]]:
    """(name, arity) of every predicate the ground program's database defines (facts or clauses)."""
    out: set[tuple[str, int]] = set()
    for _, node in program.db.enum_nodes():
        if type(node).__name__ == "define" and node.children:
            out.add((str(node.functor), int(node.arity)))
    return out


def hint(name: str, candidates: Iterable[str]) -> str:
    """`` (did you mean 'cube'?)`` for the closest candidates, or '' when none is close."""
    close = difflib.get_close_matches(name, sorted(set(candidates)), n=3, cutoff=0.6)
    if not close:
        return ""
    return " (did you mean " + " or ".join(repr(c) for c in close) + "?)"


def unknown_predicate(pred: str, arity: int, known: set[tuple[str, int]], where: str = "") -> UnknownName:
    """The error for an undefined pred/arity, naming other arities or close names as a hint."""
    other = sorted(a for p, a in known if p == pred)
    if other:
        extra = f"; '{pred}' is defined with {' or '.join(map(str, other))} argument(s)"
    else:
        extra = hint(pred, (p for p, _ in known))
    loc = f"{where}: " if where else ""
    return UnknownName(f"{loc}unknown predicate '{pred}/{arity}'{extra}")


def check_goal(goal: Goal, known: set[tuple[str, int]], what: str = "query") -> None:
    for pred, arity in goal_atoms(goal.term):
        if (pred, arity) not in known:
            raise unknown_predicate(pred, arity, known, f"{what} {goal.text!r}")


def check_weight_names(names: Iterable[str], atoms: Iterable[str]) -> None:
    """Every weight must name a probabilistic atom of the theory (a typo is an error, not ignored)."""
    atoms = list(atoms)
    known = set(atoms)
    for n in names:
        if n not in known:
            raise UnknownName(f"weight for unknown atom {n!r}{hint(n, atoms)}: "
                              "weights name the theory's probabilistic atoms")


# ---- answering ----------------------------------------------------------------------------------

def substitutions(program: Any, goal: Goal) -> list[dict[str, str]]:
    """Bindings of the goal's variables for which ProbLog's engine can derive the goal (in any world),
    in ProbLog's order, without duplicates."""
    from itl.reasoning.ground_program import problog_error

    head = Term(GOAL_HEAD, *[Var(v) for v in goal.variables])
    db = program.db.extend()
    db.add_clause(Clause(head, goal.term))
    from problog.engine import UnknownClause

    from itl.reasoning.engine_state import engine_call

    try:
        with engine_call(program.engine, f"query {goal.text!r}"):
            results = program.engine.query(db, Term(GOAL_HEAD, *[None] * len(goal.variables)))
    except UnknownClause:  # a closed-world predicate without any fact (an observed relation never true)
        return []
    except ProbLogError as exc:
        err = problog_error(exc, goal.text)
        raise ItlError(f"query {goal.text!r}: {err}") from None
    out: list[dict[str, str]] = []
    seen: set[tuple[str, ...]] = set()
    for args in results:
        # ProbLog hands back an unbound variable as None, a Var or a bare int (its slot in the context)
        unbound = [v for v, a in zip(goal.variables, args, strict=True) if not isinstance(a, Term) or isinstance(a, Var)]
        if unbound:
            v = unbound[0]
            raise ItlError(f"query {goal.text!r}: ProbLog derives it without a value for {v} (a variable that "
                           f"occurs only under \\+ means 'there is none': \\+ red(X) is 'no X is red'); bind {v} "
                           f"first, e.g. 'object({v}), {goal.text.strip().rstrip('.')}'")
        values = tuple(str(a) for a in args)
        if values not in seen:
            seen.add(values)
            out.append(dict(zip(goal.variables, values, strict=True)))
    return out


def evidence_formula(evidence: str | Mapping[str, bool] | Sequence[str | tuple[str, bool]] | Formula, *,
                     what: str = "evidence") -> tuple[Formula, str]:
    """Evidence as ProbLog text (``"red(o1), \\+ cube(o2)"``), a dict ``{"red(o1)": True}``, a list of
    (atom, bool) pairs ``[("red(o1)", True)]`` or of atoms (each observed true), or a formula; returns the
    formula and a text naming it in messages."""
    if isinstance(evidence, Formula):
        return evidence, str(evidence)
    if isinstance(evidence, list | tuple):
        pairs = []
        for item in evidence:
            if isinstance(item, str):
                pairs.append((item, True))
            elif isinstance(item, list | tuple) and len(item) == 2 and isinstance(item[0], str):
                pairs.append((item[0], item[1]))
            else:
                raise ItlError(f"{what} item {item!r}: expected an atom ('red(o1)') or an (atom, True/False) pair")
        evidence = pairs
    elif isinstance(evidence, Mapping):
        evidence = list(evidence.items())
    if isinstance(evidence, list):
        parts: list[Formula] = []
        for key, value in evidence:
            if not isinstance(value, bool):
                raise ItlError(f"{what} {key!r}: the value must be True or False, got {value!r}")
            g = parse_goal(str(key), what=what)
            f = to_formula(g.term, g.text)
            if not isinstance(f, Atom):
                raise ItlError(f"{what} key {key!r} must be one atom")
            parts.append(f if value else Not(f))
        text = ", ".join(k if v else f"\\+ {k}" for k, v in evidence)
        return (And(tuple(parts)) if len(parts) != 1 else parts[0]) if parts else Top(), text
    g = parse_goal(evidence, what=what)
    if not g.ground:
        raise ItlError(f"{what} {evidence!r} must be ground (it has the variable {g.variables[0]})")
    return to_formula(g.term, g.text), evidence


def evidence_goal_atoms(evidence: str | Mapping[str, bool] | Formula) -> list[tuple[str, int]]:
    f, _ = evidence_formula(evidence)
    return [(a.pred, len(a.args)) for a in f.atoms()]


def answer_table(goal: Goal, rows: list[tuple[dict[str, str], str, float]]) -> Any:
    """The answers of a query with variables: one row per instance (variables, ground query, probability)."""
    import pandas as pd

    columns = [*goal.variables, "query", "probability"]
    data = [[*(b[v] for v in goal.variables), text, p] for b, text, p in rows]
    return pd.DataFrame(data, columns=columns)


def instance_text(goal: Goal, binding: Mapping[str, str]) -> str:
    """The ground instance of the goal's text as ProbLog prints it."""
    return str(goal.term.apply({v: Term(b) for v, b in binding.items()}))


def query_theory(theory: Any, query: str, evidence: str | Mapping[str, bool] | Formula | None = None,
                 weights: Mapping[str, float] | None = None) -> Any:
    """``Theory.query``: a probability for a ground goal, a DataFrame of instances for a goal with variables."""
    program = theory._core.program
    known = defined_predicates(program)
    goal = parse_goal(query)
    check_goal(goal, known)
    th = theory
    if evidence is not None:
        ev, ev_text = evidence_formula(evidence)
        for a in ev.atoms():
            if (a.pred, len(a.args)) not in known:
                raise unknown_predicate(a.pred, len(a.args), known, f"evidence {ev_text!r}")
        th = condition_on(theory, ev, ev_text)
    if goal.ground:
        return th.probability(to_formula(goal.term, goal.text), weights=weights, strict=False)
    rows = []
    for b in substitutions(program, goal):
        f = to_formula(goal.term, goal.text, b)
        rows.append((b, instance_text(goal, b), th.probability(f, weights=weights, strict=False)))
    return answer_table(goal, rows)


def condition_on(theory: Any, evidence: Formula, text: str) -> Any:
    """The theory conjoined with the evidence; no model left is an error naming the evidence."""
    from itl.errors import InconsistentEvidence

    try:
        return theory.conjoin(evidence, source=f"evidence {text}")
    except InconsistentEvidence as exc:
        raise InconsistentEvidence(f"the evidence {text!r} is impossible given what is known (no model is left)",
                                   culprit=text) from exc


__all__ = ["Goal", "UnknownName", "check_goal", "check_weight_names", "condition_on", "defined_predicates",
           "evidence_formula", "hint", "parse_goal", "query_theory", "substitutions", "to_formula",
           "unknown_predicate"]
