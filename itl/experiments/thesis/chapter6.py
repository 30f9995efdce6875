"""Chapter 6 outputs: the rearrangement protocol under the three prior settings, and the fruit experiment.

``run_rearrangement`` runs one experiment per prior setting into ``OUT/priors_<setting>/`` (each with the
runner's results.csv, stats.csv, curves.png, traces.txt, plus turns.csv) and writes at the top of ``OUT``:
results.csv / turns.csv / stats.csv over all settings (a ``priors`` column), ``table_6_2.csv`` (Table 6.2's
rows with the thesis's p-values beside ours), ``curves_<setting>.png`` and ``differences_<a>-<b>.png``
(Figs 6.2–6.4: curves per setting, and the paired differences of each comparison across the settings),
``traces.txt`` and ``table_6_3.txt`` (a Table 6.3-style conversation: one task as each agent played it).
``run_fruit`` writes the runner's artefacts, turns.csv and ``table_6_4.csv``.
"""

from __future__ import annotations

import shutil
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

import pandas as pd

from itl.experiments.protocols.rearrangement import PRIOR_SETTINGS, RearrangementConfig, turns_from_trace
from itl.experiments.report.findings import METRICS, TABLE_6_2, TABLE_COLUMNS, _row
from itl.experiments.report.io import atomic_write_csv, atomic_write_text
from itl.experiments.report.plots import difference_curves
from itl.experiments.report.statistics import comparison_table
from itl.experiments.run.executors import Executor
from itl.experiments.run.runner import agent_pairs, run_experiment


def write_turns(out: Path) -> pd.DataFrame:
    turns = turns_from_trace((out / "traces.txt").read_text())
    atomic_write_csv(out / "turns.csv", turns)
    return turns


def table_6_3(traces: str, agents: Sequence[str]) -> str:
    """The first task whose conversations differ between the agents, as each agent had it (or task 0)."""
    blocks: dict[tuple[str, int], list[str]] = {}
    agent = task = None
    for line in traces.splitlines():
        if line.startswith("=== run"):
            if not line.startswith("=== run 0 "):
                agent = None
                continue
            agent = line.split("π_")[1].split(" ")[0]
        elif line.startswith("--- task") and agent is not None:
            task = int(line.split()[2])
            blocks[(agent, task)] = [line]
        elif agent is not None and task is not None and line:
            blocks[(agent, task)].append(line)
    tasks = sorted({t for _, t in blocks})
    chosen = next((t for t in tasks if len({tuple(blocks.get((a, t), [])[1:]) for a in agents}) > 1), tasks[0] if tasks else 0)
    out = [f"Table 6.3-style conversation: run 0, task {chosen}", ""]
    for a in agents:
        out += [f"π_{a}", *blocks.get((a, chosen), ["(not run)"]), ""]
    return "\n".join(out)


def table_6_2(by_setting: dict[str, pd.DataFrame], reading: str, pairs: Sequence[tuple[str, str]]) -> pd.DataFrame:
    """Table 6.2's shape: prior setting × comparison × metric (cR, mF1), the thesis's p-value and claim
    where the thesis gives one; settings not run are marked "not run"."""
    findings = {(f.settings, f.comparison, f.metric): f for f in TABLE_6_2}
    rows = []
    for setting in PRIOR_SETTINGS:
        label = f"priors={setting}"
        for a, b in pairs:
            for metric in METRICS:
                finding = findings.get(((label,), f"{a}-{b}", metric))
                rows.append(_row(finding, "6.2", reading, label, metric, f"{a}-{b}", by_setting))
    return pd.DataFrame(rows, columns=TABLE_COLUMNS)


def run_rearrangement(config: RearrangementConfig, settings: Sequence[str], out: str | Path, workers: int = 1,
                      progress: bool = True, executor: Executor | None = None) -> pd.DataFrame:
    out = Path(out)
    by_setting: dict[str, pd.DataFrame] = {}
    results, turns, stats, traces = [], [], [], []
    pairs = agent_pairs(config)
    for setting in settings:
        cfg = replace(config, priors=setting)
        folder = out / f"priors_{setting}"
        res = run_experiment(cfg, folder, workers=workers, progress=progress, executor=executor)
        by_setting[f"priors={setting}"] = res
        results.append(res.assign(priors=setting))
        turns.append(write_turns(folder).assign(priors=setting))
        if pairs:
            stats.append(comparison_table(res, pairs).assign(priors=setting))
        traces.append((folder / "traces.txt").read_text())
        shutil.copyfile(folder / "curves.png", out / f"curves_{setting}.png")
    atomic_write_csv(out / "results.csv", pd.concat(results, ignore_index=True))
    atomic_write_csv(out / "turns.csv", pd.concat(turns, ignore_index=True))
    if stats:
        atomic_write_csv(out / "stats.csv", pd.concat(stats, ignore_index=True))
    reading = f"questions={config.questions}, task-theory={config.task_theory}"
    if config.questions == "eig":  # the decision's readings: θ source and exact or Monte Carlo EIG
        reading += f", theta={config.theta}, eig-samples={config.eig_samples}"
    table = table_6_2(by_setting, reading, pairs)
    table.insert(3, "questions", config.questions)
    atomic_write_csv(out / "table_6_2.csv", table)
    for a, b in pairs:
        difference_curves(by_setting, out / f"differences_{a}-{b}.png", agent_a=a, agent_b=b,
                          title=f"π_{a} − π_{b} per prior setting (questions={config.questions})")
    atomic_write_text(out / "traces.txt", "\n".join(traces))
    atomic_write_text(out / "table_6_3.txt", table_6_3(traces[0], config.agents))
    return table


def run_fruit(config: object, out: str | Path, workers: int = 1, progress: bool = True,
              executor: Executor | None = None) -> pd.DataFrame:
    from itl.experiments.protocols.fruit import table_6_4

    out = Path(out)
    results = run_experiment(config, out, workers=workers, progress=progress, executor=executor)
    write_turns(out)
    table = table_6_4(results, config.questions)
    atomic_write_csv(out / "table_6_4.csv", table)
    return table


def reproduce(out: str | Path, rearrangement: RearrangementConfig, fruit: object, executor: Executor | None = None,
              workers: int = 1, progress: bool = True) -> dict[str, pd.DataFrame]:
    """Chapter 6 at the protocols' defaults: Table 6.2 (all three prior settings) into ``out/rearrangement``
    and Table 6.4 into ``out/fruit``; what ``itl reproduce chapter-6 --out DIR`` runs."""
    out = Path(out)
    table_6_2 = run_rearrangement(rearrangement, PRIOR_SETTINGS, out / "rearrangement", workers=workers,
                                  progress=progress, executor=executor)
    table_6_4 = run_fruit(fruit, out / "fruit", workers=workers, progress=progress, executor=executor)
    return {"table_6_2": table_6_2, "table_6_4": table_6_4}
