"""Numbers as a trace prints them: fixed decimals, and a value that rounds to zero without a sign.

A score that is 0 in exact arithmetic (an information gain when every answer leaves the belief as it was)
comes out of float sums as ±1e-17, and which sign depends on the CPU and the summation order; ``-0.000``
beside ``0.000`` would make two runs' traces differ in text where their decisions agree.
"""

from __future__ import annotations


def fixed(value: float, digits: int = 3) -> str:
    """``value`` with ``digits`` decimals (``f"{value:.{digits}f}"``), ``0.000`` for anything that rounds to 0."""
    text = f"{value:.{digits}f}"
    if text.startswith("-") and not text.strip("-0."):
        return text[1:]
    return text
