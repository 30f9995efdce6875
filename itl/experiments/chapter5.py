"""Chapter 5 reproduced: the dialogue protocol at the thesis's parameters (DESIGN §10–§11), one folder.

``itl reproduce chapter-5 --out DIR`` is ``itl experiment dialogue --out DIR`` at its defaults (train θ by
SARSA for the four agents on V_train, 300 tasks each, then evaluate 5 runs × 60 tasks on all 13 symbols),
so that docs/results/chapter5 is written by the same one command as the other chapters.  A rerun into the
same folder resumes: finished runs are kept.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from itl.experiments.dialogue import DialogueConfig
from itl.experiments.executors import Executor
from itl.experiments.runner import run_experiment


def config(runs: int = 5, tasks: int = 60, seed: int = 0, scenes: str = "sim", train_tasks: int = 300
           ) -> DialogueConfig:
    """The protocol's defaults (what ``itl experiment dialogue`` runs without options)."""
    return DialogueConfig(runs=runs, tasks=tasks, seed=seed, scenes=scenes, train_tasks=train_tasks)


def reproduce(out: str | Path, cfg: DialogueConfig, executor: Executor | None = None, workers: int = 1,
              progress: bool = True) -> pd.DataFrame:
    """Run (or resume) the protocol into ``out``; returns Table 5.1 (``out/stats.csv``)."""
    run_experiment(cfg, out, workers=workers, progress=progress, executor=executor)
    return pd.read_csv(Path(out) / "stats.csv", keep_default_na=False)
