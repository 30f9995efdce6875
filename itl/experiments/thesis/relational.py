"""The complex-referential-expression experiment (thesis §4.4, its NAACL 2022 paper) in the blocks world.

Chapter 4's protocol with ``relational = 0.5`` (half the instructions carry a PP with its own quantifier,
"the one red cube to the left of every dotted cylinder") and the agents π_sem, π_base and π_head (which
reads the instruction and the answer without their PPs).  ``itl reproduce relational --out DIR`` writes
the runner's artefacts and ``table_relational.csv``: the claim π_sem > π_head on cR and mF1 (p < 0.05)
beside ours.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pandas as pd

from itl.experiments.protocols.resolution import ResolutionConfig, reading_text
from itl.experiments.report import findings as thesis
from itl.experiments.report.io import atomic_write_csv
from itl.experiments.run.executors import Executor
from itl.experiments.run.runner import run_experiment

RELATIONAL = 0.5
AGENTS = ("sem", "base", "head")


def config(base: ResolutionConfig | None = None) -> ResolutionConfig:
    """``base`` (default: the thesis reading's protocol) with relational instructions and the three agents."""
    return dataclasses.replace(base or ResolutionConfig(), relational=RELATIONAL, agents=AGENTS)


def reproduce(out: str | Path, cfg: ResolutionConfig, executor: Executor | None = None, workers: int = 1,
              progress: bool = True) -> pd.DataFrame:
    """Run (or resume) the experiment into ``out``; writes and returns ``table_relational.csv``."""
    results = run_experiment(cfg, out, workers=workers, progress=progress, executor=executor)
    table = thesis.relational_table(results, reading_text(cfg))
    atomic_write_csv(Path(out) / "table_relational.csv", table)
    return table
