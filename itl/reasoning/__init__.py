"""Exact inference: ProbLog grounds, we compile to SDD (PySDD) and answer CON / MPE / entropy.

Modules: ``ground_program`` (ProbLog front end: parse and ground once), ``program_text`` (a program's
leading plain facts read as ProbLog's parser reads them, without its tokenizer), ``vtree`` (object-major
variable order), ``counting`` (DP encoding of Count), ``compile`` (ground program / formula -> SDD),
``circuit`` (WMC: all marginals in one pass), ``maxproduct`` (MPE by max-product, with a tie rule),
``entropy`` (binary entropy), ``theory`` (the immutable :class:`Theory` API), ``mpe_world`` (the MPE as a
value), ``render`` (formula -> ProbLog text), ``oracle`` (brute-force enumerator of programs, the test oracle).
"""

from typing import Any

from itl.reasoning.mpe_world import MpeWorld
from itl.reasoning.render import formula_to_problog, render_program
from itl.reasoning.theory import Theory

__all__ = ["MpeWorld", "Theory", "binary_entropy", "formula_to_problog", "render_program"]


def __getattr__(name: str) -> Any:
    """``binary_entropy`` on first use: it needs numpy, which ``itl infer`` does not load."""
    if name == "binary_entropy":
        from itl.reasoning.entropy import binary_entropy

        return binary_entropy
    raise AttributeError(f"module 'itl.reasoning' has no attribute {name!r}")
