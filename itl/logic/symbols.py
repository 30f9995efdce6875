"""LF notation's symbol tables and variable naming, shared by the printer and the parser."""

from __future__ import annotations

import re

VAR_PATTERN = re.compile(r"^[xyz][0-9]*$")
"""Variable names; every other identifier in argument position is a constant."""

UNICODE = {"not": "¬", "and": "∧", "or": "∨", "implies": "→", "iff": "↔", "true": "⊤", "false": "⊥",
           "==": "=", ">=": "≥", "<=": "≤"}
ASCII = {"not": "~", "and": "&", "or": "|", "implies": "->", "iff": "<->", "true": "true", "false": "false",
         "==": "=", ">=": ">=", "<=": "<="}


def is_variable_name(name: str) -> bool:
    return bool(VAR_PATTERN.match(name))
