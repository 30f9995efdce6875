"""``:program`` in the chat: the belief's ProbLog program, short by default, whole with ``:program all``.

The whole program (``Belief.program()``) lists every observed relation fact, the grounded atoms one per
line, the counting rules of kb/counting.pl and every Δ formula's clauses: hundreds of lines for a scene
of six objects.  The short view keeps what a teacher asks about — the words, the rule blocks given, and
Δ, each formula with its source — and counts the rest.  In both views a comment longer than a line
is wrapped between words onto comment lines, so no line wraps in a terminal.
"""

from __future__ import annotations

import textwrap

from itl.belief.state import Belief
from itl.logic.notation import to_string

WIDTH = 100  # characters per line


def comment(text: str, indent: str = "    ") -> list[str]:
    """``% text`` on lines of at most :data:`WIDTH` characters, broken between words."""
    return textwrap.wrap(text, WIDTH, initial_indent="% ", subsequent_indent="% " + indent,
                         break_long_words=False, break_on_hyphens=False) or ["%"]


def whole_program(b: Belief) -> list[str]:
    """``Belief.program()`` with its long comment lines wrapped."""
    out: list[str] = []
    for line in b.program().rstrip("\n").splitlines():
        out += comment(line[2:]) if line.startswith("% ") and len(line) > WIDTH else [line]
    return out


def short_program(b: Belief) -> list[str]:
    """The program's words, rule blocks and Δ; the relation facts, neural facts and kb rules counted."""
    relations = sorted(b.relations)
    names = sorted({r.partition("(")[0] for r in relations})
    total = len(b.program().splitlines())
    out = comment(f"the belief's program, short: ':program all' prints all {total} lines")
    out += comment(f"objects: {', '.join(b.objects)}")
    out += comment(f"observed relations: {len(relations)} facts" + (f" ({', '.join(names)})" if names else "")
                   + "; unlisted relation atoms are false")
    if b.vocabulary:
        out += comment(f"grounded atoms: nn(grounder, [o]) :: p(o). for p in {', '.join(b.vocabulary)} and each "
                       f"object ({len(b.vocabulary) * len(b.objects)} neural facts)")
    for src in b.rules():
        out += comment(f"rules from {src.label}")
        out += src.text.rstrip("\n").splitlines()
    if b.delta:
        out += comment("Δ, what was said in this scene (each formula is evidence; its clauses in ':program all'):")
        for i, (f, source) in enumerate(b.delta, start=1):
            out += comment(f"Δ{i}" + (f" from {source!r}" if source else "") + f": {to_string(f)}")
    else:
        out += comment("Δ is empty: nothing was said in this scene yet")
    return out
