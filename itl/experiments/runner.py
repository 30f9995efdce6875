"""Running an experiment to disk: parallel runs, incremental results, resume, summary files.

Layout of ``out``: ``config.json``; ``runs/run_NNN.csv`` and ``runs/run_NNN.txt`` (written atomically
when a run finishes, so an interrupted experiment resumes from its finished runs); then the merged
``results.csv``, ``stats.csv`` (paired t-tests), ``curves.png`` and ``traces.txt``; ``timing.json`` holds the
wall time of the last invocation (kept out of the CSV, which depends on the seed alone).
"""

from __future__ import annotations

import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import replace
from itertools import combinations
from pathlib import Path

import pandas as pd
from tqdm.auto import tqdm

from itl.errors import ItlError
from itl.experiments.io import atomic_write_csv, atomic_write_json, atomic_write_text
from itl.experiments.plots import difference_curves, learning_curves
from itl.experiments.resolution import RESULT_COLUMNS, ResolutionConfig, run_once
from itl.experiments.resume import check_config, run_finished
from itl.experiments.scenes import world_factory
from itl.experiments.shutdown import workers_stopped_on_error
from itl.experiments.statistics import comparison_table, final_paired_test, paired_test

SWEEPS: dict[str, tuple[str, list]] = {
    "tasks-per-scene": ("tasks_per_scene", [1, 2, 3]),
    "objects": ("objects", [(4, 6), (6, 8), (8, 10)]),
    "quantifier-prob": ("quantifier_prob", [0.5, 0.7, 0.9]),
}


def _run_paths(out: Path, run: int) -> tuple[Path, Path]:
    return out / "runs" / f"run_{run:03d}.csv", out / "runs" / f"run_{run:03d}.txt"


def _one(config: ResolutionConfig, run: int, out: Path) -> int:
    frame, trace = run_once(config, run)
    csv, txt = _run_paths(out, run)
    atomic_write_text(txt, trace + "\n")
    atomic_write_csv(csv, frame)  # last: its presence marks the run as finished
    return run


def run_experiment(config: ResolutionConfig, out: str | Path, workers: int = 1, progress: bool = True) -> pd.DataFrame:
    """Run (or resume) every run of ``config`` into ``out``; returns the merged results."""
    out = Path(out)
    world_factory(config.scenes, config.featurizer, config.featurizer_dir)  # bad featurizer: fail before writing
    out.mkdir(parents=True, exist_ok=True)
    trusted = check_config(out, config, atomic_write_json)
    rows = config.tasks * len(config.agents)
    todo = [r for r in range(config.runs) if not (trusted and run_finished(*_run_paths(out, r), r, rows, RESULT_COLUMNS))]
    started = time.perf_counter()
    per_run = config.tasks * len(config.agents)
    bar = tqdm(total=config.runs * per_run, initial=(config.runs - len(todo)) * per_run, unit="task",
               desc=f"resolution → {out.name}", disable=not progress)
    try:
        if workers <= 1:
            for run in todo:
                frame, trace = run_once(config, run, on_task=lambda: bar.update(1))
                csv, txt = _run_paths(out, run)
                atomic_write_text(txt, trace + "\n")
                atomic_write_csv(csv, frame)
        elif todo:
            ctx = multiprocessing.get_context("spawn")  # no forked MuJoCo / GL / torch state
            with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool, workers_stopped_on_error(pool):
                futures = [pool.submit(_one, config, run, out) for run in todo]
                for fut in as_completed(futures):
                    fut.result()
                    bar.update(per_run)
    finally:
        bar.close()
    if todo:  # wall-clock figures stay out of results.csv, which must be identical for a seed
        seconds = time.perf_counter() - started
        updates = len(todo) * per_run
        atomic_write_json(out / "timing.json", {"runs_done": len(todo), "workers": workers, "seconds": seconds,
                                                "belief_updates": updates, "updates_per_second": updates / seconds})
    return summarise(out, config)


def summarise(out: Path, config: ResolutionConfig) -> pd.DataFrame:
    """Merge finished runs and write results.csv, stats.csv, curves.png, traces.txt."""
    frames, traces = [], []
    for run in range(config.runs):
        csv, txt = _run_paths(out, run)
        frames.append(pd.read_csv(csv, keep_default_na=False))
        traces.append(txt.read_text())
    results = pd.concat(frames, ignore_index=True)[RESULT_COLUMNS]
    results = results.sort_values(["run", "agent", "task"], kind="stable").reset_index(drop=True)
    atomic_write_csv(out / "results.csv", results)
    pairs = list(combinations(config.agents, 2))
    if pairs:
        atomic_write_csv(out / "stats.csv", comparison_table(results, pairs))
    learning_curves(results, out / "curves.png",
                    title=f"reference resolution: {config.runs} runs × {config.tasks} tasks")
    atomic_write_text(out / "traces.txt", "\n".join(traces))
    return results


def sweep_settings(name: str) -> tuple[str, list]:
    if name not in SWEEPS:
        raise ItlError(f"unknown sweep {name!r}; expected one of {', '.join(SWEEPS)}")
    return SWEEPS[name]


def _label(field_name: str, value: object) -> str:
    if isinstance(value, tuple):
        return f"{field_name}={value[0]}-{value[1]}"
    return f"{field_name}={value}"


def run_sweep(config: ResolutionConfig, name: str, out: str | Path, workers: int = 1,
              progress: bool = True) -> pd.DataFrame:
    """Sensitivity analysis: the experiment at each setting, difference curves and a p-value table.

    ``p_value``/``mean_difference`` test the whole curves (pairs = run × task index, as the thesis);
    ``p_value_final``/``final_difference`` only the last task's values, paired by run.
    """
    field_name, values = sweep_settings(name)
    out = Path(out)
    by_setting: dict[str, pd.DataFrame] = {}
    rows = []
    for value in values:
        label = _label(field_name, value)
        results = run_experiment(replace(config, **{field_name: value}), out / label.replace("=", "_"),
                                 workers=workers, progress=progress)
        by_setting[label] = results
        for metric in ("cum_reward", "mean_f1"):
            p, diff = paired_test(results, "sem", "base", metric)
            p_final, gap = final_paired_test(results, "sem", "base", metric)
            rows.append({"sweep": name, "setting": label, "metric": metric, "p_value": p,
                         "mean_difference": diff, "final_difference": gap, "p_value_final": p_final})
    table = pd.DataFrame(rows)
    atomic_write_csv(out / "sweep.csv", table)
    difference_curves(by_setting, out / "differences.png", title=f"π_sem − π_base, sweep over {name}")
    return table
