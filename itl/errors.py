"""Exceptions users see.  Each names what went wrong and where; the CLI prints them on one line."""

from __future__ import annotations

from itl_sims.errors import ManipulationError as SimManipulationError
from itl_sims.errors import SceneError as SimSceneError
from itl_sims.errors import SimError

__all__ = ["ArityError", "InconsistentEvidence", "ItlError", "MotionError", "ParseError", "SceneDescriptionError",
           "SimError"]


class ItlError(Exception):
    """Base class of every error the library raises on bad input."""


class ParseError(ItlError, ValueError):
    """Malformed text (LF notation, English, ProbLog); ``column`` is 1-based, ``line`` too when set."""

    def __init__(self, message: str, text: str = "", column: int | None = None, line: int | None = None):
        self.text, self.column, self.line, self.reason = text, column, line, message
        where = ""
        if line is not None:
            where += f"line {line}, "
        if column is not None:
            where += f"column {column}: "
        super().__init__(f"{where}{message}")


class ArityError(ItlError, ValueError):
    """A predicate used with two different numbers of arguments."""


class UnknownVtreeOrder(ItlError, ValueError):
    """A variable order name the compiler does not know (see ``itl.reasoning.vtree.VTREE_ORDERS``)."""


class SceneDescriptionError(ItlError, SimSceneError):
    """A malformed or empty scene description: its objects, labels, relations or referent ids, given in code
    or read from a scene file (also a :class:`itl_sims.errors.SceneError`, so one ``except`` catches the
    simulator's and the library's scene errors alike)."""


class MotionError(ItlError, SimManipulationError):
    """A pick, place or undo that the world cannot do in its current state: already holding, nothing held,
    an unknown object or relation, nothing to undo (also a :class:`itl_sims.errors.ManipulationError`, hence
    a simulator ``SceneError``, as the same request sent to the simulator would raise)."""


class InconsistentEvidence(ItlError):
    """The theory has no model after adding ``culprit``; the state is left as it was."""

    def __init__(self, message: str, culprit: object = None):
        self.culprit = culprit
        super().__init__(message)
