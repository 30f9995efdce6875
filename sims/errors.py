"""Simulator errors.  ``sims`` imports nothing from ``itl``; :class:`itl.errors.SceneError` subclasses
:class:`SceneError` here, and the ``itl`` CLI prints any :class:`SimError` on one line."""

from __future__ import annotations


class SimError(ValueError):
    """Base class of every error the simulator raises on a bad request."""


class SceneError(SimError):
    """A malformed scene request: unknown domain/mode/variety, object count, missing robot model, no reset."""


class PlacementError(SceneError):
    """No collision-free pose satisfies the request (relation region empty or full)."""


class ManipulationError(SceneError):
    """A pick or place that cannot be done: unknown object, nothing held, already holding, grasp failed."""
