"""Belief state and online prototype grounding (docs/method.md, Update: the thesis's Algorithm 1).

``Belief`` holds b = (O, X, V, S, Δ, w_b, w_g); ``update`` / ``hypothetical`` run Update(b, φ);
``program`` shows the belief as ProbLog text; ``save`` / ``Belief.load`` persist the lifelong memory.
"""

from itl.belief.config import DEFAULT_TAU, BeliefConfig
from itl.belief.persistence import MemoryFileError
from itl.belief.state import Belief

__all__ = ["Belief", "BeliefConfig", "DEFAULT_TAU", "MemoryFileError"]
