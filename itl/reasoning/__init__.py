"""Exact inference: ProbLog grounds, we compile to SDD (PySDD) and answer CON / MPE / entropy.

Modules: ``ground_program`` (ProbLog front end: parse and ground once), ``vtree`` (object-major variable order), ``counting``
(DP encoding of Count), ``compile`` (ground program / formula -> SDD), ``circuit`` (WMC and MPE
passes), ``theory`` (the immutable :class:`Theory` API), ``render`` (formula -> ProbLog text),
``oracle`` (brute-force enumerator used as the test oracle).
"""

from itl.reasoning.render import formula_to_problog, render_program
from itl.reasoning.theory import Theory, binary_entropy

__all__ = ["Theory", "binary_entropy", "formula_to_problog", "render_program"]
