"""The learner's physical actions during rearrangement (docs/method.md, Protocols): not utterances, but the teacher
monitors them.  ``Finished`` ("I have finished the task.") is the language layer's message."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Pick:
    """Pick up ``object``."""

    object: str


@dataclass(frozen=True)
class Place:
    """Put the held object down in ``relation`` (left, right, front, behind) to ``landmark``."""

    relation: str
    landmark: str


Motion = Pick | Place
"""A motion of the learner's arm: a pick or a place (not a dialogue action, which is ``itl.dialogue.Action``)."""
