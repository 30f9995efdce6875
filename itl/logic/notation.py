"""LF notation: the thesis-style (Unicode) or ASCII text of formulas, printed and parsed.

The printer is :func:`itl.logic.formula.to_string` (each node prints itself); the parser is
:mod:`itl.logic.lf_parser`.  They are exact inverses on formula trees:
``parse_formula(to_string(f, ascii=a)) == f`` for both spellings.  This module is the one place
to import both from.
"""

from __future__ import annotations

from itl.logic.formula import to_string
from itl.logic.lf_parser import parse_formula, parse_lf_refexpr
from itl.logic.symbols import ASCII, UNICODE, VAR_PATTERN, is_variable_name

__all__ = ["ASCII", "UNICODE", "VAR_PATTERN", "is_variable_name", "parse_formula", "parse_lf_refexpr", "to_string"]
