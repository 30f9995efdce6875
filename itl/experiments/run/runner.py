"""Running an experiment to disk: any registered protocol, parallel runs, incremental results, resume.

Layout of ``out``: ``config.json``; ``runs/run_NNN.csv`` and ``runs/run_NNN.txt`` (written atomically
by the driver when a run finishes, so an interrupted experiment resumes from its finished runs) and
``runs/run_NNN.sha256``, their checksums: on resume a run whose files were changed since is redone, with a
warning naming the file, so an edited value never reaches the merged results); then
the merged ``results.csv``, ``stats.csv`` (paired t-tests over every pair of agents, beside the
protocol's readings), ``curves.png`` and
``traces.txt``; ``timing.json`` holds the wall time of the last invocation and the CPU time its runs took
(kept out of the CSV, which depends on the seed alone).  Runs are computed by an :mod:`~itl.experiments.run.executors` executor.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Sequence
from itertools import combinations
from pathlib import Path
from typing import Any

import pandas as pd

from itl.errors import ItlError
from itl.experiments.protocols.registry import Protocol, protocol_of
from itl.experiments.report.io import atomic_write_csv, atomic_write_json, atomic_write_text
from itl.experiments.report.plots import learning_curves
from itl.experiments.report.statistics import comparison_table
from itl.experiments.run.executor_factory import make_executor
from itl.experiments.run.executors import Executor, Job, RunOutput
from itl.experiments.run.resume import changed_file, check_config, run_finished, write_checksums
from itl.inputs import check_counts
from itl.progress import progress_bar


def _run_paths(out: Path, run: int) -> tuple[Path, Path]:
    return out / "runs" / f"run_{run:03d}.csv", out / "runs" / f"run_{run:03d}.txt"


def _table_path(out: Path, run: int, name: str) -> Path:
    return out / "runs" / f"run_{run:03d}.{name}.csv"


def _checksum_path(out: Path, run: int) -> Path:
    return out / "runs" / f"run_{run:03d}.sha256"


def write_run(out: Path, run: int, output: RunOutput) -> None:
    """The run's extra tables and trace, then its CSV (its presence marks the run as finished), then the
    checksums of all three."""
    csv, txt = _run_paths(out, run)
    tables = [_table_path(out, run, name) for name in output.tables]
    for path, frame in zip(tables, output.tables.values(), strict=True):
        atomic_write_csv(path, frame)
    atomic_write_text(txt, output.trace + "\n")
    atomic_write_csv(csv, output.frame)
    write_checksums([*tables, txt, csv], _checksum_path(out, run), atomic_write_text)


def _unchanged(out: Path, run: int) -> bool:
    """Whether run ``run``'s files still match their checksums (see :mod:`itl.experiments.run.resume`)."""
    changed = changed_file(_checksum_path(out, run))
    if changed is None:
        return True
    print(f"itl experiment: warning: {changed} differs from its checksum in {_checksum_path(out, run).name}; "
          f"redoing run {run}", file=sys.stderr)
    return False


def run_experiment(config: Any, out: str | Path, workers: int = 1, progress: bool = True,
                   executor: Executor | None = None, pairs: Sequence[tuple[str, str]] | None = None) -> pd.DataFrame:
    """Run (or resume) every run of ``config`` (any registered protocol's config) into ``out``; returns
    the merged results.  ``executor`` defaults to serial for one worker, local processes otherwise;
    ``pairs`` are the agent comparisons of stats.csv (default: every pair)."""
    proto = protocol_of(config)
    check_counts(config)  # --runs 1e8: one line, before any job is built or any file written
    agent_pairs(config, pairs)  # bad comparison: fail before running
    out = Path(out)
    if proto.preflight is not None:
        proto.preflight(config)
    out.mkdir(parents=True, exist_ok=True)
    trusted = check_config(out, config, atomic_write_json)  # a damaged config.json: every run is redone
    rows = proto.units(config)  # one result row per agent × task
    todo = [r for r in range(config.runs)
            if not (trusted and run_finished(*_run_paths(out, r), r, rows, list(proto.columns))
                    and all(_table_path(out, r, name).is_file() for name in proto.tables) and _unchanged(out, r))]
    executor = executor if executor is not None else make_executor(workers)
    started = time.perf_counter()
    per_run = rows + proto.train_units(config)  # the bar counts training tasks too
    bar = progress_bar(total=config.runs * per_run, initial=(config.runs - len(todo)) * per_run, unit="task",
                       desc=f"{proto.name} → {out.name}", disable=not progress)
    jobs = [Job(proto.name, config.to_dict(), run) for run in todo]
    cpu = [0.0]

    def done(job: Job, output: RunOutput) -> None:
        write_run(out, job.run, output)
        cpu[0] += output.cpu_seconds

    try:
        failures = executor.run(jobs, done, bar.update)
    finally:
        bar.close()
    if failures:
        first = failures[0]
        raise ItlError(f"{len(failures)} of {len(jobs)} runs failed (finished runs are kept; rerun to resume); "
                       f"run {first.job.run}: {first.message}")
    if todo:  # wall-clock figures stay out of results.csv, which must be identical for a seed
        seconds = time.perf_counter() - started
        updates = len(todo) * per_run
        atomic_write_json(out / "timing.json", {"runs_done": len(todo), "workers": getattr(executor, "workers", 1),
                                                "seconds": seconds,
                                                "cpu_seconds": cpu[0], "belief_updates": updates,
                                                "updates_per_second": updates / seconds})
    return summarise(out, config, pairs)


def agent_pairs(config: Any, pairs: Sequence[tuple[str, str]] | None = None) -> list[tuple[str, str]]:
    """The comparisons to test: ``pairs`` (checked against the config's agents) or every pair of agents."""
    if pairs is None:
        return list(combinations(config.agents, 2))
    missing = sorted({a for p in pairs for a in p} - set(config.agents))
    if missing:
        raise ItlError(f"comparison names agents that do not run: {', '.join(missing)}")
    return [tuple(p) for p in pairs]  # type: ignore[misc]


def with_reading(table: pd.DataFrame, proto: Protocol, config: Any) -> pd.DataFrame:
    """``table`` with the protocol's readings (e.g. a_referent, task_theory) as leading constant columns."""
    table = table.copy()
    for i, (name, value) in enumerate(proto.reading(config).items()):
        table.insert(i, name, value)
    return table


def summarise(out: Path, config: Any, pairs: Sequence[tuple[str, str]] | None = None) -> pd.DataFrame:
    """Merge finished runs and write results.csv, stats.csv, curves.png, traces.txt."""
    proto = protocol_of(config)
    frames, traces = [], []
    for run in range(config.runs):
        csv, txt = _run_paths(out, run)
        frames.append(pd.read_csv(csv, keep_default_na=False))
        traces.append(txt.read_text())
    results = pd.concat(frames, ignore_index=True)[list(proto.columns)]
    results = results.sort_values(["run", "agent", "task"], kind="stable").reset_index(drop=True)
    atomic_write_csv(out / "results.csv", results)
    comparisons = agent_pairs(config, pairs)
    if comparisons:
        atomic_write_csv(out / "stats.csv", with_reading(comparison_table(results, comparisons), proto, config))
    learning_curves(results, out / "curves.png", title=proto.title(config))
    atomic_write_text(out / "traces.txt", "\n".join(traces))
    for name in proto.tables:
        parts = [pd.read_csv(_table_path(out, run, name), keep_default_na=False) for run in range(config.runs)]
        atomic_write_csv(out / f"{name}.csv", pd.concat(parts, ignore_index=True))
    if proto.report is not None:
        proto.report(out, config, results)
    return results
