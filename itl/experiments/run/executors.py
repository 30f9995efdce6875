"""Executors: how the runs of an experiment are computed (in this process, in local processes, ...).

A :class:`Job` is plain data — (protocol name, config as a dict, run index) — and :func:`execute` is
a pure top-level function of it, so a job can be shipped to another process or machine.  An
:class:`Executor` runs jobs and hands each finished :class:`RunOutput` to ``on_done`` *in the
calling process*: the driver, not the worker, writes files.  A job that raises an ``Exception`` is
returned as a :class:`Failure` (the other jobs still run); ``KeyboardInterrupt`` stops everything.

To add an executor (as :mod:`itl.experiments.run.ray_executor` does), implement ``run(jobs, on_done, on_progress=None) -> list[Failure]``
calling :func:`execute` remotely; results must be the same bytes as :class:`SerialExecutor`'s.
"""

from __future__ import annotations

import multiprocessing
import os
import time
import traceback
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from typing import Any, Protocol

import pandas as pd

from itl.experiments.run.shutdown import exit_with_parent, workers_stopped_on_error


@dataclass(frozen=True)
class Job:
    """One run of one protocol: everything a worker needs, as picklable / JSON-able data."""

    protocol: str
    config: dict[str, Any]
    run: int


@dataclass(frozen=True)
class RunOutput:
    """What a job produces: the run's result rows, its conversation trace and the protocol's extra
    tables (name -> frame, e.g. the dialogue protocol's one row per turn)."""

    frame: pd.DataFrame
    trace: str
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)
    cpu_seconds: float = field(default=0.0, compare=False)  # CPU time of the computing process on this job


@dataclass(frozen=True)
class Failure:
    """A job that raised: the job, the error's one-line message and its formatted traceback."""

    job: Job
    message: str
    details: str = field(default="", repr=False)


OnDone = Callable[[Job, RunOutput], None]
OnProgress = Callable[[int], None]


def execute(job: Job, on_task: Callable[[], None] | None = None) -> RunOutput:
    """Compute one job: the protocol's optional train phase, then its evaluation run."""
    from itl.experiments.protocols.registry import get_protocol

    started = time.process_time()
    proto = get_protocol(job.protocol)
    config = proto.make_config(job.config)
    trained = proto.train(config, job.run, on_task) if proto.train is not None else None
    frame, trace, *extra = proto.run(config, job.run, trained, on_task)
    return RunOutput(frame, trace, dict(extra[0]) if extra else {}, cpu_seconds=time.process_time() - started)


def units(job: Job) -> int:
    """Progress units (agent-tasks, training tasks included) of a job."""
    from itl.experiments.protocols.registry import get_protocol

    proto = get_protocol(job.protocol)
    config = proto.make_config(job.config)
    return proto.units(config) + proto.train_units(config)


class Executor(Protocol):
    """Runs jobs; calls ``on_done(job, output)`` in the caller's process as each one finishes."""

    def run(self, jobs: Sequence[Job], on_done: OnDone, on_progress: OnProgress | None = None) -> list[Failure]:
        ...


def _failure(job: Job, exc: BaseException) -> Failure:
    return Failure(job, f"{type(exc).__name__}: {exc}",
                   "".join(traceback.format_exception(type(exc), exc, exc.__traceback__)))


class SerialExecutor:
    """Jobs one after another in this process; progress is reported per task."""

    def run(self, jobs: Sequence[Job], on_done: OnDone, on_progress: OnProgress | None = None) -> list[Failure]:
        failures = []
        tick = (lambda: on_progress(1)) if on_progress else None
        for job in jobs:
            try:
                output = execute(job, tick)
            except Exception as exc:  # noqa: BLE001 - reported to the caller, other runs continue
                failures.append(_failure(job, exc))
                continue
            on_done(job, output)
        return failures


class LocalProcessExecutor:
    """Jobs in a pool of ``workers`` spawned processes (no forked MuJoCo / GL / torch state);
    progress is reported per finished run.  Each worker exits by itself if the driver dies."""

    def __init__(self, workers: int = 2):
        if workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        self.workers = workers

    def run(self, jobs: Sequence[Job], on_done: OnDone, on_progress: OnProgress | None = None) -> list[Failure]:
        failures: list[Failure] = []
        if not jobs:
            return failures
        ctx = multiprocessing.get_context("spawn")
        with (ProcessPoolExecutor(max_workers=min(self.workers, len(jobs)), mp_context=ctx,
                                  initializer=exit_with_parent, initargs=(os.getpid(),)) as pool,
              workers_stopped_on_error(pool)):  # Ctrl-C / SIGTERM / an error end the workers too
            futures = {pool.submit(execute, job): job for job in jobs}
            for fut in as_completed(futures):
                job = futures[fut]
                try:
                    output = fut.result()
                except Exception as exc:  # noqa: BLE001
                    failures.append(_failure(job, exc))
                    continue
                on_done(job, output)
                if on_progress:
                    on_progress(units(job))
        return failures


