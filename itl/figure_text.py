"""Text that fits a matplotlib figure: labels and titles wrapped at word boundaries, never inside a word
(an object id such as ``o12`` is never split or cut)."""

from __future__ import annotations

import re
import textwrap

# average advance of a character of matplotlib's default sans-serif font, in units of the font size
_CHAR_EM = 0.6


_GLUE = "\u00a0"  # no-break space: textwrap does not break there
_PARENTHESISED = re.compile(r"\([^()]*\)")


def wrap_words(text: str, width: int, max_lines: int | None = None) -> str:
    """``text`` on lines of at most ``width`` characters, broken between words; a parenthesised group such
    as "(points to o5, o6)" stays on one line when it fits, and the line breaks of ``text`` are kept.  Past ``max_lines`` the last kept line ends in
    "…" after a whole word.  A single word longer than ``width`` stays whole."""
    glued = _PARENTHESISED.sub(lambda m: m[0].replace(" ", _GLUE) if len(m[0]) <= width else m[0], text)
    lines = [line.replace(_GLUE, " ") for part in glued.split("\n")  # a given line break is kept
             for line in textwrap.wrap(part, width, break_long_words=False, break_on_hyphens=False) or [""]]
    if max_lines is not None and len(lines) > max_lines:
        kept = lines[:max_lines]
        words = kept[-1].split(" ")
        while len(words) > 1 and len(" ".join(words)) + 2 > width:
            words.pop()
        kept[-1] = " ".join(words) + " …"
        lines = kept
    return "\n".join(lines)


def chars_across(width_inches: float, fontsize_points: float) -> int:
    """How many characters of the default font fit across ``width_inches`` at ``fontsize_points``."""
    return max(8, int(width_inches * 72 / (_CHAR_EM * fontsize_points)))


def fit_title(text: str, width_inches: float, fontsize_points: float) -> str:
    """A title wrapped so that every line fits ``width_inches`` (a figure's or an axes' width)."""
    return wrap_words(text, chars_across(width_inches, fontsize_points))
