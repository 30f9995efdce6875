"""WMC on a compiled circuit, with all literal marginals in one pass.

Marginals: one ``WmcManager.propagate()`` computes WMC and every literal's derivative (an
upward/downward pass); ``literal_pr`` then reads P(x | Δ) for every variable.  The SDD library
smooths over manager variables that the root does not mention (their w(x)+w(¬x) multiplies in),
which is what a belief needs: an atom Δ says nothing about keeps its prior.

MPE (the library has no max-product pass) is :mod:`itl.reasoning.maxproduct`.
"""

from __future__ import annotations

import math
from array import array
from functools import cached_property

from pysdd.sdd import SddNode, WmcManager


class LogWeights(tuple):
    """(log w(x), log w(¬x)) per variable (index 0 unused) as one value, with the array a WMC manager
    loads built once: a decision weights every hypothetical circuit with the same base weights, and
    packing them anew for each circuit cost as much as the pass itself."""

    def __new__(cls, pos: list[float], neg: list[float]) -> LogWeights:
        return super().__new__(cls, (pos, neg))

    @cached_property
    def all_finite(self) -> bool:
        """Whether every literal has a non-zero weight: then a circuit that is not false has WMC > 0."""
        inf = -math.inf
        pos, neg = self
        return inf not in pos and inf not in neg

    @cached_property
    def packed(self) -> array:
        """The layout ``set_literal_weights_from_array`` expects: literals -n..-1, then 1..n."""
        pos, neg = self
        return array("d", neg[:0:-1] + pos[1:])


class Wmc:
    """A WMC manager for one root, loaded with log weights; ``log_z`` = log WMC(root)."""

    __slots__ = ("manager", "log_z", "n")

    def __init__(self, root: SddNode, lw: LogWeights):
        self.manager = WmcManager(root, log_mode=True)
        self.n = len(lw[0]) - 1
        self.load(lw)

    def __del__(self) -> None:
        # Free the C WMC manager now, while its SDD manager is certainly alive: in a cyclic garbage
        # collection Cython's tp_clear may drop WmcManager.node (and with it the last reference to
        # the SddManager) before WmcManager's own dealloc, whose wmc_manager_free then touches freed
        # memory.  Finalizers run before any tp_clear (PEP 442), so releasing here is always safe.
        self.manager = None

    def load(self, lw: LogWeights) -> float:
        self.manager.set_literal_weights_from_array(lw.packed)
        self.log_z = self.manager.propagate()
        return self.log_z

    def marginal(self, var: int) -> float:
        """P(var | root) after :meth:`load`; ``var`` may be a negative literal (P(¬x | root), read as its own
        derivative, not as 1 − P(x), whose rounding leaves 2.2e-16 where the answer is 0)."""
        return math.exp(self.manager.literal_pr(var))
