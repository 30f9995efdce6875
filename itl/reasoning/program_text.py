"""A ProbLog program text whose leading block of plain facts is read without ProbLog's tokenizer.

A belief program starts with hundreds of generated one-line facts (the objects, the observed relations, the
grounded atoms ``0.37::red(o1).``), and ProbLog's parser, which reads a character at a time, took a quarter of
a recompilation on them at 16 objects.  :class:`ProgramText` builds those facts as ProbLog's parser builds them
(the same terms, probabilities and character locations, so errors point at the same line and column) and hands
the rest of the text to ProbLog's parser with every offset unchanged.

Only lines that are whole statements by themselves are taken, from the top of the text down to the first line
that is not one: a ``%`` comment, a blank line, or ``[P::]name[(arg,...)].`` with lower-case names (operator
words such as ``is`` or ``mod`` too: in these places ProbLog reads them as plain names) and ``P`` a plain
decimal float.  Anything else, and any program that uses ProbLog's negated
heads (which rename facts across the whole program), goes through ProbLog's parser whole.
"""

from __future__ import annotations

import re

from problog.logic import Constant, Term
from problog.program import PrologString

_NAME = r"[a-z][A-Za-z0-9_]*"
_FACT = re.compile(rf"(?:(\d+\.\d+(?:[eE][-+]?\d+)?|\d+[eE][-+]?\d+)::)?({_NAME})(?:\(({_NAME}(?:,{_NAME})*)\))?\.")


def leading_facts(text: str, identifier: int = 0) -> tuple[list[Term], int]:
    """The plain facts of the text's leading block, as ProbLog's parser builds them, and where the block ends
    (a character offset at a line start; 0 when the text does not start with such a block)."""
    facts: list[Term] = []
    pos, end, n = 0, 0, len(text)
    while pos < n:
        eol = text.find("\n", pos)
        if eol < 0:  # a last line without newline: left to ProbLog
            break
        if pos == eol or text[pos] == "%":
            pos = eol + 1
            continue
        m = _FACT.fullmatch(text, pos, eol)
        if m is None:
            break
        prob, functor, args = m.group(1), m.group(2), m.group(3)
        if args is None:
            term = Term(functor, location=(identifier, m.start(2)))
        else:
            at, built = m.start(3), []
            for a in args.split(","):
                built.append(Term(a, location=(identifier, at)))
                at += len(a) + 1
            term = Term(functor, *built, location=(identifier, m.start(2)))
        if prob is not None:
            term.probability = Constant(float(prob), location=(identifier, pos))
        facts.append(term)
        pos = end = eol + 1
    return facts, end


class ProgramText(PrologString):
    """:class:`problog.program.PrologString` with the leading plain facts built directly (same statements,
    same locations, same line table: the text itself is what ProbLog reports lines from)."""

    def __init__(self, string: str, **kwargs: object):
        super().__init__(string, **kwargs)
        self._text, self._identifier, self._statements = string, kwargs.get("identifier", 0), None

    def _program(self) -> list:
        if self._statements is None:
            self._statements = self._parse()
        return self._statements

    def _parse(self) -> list:
        text = self._text
        facts, end = leading_facts(text, self._identifier)
        if not facts:
            return list(self.parser.parseString(text))
        # the block's lines as comments of their own lengths: every later offset and line stays where it was
        mask = "\n".join("%" + " " * (len(line) - 1) if line else "" for line in text[:end].split("\n"))
        rest = list(self.parser.parseString(mask + text[end:]))
        if getattr(self.parser.factory, "neg_head_lits", None):  # negated heads rename facts program-wide
            return list(PrologString(text, identifier=self._identifier))
        return facts + rest
