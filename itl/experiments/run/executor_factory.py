"""Choosing an executor by name: ``local`` (this process or local processes) or ``ray``.

Kept apart from :mod:`itl.experiments.run.executors` because the Ray executor builds on that module; Ray
itself is imported only when ``ray`` is asked for, so the default install never needs it.
"""

from __future__ import annotations

from itl.experiments.run.executors import Executor, LocalProcessExecutor, SerialExecutor

EXECUTORS = ("local", "ray")


def make_executor(workers: int = 1, kind: str = "local", address: str | None = None) -> Executor:
    """``local``: serial for one worker, local processes otherwise; ``ray``: Ray tasks on a local
    instance of ``workers`` CPUs, or on the cluster at ``address`` (see :mod:`itl.experiments.run.ray_executor`)."""
    if kind == "ray":
        from itl.experiments.run.ray_executor import RayExecutor

        return RayExecutor(workers, address)
    if kind != "local":
        raise ValueError(f"unknown executor {kind!r}; expected one of {', '.join(EXECUTORS)}")
    return SerialExecutor() if workers <= 1 else LocalProcessExecutor(workers)
