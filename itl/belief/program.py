"""The belief as a ProbLog program: what is compiled, and what a user reads and extends.

Layout of the text (docs/method.md, Inference):

1. ``object/1`` facts and the observed relation facts of the scene (certain);
2. one probabilistic fact per grounded atom ``p(o)``, p ∈ V, o ∈ O, object-major — shown either in
   DeepProbLog notation ``nn(grounder, [o3]) :: red(o3).`` or resolved to its numeric weight
   ``0.73::red(o3).`` (the resolved text is what the engine compiles);
3. rules: kb/ files and user rules, verbatim;
4. Δ: each utterance's ground formula as clauses + ``evidence/1`` (see :mod:`itl.reasoning.render`).

Parts 1–3 only change with the scene, the vocabulary or the rules and are compiled once; part 4 is
conjoined into the compiled circuit formula by formula.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from itl.errors import ItlError, ParseError
from itl.grounding.network import NETWORK_NAME
from itl.logic.atoms import atom_key
from itl.logic.formula import OBJECT, Formula

# repr() of a float is the shortest text that reads back to the same double: the resolved program is
# exactly the weights the engine uses.
_fmt_weight = repr


@dataclass(frozen=True)
class RuleSource:
    """A named block of user/kb ProbLog text and where it came from (shown in the program and in errors).

    ``name`` identifies the block for :meth:`Belief.add_rules` (re-adding a name replaces the block)
    and :meth:`Belief.remove_rules`; a file's default name is its path as given."""

    text: str
    origin: str
    name: str | None = None

    @property
    def label(self) -> str:
        """How errors and the program text name the block."""
        if self.name is None or self.name == self.origin:
            return self.origin
        return f"{self.origin} ({self.name!r})" if self.origin != "<user rules>" else f"rules {self.name!r}"

    @classmethod
    def load(cls, source: str | os.PathLike[str], name: str | None = None) -> RuleSource:
        """A ``Path``/PathLike is read as a file; so is a one-line ``str`` ending in ``.pl`` (a missing
        file is then an error, not ProbLog text); any other ``str`` is ProbLog text."""
        if isinstance(source, str) and looks_like_path(source):
            source = Path(source.strip())
            if not source.is_file():
                raise ItlError(f"rules file {str(source)!r} not found")
        if isinstance(source, os.PathLike):
            p = Path(source)
            from itl.inputs import read_text

            return cls(read_text(p, "rules"), str(p), name if name is not None else str(p))
        if not isinstance(source, str):
            raise TypeError(f"rules must be ProbLog text (str) or a path, not {type(source).__name__}")
        return cls(source, "<user rules>", name)


def looks_like_path(text: str) -> bool:
    """A one-line string ending in ``.pl`` names a file (no ProbLog program is written like that)."""
    t = text.strip()
    return "\n" not in t and t.endswith(".pl") and ":-" not in t and "::" not in t


def rule_heads(rules: Sequence[RuleSource]) -> set[tuple[str, int]]:
    """Predicates (name, arity) that the rules define; validates the ProbLog syntax.

    A unary predicate defined by a rule (``cuboid(X) :- cube(X).``) is derived, not a grounded
    symbol: it never enters the vocabulary or the support memory.
    """
    from problog.logic import AnnotatedDisjunction, Clause, Term
    from problog.parser import ParseError as PLParseError
    from problog.program import PrologString

    heads: set[tuple[str, int]] = set()
    for src in rules:
        try:
            clauses = list(PrologString(src.text))
        except PLParseError as exc:
            line, col = parse_error_location(exc)
            where = f" line {line}, column {col}" if line is not None else ""
            raise ParseError(f"{src.label}{where}: {getattr(exc, 'base_message', None) or exc}", src.text,
                             None, None) from None
        except RecursionError:
            raise ParseError(f"{src.label}: nested too deeply to parse (a rule body of thousands of parts?)",
                             src.text) from None
        for c in clauses:
            if isinstance(c, AnnotatedDisjunction):
                targets = list(c.heads)
            elif isinstance(c, Clause):
                targets = [c.head]
            elif isinstance(c, Term):
                targets = [c]
            else:  # pragma: no cover - problog yields only the above
                continue
            for h in targets:
                if h.functor in ("query", "evidence", ":-", "_directive"):  # _directive: a `:- goal.` line
                    continue
                heads.add((str(h.functor), h.arity))
    return heads


def parse_error_location(exc: object) -> tuple[int | None, int | None]:
    """1-based (line, column) of a ProbLog parse error in the text it parsed (ProbLog's
    ``location`` is (file, line, 0-based column))."""
    loc = getattr(exc, "location", None)
    if isinstance(loc, tuple) and len(loc) == 3 and isinstance(loc[1], int) and isinstance(loc[2], int):
        return loc[1], loc[2] + 1
    return None, None


def evidence_atoms(rules: Sequence[RuleSource]) -> set[str]:
    """Atoms the rules use as ``evidence/1,2`` (constraints, not quantities worth reporting)."""
    from problog.logic import Term
    from problog.program import PrologString

    out: set[str] = set()
    for src in rules:
        for c in PrologString(src.text):
            if isinstance(c, Term) and c.functor == "evidence" and c.arity in (1, 2):
                target = c.args[0]
                if target.functor == "\\+" and target.arity == 1:
                    target = target.args[0]
                out.add(str(target))
    return out


def rule_block_at(text: str, rules: Sequence[RuleSource], line: int) -> tuple[RuleSource, int] | None:
    """The rule block of the program ``text`` that holds ``line`` (1-based), with the line number
    inside the block; None when the line is not inside a block (the generated part of the program)."""
    lines = text.splitlines()
    for src in rules:
        marker = f"% rules from {src.label}"
        n = len(src.text.rstrip("\n").splitlines())
        for i, ln in enumerate(lines):
            if ln == marker and i + 1 < line <= i + 1 + n:
                return src, line - (i + 1)
    return None


def block_of_text(rules: Sequence[RuleSource], needle: str) -> RuleSource | None:
    """The first rule block whose text contains ``needle`` (spaces ignored)."""
    squeeze = needle.replace(" ", "")
    for src in rules:
        if squeeze in src.text.replace(" ", ""):
            return src
    return None


def neural_fact(pred: str, obj: str) -> str:
    """DeepProbLog-style neural fact: the grounder network's output for ``obj`` is the probability."""
    return f"nn({NETWORK_NAME}, [{obj}]) :: {atom_key(pred, obj)}."


def base_program(objects: Sequence[str], vocabulary: Sequence[str], weights: Mapping[str, float] | None,
                 relations: Iterable[str], rules: Sequence[RuleSource], *, header: str = "") -> str:
    """Parts 1–3 of the belief program; ``weights=None`` prints the neural facts unresolved."""
    lines: list[str] = []
    if header:
        lines += [f"% {h}" if h else "%" for h in header.splitlines()]
    lines.append("% objects of the scene")
    lines += [f"{atom_key(OBJECT, o)}." for o in objects]
    rel = sorted(relations)
    if rel:
        lines.append("% observed relations (closed world: unlisted relation atoms are false)")
        lines += [f"{r}." for r in rel]
    if vocabulary:
        lines.append("% grounded atoms p(o), p in V" + (" (neural facts)" if weights is None else
                                                         " (weights resolved from the grounder)"))
        for o in objects:
            for p in vocabulary:
                key = atom_key(p, o)
                lines.append(neural_fact(p, o) if weights is None else f"{_fmt_weight(float(weights[key]))}::{key}.")
    for src in rules:
        lines.append(f"% rules from {src.label}")
        lines.append(src.text.rstrip("\n"))
    return "\n".join(lines) + "\n"


def delta_name(index: int) -> str:
    """Name of the i-th formula of Δ in the program text (``delta_1``, ...)."""
    return f"delta_{index}"


def render_delta(delta: Sequence[tuple[Formula, str | None]]) -> str:
    """Part 4: every formula of Δ as named clauses with ``evidence/1``, commented with its source."""
    from itl.logic.notation import to_string
    from itl.reasoning.render import counting_prelude, formula_to_problog, needs_counting

    out: list[str] = []
    if any(needs_counting(f) for f, _ in delta):
        out.append("% counting predicates (kb/counting.pl)")
        out.append(counting_prelude().rstrip("\n"))
    for i, (f, source) in enumerate(delta, start=1):
        out.append(f"% Δ{i}" + (f" from {source!r}" if source else "") + f": {to_string(f)}")
        out.append(formula_to_problog(f, delta_name(i)).rstrip("\n"))
    return ("\n".join(out) + "\n") if out else ""
