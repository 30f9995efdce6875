"""ProbLog front end: parse and ground a program ONCE, then resolve ground atoms on demand.

ProbLog's own engine does all the logic-programming work (unification, tabling, negation, ADs);
we keep its ``LogicFormula`` (an and/or graph over probabilistic atoms) and extend it
incrementally: when a conjoined formula mentions a derived atom we have not grounded yet, we ask
the engine to ground just that atom into the same formula.  Predicates made only of ground facts
and unconditional annotated disjunctions are enumerated up front, so resolving their atoms is a
dictionary look-up (the common case: every atom of a belief program is such a fact).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from problog.engine import DefaultEngine, UnknownClause
from problog.errors import ProbLogError
from problog.formula import LogicFormula
from problog.logic import Constant, Term, Var
from problog.program import PrologString

from itl.errors import ItlError, ParseError
from itl.logic.atoms import parse_atom_key

LABEL = "itl"  # label of the names we ground ourselves (kept by cycle breaking)


class ProgramError(ItlError, ValueError):
    """A ProbLog program that parses but cannot be grounded (non-ground query, bad builtin use...)."""


@dataclass(frozen=True, slots=True)
class Atomic:
    """An SDD variable's source: a ProbLog atom node (probabilistic fact or AD choice)."""

    identifier: object  # ProbLog's atom identifier, stable across LogicFormula/LogicDAG copies
    name: str  # user-facing atom string, e.g. "red(o1)"
    term: Term | None
    probability: float | None  # None for the implicit "no choice" atom of an AD (complement weight)
    group: object  # AD group (None for independent facts)


def _location(text: str, loc: object) -> tuple[int | None, int | None]:
    if isinstance(loc, tuple) and len(loc) == 3:
        return loc[1], loc[2]
    if isinstance(loc, tuple) and len(loc) == 2 and isinstance(loc[1], int):
        pos = loc[1]
    elif isinstance(loc, int):
        pos = loc
    else:
        return None, None
    line = text.count("\n", 0, pos) + 1
    col = pos - (text.rfind("\n", 0, pos) + 1) + 1
    return line, col


def problog_error(exc: ProbLogError, text: str) -> ItlError:
    """Translate a ProbLog exception into ours, naming line and column when ProbLog knows them."""
    from problog.errors import ParseError as PlParseError

    line, col = _location(text, getattr(exc, "location", None))
    msg = getattr(exc, "base_message", None) or str(exc)
    if isinstance(exc, PlParseError):
        return ParseError(f"ProbLog syntax error: {msg}", text, col, line)
    where = f" (line {line}, column {col})" if line is not None else ""
    err = ProgramError(f"ProbLog: {msg}{where}")
    err.reason, err.line, err.column = msg, line, col  # for callers that map lines back to their own text
    return err


def parse_term(key: str) -> Term:
    """A ground atom string such as ``left(o1,o2)`` as a ProbLog term (cheap path for plain names)."""
    if "(" not in key:
        return Term(key)
    functor, args = parse_atom_key(key)
    if key.endswith(")") and "'" not in key and '"' not in key and not any("(" in a for a in args):
        return Term(functor, *(Constant(int(a)) if a.lstrip("-").isdigit() else Term(a) for a in args))
    return Term.from_string(key)


class GroundProgram:
    """One ProbLog program, its engine/database and the growing ground LogicFormula."""

    def __init__(self, texts: str | Sequence[str]):
        self.text = texts if isinstance(texts, str) else "\n".join(t.rstrip("\n") for t in texts)
        self.engine = DefaultEngine(label_all=True)
        try:
            self.db = self.engine.prepare(PrologString(self.text))
            self.lf = LogicFormula(label_all=True, database=self.db)
            self.engine.ground_all(self.db, target=self.lf)
            self._enumerate_fact_predicates()
        except ProbLogError as exc:
            raise problog_error(exc, self.text) from None
        self.queries: list[tuple[str, int | None]] = [(str(n), k) for n, k in self.lf.queries()]
        self.evidence: list[tuple[str, int | None]] = [(str(n), k) for n, k in self.lf.evidence()]
        self.version = 0  # bumped whenever an on-demand grounding adds atoms or AD members

    # -- enumeration of fact predicates -----------------------------------------------------
    def _enumerate_fact_predicates(self) -> None:
        """Ground every predicate that consists of ground facts / unconditional ADs only."""
        self._complete: set[tuple[str, int]] = set()
        self._nodes: dict[str, int | None] = {}
        db = self.db
        for _, node in db.enum_nodes():
            if type(node).__name__ != "define":
                continue
            if node.children and all(self._is_plain(db.get_node(c)) for c in node.children):
                term = Term(node.functor, *[Var(f"V{i}") for i in range(node.arity)])
                self.engine.ground(db, term, target=self.lf, label=LABEL)
                self._complete.add((node.functor, node.arity))
        for name, key in self.lf.get_names(LABEL):
            self._nodes[str(name)] = key

    def _is_plain(self, node: object) -> bool:
        """A ground fact, or a ground head of an annotated disjunction without body."""
        kind = type(node).__name__
        if kind not in ("fact", "clause"):
            return False
        if not all(isinstance(a, Term) and a.is_ground() for a in node.args):
            return False
        if kind == "fact":
            return True
        if node.group is None:
            return False
        body = self.db.get_node(node.child)  # conj(body, choice) for an AD member
        if type(body).__name__ != "conj":
            return False
        first = self.db.get_node(body.children[0])  # call of the AD's shared body predicate
        if type(first).__name__ != "call" or first.defnode is None or first.defnode < 0:
            return False
        define = self.db.get_node(first.defnode)
        for c in getattr(define, "children", ()):
            clause = self.db.get_node(c)
            inner = self.db.get_node(clause.child) if type(clause).__name__ == "clause" else None
            if type(inner).__name__ != "call" or inner.functor != "true":
                return False
        return True

    # -- resolution ---------------------------------------------------------------------------
    def resolve(self, key: str) -> int | None:
        """LogicFormula node of a ground atom: 0 = true, None = false (closed world), ±index otherwise."""
        if key in self._nodes:
            return self._nodes[key]
        term = parse_term(key)
        if (term.functor, term.arity) in self._complete or not self._defined(term):
            self._nodes[key] = None
            return None
        n_before, c_before = len(self.lf), self._constraint_signature()
        try:
            self.engine.ground(self.db, term, target=self.lf, label=LABEL)
        except UnknownClause:
            self._nodes[key] = None
            return None
        except ProbLogError as exc:
            raise problog_error(exc, self.text) from None
        node = self.lf._names.get(LABEL, {}).get(term)
        self._nodes[key] = node
        if len(self.lf) != n_before or self._constraint_signature() != c_before:
            self.version += 1
        return node

    def _defined(self, term: Term) -> bool:
        return self.db.find(term) is not None or self.db.get_builtin(term.signature) is not None

    def _constraint_signature(self) -> tuple:
        return tuple(sorted((str(c.group), len(c.nodes)) for c in self.lf.constraints() if hasattr(c, "group")))

    def knows(self, key: str) -> bool:
        """Whether the program defines the predicate of ``key`` at all (for ``:- unknown(fail).``)."""
        term = parse_term(key)
        return (term.functor, term.arity) in self._complete or self._defined(term)

    # -- atoms ----------------------------------------------------------------------------------
    def _atom_names(self) -> dict[int, str]:
        """Index -> the atom string users know it by (fact/AD head first, then any other label)."""
        names: dict[int, str] = {}
        for key, index in self._nodes.items():
            if isinstance(index, int) and index > 0:
                names.setdefault(index, key)
        for name, index, _ in self.lf.get_names_with_label():
            text = str(name)
            if isinstance(index, int) and index > 0 and index not in names and not text.startswith("choice("):
                names[index] = text
        return names

    def atomics(self) -> list[tuple[int, Atomic]]:
        """Every probabilistic atom node of the ground formula, with its metadata."""
        out = []
        seen: dict[str, int] = {}
        known = self._atom_names()
        for index, node, kind in self.lf:
            if kind != "atom":
                continue
            if node.is_extra:
                prob, name = None, f"{node.name}"
            else:
                prob = node.probability
                if isinstance(prob, Term):
                    try:
                        prob = float(prob)
                    except (ValueError, TypeError):
                        raise ProgramError(f"non-numeric probability {prob} of {node.name}") from None
                elif prob is True:
                    prob = 1.0
                name = known.get(index) or (str(node.name) if node.name is not None else f"atom{index}")
            if name in seen:  # same atom from two clauses: keep the names distinct
                seen[name] += 1
                name = f"{name}#{seen[name]}"
            else:
                seen[name] = 1
            out.append((index, Atomic(node.identifier, name, node.name, prob, node.group)))
        return out
