"""Keeping ProbLog's engine usable after a call fails.

ProbLog's stack-based engine keeps its evaluation stack between calls.  A call that stops with an
exception (``UnknownClause`` for a closed-world relation without facts, an instantiation error in a
builtin) leaves its records on that stack, and the *next* call on the same engine prints a stack dump
to stdout and stops with ``InvalidEngineState`` — about an unrelated predicate.  Every call of ours
on a long-lived engine therefore goes through :func:`engine_call`: ProbLog's debug output is kept
away from the user, the stack is cleared after a failure, and ``InvalidEngineState`` (should it still
happen) becomes one line.
"""

from __future__ import annotations

import io
from collections.abc import Iterator
from contextlib import contextmanager, redirect_stdout
from typing import Any

from itl.errors import ItlError


class EngineStateError(ItlError, RuntimeError):
    """ProbLog's engine ended in an inconsistent state (reported in one line, never as its stack dump)."""


def reset_engine(engine: Any) -> None:
    """Clear what a failed call left on the engine's stack, so that the next call starts clean."""
    if hasattr(engine, "pointer"):
        engine.pointer = 0
    if hasattr(engine, "cycle_root"):
        engine.cycle_root = None
    if hasattr(engine, "ignoring"):
        engine.ignoring = set()
    if hasattr(engine, "shrink_stack"):
        engine.shrink_stack()


@contextmanager
def engine_call(engine: Any, what: str = "ProbLog") -> Iterator[None]:
    """Run a ProbLog engine call with its stdout swallowed; on failure reset the engine and re-raise
    (``InvalidEngineState`` as :class:`EngineStateError` naming ``what``)."""
    from problog.engine_stack import InvalidEngineState

    try:
        with redirect_stdout(io.StringIO()):
            yield
    except InvalidEngineState as exc:
        reset_engine(engine)
        raise EngineStateError(f"{what}: ProbLog's engine stopped in an inconsistent state ({exc})") from None
    except BaseException:
        reset_engine(engine)
        raise


__all__ = ["EngineStateError", "engine_call", "reset_engine"]
