"""Chapter 5 reproduced: the dialogue protocol at the thesis's parameters.

``itl reproduce chapter-5 --out DIR`` runs ``itl experiment dialogue`` at its defaults twice:
``DIR/theta_train`` — the protocol as docs/method.md (Dialogue) states it (θ learned by SARSA for each agent on V_train,
300 tasks per run, then 5 runs × 60 evaluation tasks on all 13 symbols) — and ``DIR/theta_thesis`` — the
same evaluation with the thesis's learned values θ_sem = [0.2, 1.5], θ_base = [0.2, 1.0] (mixed agents by
their decision analysis), which separates what the policy does from what our training learns.  The top
level gets ``table_5_1.csv``: both readings' Table 5.1 rows, with a ``theta`` column.  A rerun into the
same folder resumes: finished runs are kept.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pandas as pd

from itl.experiments.protocols.dialogue import DialogueConfig
from itl.experiments.report.io import atomic_write_csv
from itl.experiments.run.executors import Executor
from itl.experiments.run.runner import run_experiment

THETA_READINGS = ("train", "thesis")


def config(runs: int = 5, tasks: int = 60, seed: int = 0, scenes: str = "sim", train_tasks: int = 300
           ) -> DialogueConfig:
    """The protocol's defaults (what ``itl experiment dialogue`` runs without options)."""
    return DialogueConfig(runs=runs, tasks=tasks, seed=seed, scenes=scenes, train_tasks=train_tasks)


def reproduce(out: str | Path, cfg: DialogueConfig, executor: Executor | None = None, workers: int = 1,
              progress: bool = True) -> pd.DataFrame:
    """Run (or resume) both θ readings into ``out/theta_<reading>``; writes and returns ``table_5_1.csv``."""
    out = Path(out)
    tables = []
    for theta in THETA_READINGS:
        folder = out / f"theta_{theta}"
        run_experiment(dataclasses.replace(cfg, theta=theta), folder, workers=workers, progress=progress,
                       executor=executor)
        stats = pd.read_csv(folder / "stats.csv", keep_default_na=False)
        tables.append(stats.assign(theta=theta))
    table = pd.concat(tables, ignore_index=True)
    atomic_write_csv(out / "table_5_1.csv", table)
    return table
