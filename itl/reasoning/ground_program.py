"""ProbLog front end: parse and ground a program ONCE, then resolve ground atoms on demand.

ProbLog's own engine does all the logic-programming work (unification, tabling, negation, ADs);
we keep its ``LogicFormula`` (an and/or graph over probabilistic atoms) and extend it
incrementally: when a conjoined formula mentions a derived atom we have not grounded yet, we ask
the engine to ground just that atom into the same formula.  Predicates made only of ground facts
and unconditional annotated disjunctions are enumerated up front, so resolving their atoms is a
dictionary look-up (the common case: every atom of a belief program is such a fact).
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass

from problog.engine import UnknownClause
from problog.errors import ProbLogError
from problog.formula import LogicFormula
from problog.logic import Constant, Term, Var

from itl.errors import ItlError, ParseError
from itl.logic.atoms import parse_atom_key
from itl.reasoning.clause_db import Engine
from itl.reasoning.engine_state import engine_call
from itl.reasoning.program_text import ProgramText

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
    """(line, column) of a ProbLog location (a character offset into ``text``, or ProbLog's own pair).

    Only an error message needs it, so it is computed then, never per atom: one scan of the text up to the
    offset (a scan per atom made loading a file of N facts quadratic)."""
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


def _where(text: str, loc: object) -> str:
    """`` (line L, column C)`` of a ProbLog location for an error message, or nothing when it is unknown."""
    line, col = _location(text, loc)
    return f" (line {line}, column {col})" if line is not None else ""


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


_PLAIN_ARG = re.compile(r"[A-Za-z_][A-Za-z0-9_]*|-?[0-9]+")  # a name or an integer, nothing to parse


def parse_term(key: str) -> Term:
    """A ground atom string such as ``left(o1,o2)`` as a ProbLog term (cheap path for plain names;
    anything else, e.g. a list argument ``[1, 2]``, goes through ProbLog's parser)."""
    if "(" not in key:
        return Term(key)
    functor, args = parse_atom_key(key)
    if key.endswith(")") and _PLAIN_ARG.fullmatch(functor) and all(_PLAIN_ARG.fullmatch(a) for a in args):
        return Term(functor, *(Constant(int(a)) if a.lstrip("-").isdigit() else Term(a) for a in args))
    return Term.from_string(key)


def _probability(prob: object, atom: object, text: str = "") -> float:
    """A ground atom's probability as a float in [0, 1], refused (as ProbLog does) outside it (the error
    names the line and column, found only then)."""
    if prob is True or prob is None:
        return 1.0
    if isinstance(prob, Term):
        try:
            value = float(prob)
        except (ValueError, TypeError, ProbLogError) as exc:
            why = getattr(exc, "base_message", None) or str(exc)
            where = _where(text, getattr(prob, "location", None))
            raise ProgramError(f"non-numeric probability {prob} of {atom}{where}: {why}") from None
    else:
        value = float(prob)
    if not -1e-9 <= value <= 1.0 + 1e-9:  # ProbLog's tolerance (SemiringProbability.value)
        where = _where(text, getattr(prob, "location", None))
        raise ProgramError(f"probability {prob} of {atom} is not in [0, 1]{where}")
    return min(1.0, max(0.0, value))


def _is_name(arg: object) -> bool:
    """Whether ProbLog prints the argument as its functor alone: a plain atom (no number, string, variable,
    operator or compound term)."""
    return type(arg) is Term and not arg.args and arg.probability is None and arg.op_spec is None


class GroundProgram:
    """One ProbLog program, its engine/database and the growing ground LogicFormula."""

    def __init__(self, texts: str | Sequence[str], *, source: str | os.PathLike[str] | None = None,
                 relevant_only: bool = False, propagate_evidence: bool | None = None):
        """``source``: the file the text was read from, so that ``consult``/``use_module`` resolve
        relative names against its folder and never load it (or a file already loaded) again, as
        the ``problog`` command does; without it the text is a string program (names resolve
        against the working directory).

        ``relevant_only``: keep only the relevant ground program, the probabilistic atoms that the
        queries and evidence depend on (and AD groups cut down to those members), as ``problog mpe``
        does; otherwise every ground fact predicate is enumerated too (a belief's atoms).

        ``propagate_evidence``: fix what the evidence determines before grounding the queries (see
        :meth:`_ground`); default: as the ``problog`` command (yes), or as ``problog mpe`` (no) with
        ``relevant_only``.
        """
        self.propagate_evidence = not relevant_only if propagate_evidence is None else propagate_evidence
        self.text = texts if isinstance(texts, str) else "\n".join(t.rstrip("\n") for t in texts)
        self.engine = Engine(label_all=True)
        self.relevant_only = relevant_only
        self._resolved: set[int] = set()  # nodes grounded on demand: relevant, as queries are
        where = {}
        if source is not None:
            path = os.path.abspath(os.fspath(source))
            where = {"source_root": os.path.dirname(path), "source_files": [path]}
        try:
            self.db = self.engine.prepare(ProgramText(self.text, **where))
            self._ground()
            if relevant_only:
                self._complete, self._nodes = set(), {}
            else:
                self._enumerate_fact_predicates()
                skip = self._overweight_predicates()
                if skip:  # keep their predicates out of the enumeration: grounded on demand, checked then
                    self._ground()
                    self._enumerate_fact_predicates(skip)
        except ProbLogError as exc:
            raise problog_error(exc, self.text) from None
        except RecursionError:
            raise ProgramError("ProbLog: the program is nested too deeply to parse or ground "
                               "(a term or rule body of thousands of parts?)") from None
        self.queries: list[tuple[str, int | None]] = [(str(n), k) for n, k in self.lf.queries()]
        self.evidence: list[tuple[str, int | None]] = [(str(n), k) for n, k in self.lf.evidence()]
        #: the value of each evidence, in the order of ``evidence`` (a negated key loses it for a constant)
        self.evidence_values: list[bool] = [True] * len(self.lf.get_names(self.lf.LABEL_EVIDENCE_POS)) + [
            False
        ] * len(self.lf.get_names(self.lf.LABEL_EVIDENCE_NEG))
        self.version = 0  # bumped whenever an on-demand grounding adds atoms or AD members
        self.ad_groups()  # refuse an over-weight AD that queries or evidence reach, as ProbLog does

    def _ground(self) -> None:
        """Ground queries and evidence.  As the ``problog`` command, evidence is propagated first
        (``problog mpe`` does not: the relevant program keeps its shape): what the evidence
        determines is fixed before the queries are grounded, which prunes the grounding (a negative
        cycle or an undefined atom behind a false fact is never reached) and drops query instances
        the evidence rules out.  The evidence itself stays in the formula, so P(evidence) is kept."""
        self.lf = LogicFormula(label_all=True, database=self.db)
        propagate = self.propagate_evidence and self._has_evidence()
        self._plain_tables = None
        self._scanned = 0  # formula nodes _complete_ads has seen
        self.engine.ground_all(self.db, target=self.lf, propagate_evidence=propagate)
        self._complete_ads()

    def _complete_ads(self) -> None:
        """Put every AD member grounded after evidence propagation into its AD's constraint.

        With propagated evidence ProbLog leaves a member out of its constraint when another member
        is known true (the member's node is created all the same); its pipeline rebuilds the
        constraints from the atoms' groups before compiling, so the member is false.  We do that
        rebuilding here."""
        lf = self.lf
        if not hasattr(lf, "lookup_evidence"):
            return
        with self._unpropagated():
            for index in range(self._scanned + 1, len(lf) + 1):
                node = lf.get_node(index)
                if type(node).__name__ != "atom" or node.group is None or node.is_extra:
                    continue
                constraint = lf._constraints_me.get(node.group)
                if constraint is None or index not in constraint.nodes:
                    lf._add_constraint_me(node.group, index)
            self._scanned = len(lf)

    @contextmanager
    def _unpropagated(self) -> Iterator[None]:
        """Ground without the evidence shortcut, for the fact enumeration: every fact keeps its atom
        node and name (the evidence in the formula decides its value all the same)."""
        lf = self.lf
        saved = getattr(lf, "lookup_evidence", None)
        if saved is None:
            yield
            return
        # the engine tables its answers in the formula: those under propagation (an atom the
        # evidence decides is a constant there) must not answer plain calls, so these get a table
        # of their own
        tables = getattr(lf, "_cache", None)
        del lf.lookup_evidence
        if self._plain_tables is not None:
            lf._cache = self._plain_tables
        elif tables is not None:
            del lf._cache
        try:
            yield
        finally:
            self._plain_tables = getattr(lf, "_cache", None)
            if tables is not None:
                lf._cache = tables
            lf.lookup_evidence = saved

    def _has_evidence(self) -> bool:
        return any(self.db.find(Term("evidence", *[None] * n)) is not None for n in (1, 2))

    # -- annotated disjunctions -----------------------------------------------------------------
    def _ads(self) -> list[tuple[object, list[int], float]]:
        """Nontrivial ADs of the ground formula as (constraint, member nodes, sum of weights)."""
        from problog.constraint import ConstraintAD

        out = []
        for c in self.lf.constraints():
            if not isinstance(c, ConstraintAD):
                raise ProgramError(f"unsupported ProbLog constraint {c}")
            if c.is_nontrivial():
                nodes = sorted(c.nodes)
                total = sum(_probability(self.lf.get_node(n).probability, self._head(n), self.text) for n in nodes)
                out.append((c, nodes, total))
        return out

    def _head(self, index: int) -> Term:
        """The atom an AD member stands for (ProbLog names some members ``choice(G, I, head)``)."""
        name = self.lf.get_node(index).name
        if isinstance(name, Term) and name.functor == "choice" and name.arity == 3:
            return name.args[2]
        return name

    def _overweight_predicates(self) -> set[tuple[str, int]]:
        return {(h.functor, h.arity) for _, nodes, total in self._ads() if total > 1.0 + 1e-9
                for h in map(self._head, nodes) if isinstance(h, Term)}

    def _reachable_atoms(self) -> set[int]:
        """Atom nodes the queries, the evidence and the on-demand groundings depend on."""
        roots = [k for _, k in self.lf.queries()] + [k for _, k in self.lf.evidence()] + list(self._resolved)
        stack = [abs(k) for k in roots if isinstance(k, int) and k != 0]
        seen: set[int] = set()
        atoms = set()
        while stack:
            i = stack.pop()
            if i in seen:
                continue
            seen.add(i)
            node = self.lf.get_node(i)
            if type(node).__name__ == "atom":
                atoms.add(i)
            else:
                stack.extend(abs(c) for c in node.children if c)
        return atoms

    def ad_groups(self) -> list[tuple[list[int], int | None]]:
        """The exclusivity groups to compile, as (member nodes, "no choice" node), with ProbLog's semantics.

        An AD whose weights sum to at most 1 (+1e-9) is one group.  One that sums above 1 is refused
        (ProbLog's ``InvalidValue``) when queries, evidence or on-demand groundings reach two of its
        members or more; ProbLog never checks one that they do not reach, and answers as if only the
        members they reach (at most one) were in it, so here too its other members are independent.
        """
        out = []
        reachable: set[int] | None = None
        if self.relevant_only:
            reachable = self._reachable_atoms()
        for c, nodes, total in self._ads():
            extra = c.extra_node or None
            if self.relevant_only:
                nodes = [n for n in nodes if n in reachable]
                if not nodes:
                    continue
            if total <= 1.0 + 1e-9:
                out.append((nodes, extra))
                continue
            if reachable is None:
                reachable = self._reachable_atoms()
            live = [n for n in nodes if n in reachable]
            weights = [_probability(self.lf.get_node(n).probability, None) for n in live]
            if len(live) >= 2 and sum(weights) > 1.0 + 1e-9:
                names = ", ".join(str(self._head(n)) for n in nodes)
                first = self.lf.get_node(nodes[0]).probability
                where = _where(self.text, getattr(first, "location", None))
                raise ProgramError(f"annotated disjunction weights sum to {total:.10g} > 1 (members {names}){where}")
            if len(live) >= 2:
                out.append((live, extra))
        return out

    # -- enumeration of fact predicates -----------------------------------------------------
    def _enumerate_fact_predicates(self, skip: set[tuple[str, int]] = frozenset()) -> None:
        """Ground every predicate that consists of ground facts / unconditional ADs only."""
        self._complete: set[tuple[str, int]] = set()
        self._nodes: dict[str, int | None] = {}
        self._shared_names: dict[str, Term] = {}
        db = self.db
        with self._unpropagated():
            for _, node in db.enum_nodes():
                if type(node).__name__ != "define":
                    continue
                if (node.functor, node.arity) in skip:
                    continue
                if not node.children:
                    continue
                facts = [db.get_node(c) for c in node.children]
                if not self._add_facts(node.functor, node.children, facts):
                    if not all(map(self._is_plain, facts)):
                        continue
                    term = Term(node.functor, *[Var(f"V{i}") for i in range(node.arity)])
                    self.engine.ground(db, term, target=self.lf, label=LABEL)
                self._complete.add((node.functor, node.arity))
        for name, key in self.lf.get_names(LABEL):
            self._nodes[str(name)] = key

    def _add_facts(self, functor: str, ids: Sequence[int], facts: list) -> bool:
        """What ``engine.ground`` does for a predicate made of facts (ProbLog keeps one with variables as a
        clause), such as a belief's objects, observed relations and grounded atoms, a thousand at 16 objects,
        without its engine: each fact's atom in the facts' order, added as the engine adds it (no node for a
        certain fact), and its name.  False, with nothing added, for a predicate the engine must ground: one with
        a clause or an annotated disjunction, or a repeated fact with a probability."""
        if not all(type(f).__name__ == "fact" for f in facts):
            return False
        plain, shared = functor != ".", self._shared_names  # (a list cell prints as a list)
        names = []
        for f in facts:
            if plain and all(map(_is_name, f.args)):
                # equal plain atoms as one term, whose hash is computed once, and the text ProbLog prints
                name = Term(functor, *[shared.setdefault(a.functor, a) for a in f.args])
                name.repr = f"{functor}({','.join(a.functor for a in f.args)})" if f.args else functor
                name.reprhash = hash(name.repr)
            else:
                name = Term(functor, *f.args)
            names.append(name)
        if any(f.probability is not None for f in facts) and len(set(names)) < len(names):
            return False  # the engine joins a repeated fact's atoms in an or-node (the names' hashes are kept)
        lf = self.lf  # no semiring: a zero weight is an atom too, and no fact goes without an answer
        for i, f, name in zip(ids, facts, names, strict=True):
            lf.add_name(name, lf.add_atom(i, f.probability, name=name), LABEL)
        return True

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
            with engine_call(self.engine, key):  # a failed call must not leave the engine unusable
                self.engine.ground(self.db, term, target=self.lf, label=LABEL)
        except UnknownClause:
            self._nodes[key] = None
            return None
        except ProbLogError as exc:
            raise problog_error(exc, self.text) from None
        self._complete_ads()
        node = self.lf._names.get(LABEL, {}).get(term)
        self._nodes[key] = node
        if isinstance(node, int) and node != 0:
            self._resolved.add(node)
        if len(self.lf) != n_before or self._constraint_signature() != c_before:
            self.version += 1
        return node

    def atom_node(self, name: str) -> int | None:
        """LogicFormula node of a probabilistic atom's name (its fact alone, or the or-node of all its
        clauses); None for names that are not atoms of the program (e.g. ``a#2``)."""
        if name in self._nodes:
            return self._nodes[name]
        try:
            parse_term(name)
        except Exception:  # noqa: BLE001 - internal names (AD choices) do not parse as atoms
            return None
        return self.resolve(name)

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
        # under propagated evidence a rule's head can be its choice atom itself (the body is known
        # true): that atom keeps its choice name, it is no fact of the head's (weights go by name)
        propagated = hasattr(self.lf, "lookup_evidence")
        for name, index, _ in self.lf.get_names_with_label():
            text = str(name)
            if isinstance(index, int) and index > 0 and index not in names and not text.startswith("choice("):
                if propagated and str(self.lf.get_node(index).name).startswith("choice("):
                    continue
                names[index] = text
        if self.relevant_only:  # no enumeration named the alternatives of body-less ADs: name them by head
            for index, node, kind in self.lf:
                if kind == "atom" and index not in names and self._is_fact_choice(node.name):
                    names[index] = str(node.name.args[2])
        return names

    def _is_fact_choice(self, name: object) -> bool:
        """Whether ``choice(G, I, head)`` is an alternative of an AD without body (a fact, named by
        its head), not the choice of a probabilistic rule (internal: whether the rule fires)."""
        if not (isinstance(name, Term) and name.functor == "choice" and name.arity == 3):
            return False
        group = name.args[0]
        if not isinstance(group, Constant) or not isinstance(group.value, int):
            return False
        try:
            body = self.db.get_node(group.value)
        except (IndexError, KeyError):
            return False
        return type(body).__name__ == "call" and body.functor == "true" and not body.args

    def atomics(self) -> list[tuple[int, Atomic]]:
        """Every probabilistic atom node of the ground formula, with its metadata."""
        out = []
        seen: dict[str, int] = {}
        known = self._atom_names()
        live = self._relevant_with_extras() if self.relevant_only else None
        for index, node, kind in self.lf:
            if kind != "atom" or (live is not None and index not in live):
                continue
            if node.is_extra:
                prob, name = None, f"{node.name}"
            else:
                prob = _probability(node.probability, node.name, self.text)
                name = known.get(index) or (str(node.name) if node.name is not None else f"atom{index}")
            if name in seen:  # same atom from two clauses: keep the names distinct
                seen[name] += 1
                name = f"{name}#{seen[name]}"
            else:
                seen[name] = 1
            out.append((index, Atomic(node.identifier, name, node.name, prob, node.group)))
        return out

    def _relevant_with_extras(self) -> set[int]:
        """The relevant atom nodes and the "none" atom of each AD that has a relevant member."""
        live = self._reachable_atoms()
        for c, nodes, _ in self._ads():
            if c.extra_node and any(n in live for n in nodes):
                live.add(c.extra_node)
        return live
