"""Wall and CPU time of a command, for people: what ``itl reproduce`` prints after each chapter.

CPU time is this process's plus that of the processes it started and waited for (the local executor's
workers, which end with each result folder; ProbLog subprocesses).  Ray workers are not children of
the driver: with ``--executor ray`` the CPU figure counts the driver only, and says so.
"""

from __future__ import annotations

import resource
import time
from dataclasses import dataclass, field


def _cpu() -> float:
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def duration(seconds: float) -> str:
    """``1 h 02 min 03 s``, ``4 min 05 s``, ``12 s``."""
    m, s = divmod(round(seconds), 60)
    h, m = divmod(m, 60)
    return f"{h} h {m:02d} min {s:02d} s" if h else f"{m} min {s:02d} s" if m else f"{s} s"


@dataclass
class Clock:
    """Started on creation; :meth:`text` reads both clocks since then."""

    driver_only: bool = False  # the work ran elsewhere (Ray): the CPU figure is the driver's
    wall_start: float = field(default_factory=time.perf_counter)
    cpu_start: float = field(default_factory=_cpu)

    @property
    def wall(self) -> float:
        return time.perf_counter() - self.wall_start

    @property
    def cpu(self) -> float:
        return _cpu() - self.cpu_start

    def text(self) -> str:
        whose = "driver only: the runs' CPU time is in each folder's timing.json" if self.driver_only else \
            "this process and its workers"
        return f"wall time {duration(self.wall)}, CPU time {duration(self.cpu)} ({whose})"
