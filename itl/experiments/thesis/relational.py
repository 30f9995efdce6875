"""The complex-referential-expression experiment (thesis §4.4, its NAACL 2022 paper) in the blocks world.

Chapter 4's protocol with ``relational = 0.5`` (half the instructions carry a PP with its own quantifier,
"the one red cube to the left of every dotted cylinder") and the agents π_sem, π_base and π_head (which
reads the instruction and the answer without their PPs).  ``itl reproduce relational --out DIR`` writes
the runner's artefacts and ``table_relational.csv``: the claim π_sem > π_head on cR and mF1 (p < 0.05)
beside ours.

Beyond the thesis, the same protocol runs at 14-16 objects (:data:`EXTENSION`, into
``beyond_thesis/objects_14-16``); its rows in ``table_relational.csv`` compare π_sem with π_head and with
π_base there, labelled as beyond the thesis, with no thesis value.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from itl.experiments.protocols.resolution import ResolutionConfig, reading_text
from itl.experiments.report import findings as thesis
from itl.experiments.report.io import atomic_write_csv
from itl.experiments.run.executors import Executor
from itl.experiments.run.runner import run_experiment

RELATIONAL = 0.5
AGENTS = ("sem", "base", "head")
EXTENSION: tuple[tuple[int, int], ...] = ((14, 16),)  # object ranges beyond the thesis's scenes
EXTENSION_FINDING = thesis.BEYOND_THESIS


def config(base: ResolutionConfig | None = None) -> ResolutionConfig:
    """``base`` (default: the thesis reading's protocol) with relational instructions and the three agents."""
    return dataclasses.replace(base or ResolutionConfig(), relational=RELATIONAL, agents=AGENTS)


def extension_folder(out: str | Path, objects: tuple[int, int]) -> Path:
    return Path(out) / "beyond_thesis" / f"objects_{objects[0]}-{objects[1]}"


def reproduce(out: str | Path, cfg: ResolutionConfig, executor: Executor | None = None, workers: int = 1,
              progress: bool = True, extension: Sequence[tuple[int, int]] = EXTENSION) -> pd.DataFrame:
    """Run (or resume) the experiment into ``out``, then at each of ``extension``'s object ranges; writes
    and returns ``table_relational.csv``."""
    results = run_experiment(cfg, out, workers=workers, progress=progress, executor=executor)
    more = {objects: run_experiment(dataclasses.replace(cfg, objects=tuple(objects)), extension_folder(out, objects),
                                    workers=workers, progress=progress, executor=executor) for objects in extension}
    return _table(out, cfg, results, more)


def _table(out: str | Path, cfg: ResolutionConfig, results: pd.DataFrame,
           more: dict[tuple[int, int], pd.DataFrame | None]) -> pd.DataFrame:
    reading = reading_text(cfg)
    blocks = [thesis.relational_table(results, reading)]
    for objects, res in more.items():
        label = f"objects={objects[0]}-{objects[1]}"
        blocks += [thesis.beyond_thesis_rows({label: res}, reading, "4.4-relational", comparison)
                   for comparison in ("sem-head", "sem-base")]
    table = pd.concat(blocks, ignore_index=True)
    atomic_write_csv(Path(out) / "table_relational.csv", table)
    return table


def assemble(out: str | Path, cfg: ResolutionConfig, extension: Sequence[tuple[int, int]] = EXTENSION
             ) -> pd.DataFrame:
    """Rewrite ``table_relational.csv`` from the folder's results.csv files, running nothing."""
    def load(folder: Path) -> pd.DataFrame | None:
        path = folder / "results.csv"
        return pd.read_csv(path, keep_default_na=False) if path.is_file() else None

    results = load(Path(out))
    if results is None:
        raise FileNotFoundError(f"no results.csv in {out}")
    return _table(out, cfg, results, {objects: load(extension_folder(out, objects)) for objects in extension})
