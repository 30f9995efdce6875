"""A test-only protocol: reference resolution whose runs fail on demand, on any worker.

Importable (not a test module) so that remote workers can unpickle its functions.  Failures are
driven by files in ``marker_dir``, which every worker of this machine sees:

- a run in ``fail_once`` fails on its first attempt only (a flaky worker): a retry succeeds;
- a run in ``fail_while`` fails as long as ``marker_dir/broken_<run>`` exists (a persistent fault
  that the user can fix, after which a rerun resumes with the same config).

Each attempt appends a line to ``marker_dir/attempts_<run>``.  Results equal the resolution
protocol's for the same settings.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from itl.experiments.protocols import resolution
from itl.experiments.protocols.registry import Protocol, register
from itl.experiments.protocols.resolution import ResolutionConfig

NAME = "faulty-resolution"


@dataclass(frozen=True)
class FaultyConfig(ResolutionConfig):
    fail_once: tuple[int, ...] = ()
    fail_while: tuple[int, ...] = ()
    marker_dir: str = ""

    def to_dict(self) -> dict:
        return {**super().to_dict(), "fail_once": list(self.fail_once), "fail_while": list(self.fail_while)}

    @classmethod
    def from_dict(cls, d: dict) -> FaultyConfig:
        d = {**d, "fail_once": tuple(d.get("fail_once", ())), "fail_while": tuple(d.get("fail_while", ()))}
        return super().from_dict(d)  # type: ignore[return-value]

    def resolution(self) -> ResolutionConfig:
        d = self.to_dict()
        for key in ("fail_once", "fail_while", "marker_dir"):
            d.pop(key)
        return ResolutionConfig.from_dict(d)


def _run(config: FaultyConfig, run: int, trained: object,
         on_task: Callable[[], None] | None) -> tuple[pd.DataFrame, str]:
    marker = Path(config.marker_dir)
    fd = os.open(marker / f"attempts_{run}", os.O_WRONLY | os.O_CREAT | os.O_APPEND)
    os.write(fd, f"{os.getpid()}\n".encode())
    os.close(fd)
    if run in config.fail_once:
        try:
            (marker / f"failed_once_{run}").touch(exist_ok=False)
        except FileExistsError:
            pass
        else:
            raise RuntimeError(f"injected flaky failure in run {run}")
    if run in config.fail_while and (marker / f"broken_{run}").exists():
        raise RuntimeError(f"injected failure in run {run}")
    return resolution.run_once(config.resolution(), run, on_task=on_task)


PROTOCOL = register(Protocol(
    name=NAME,
    config=FaultyConfig,
    columns=resolution.PROTOCOL.columns,
    run=_run,
    units=resolution.PROTOCOL.units,
    reading=resolution.PROTOCOL.reading,
))
