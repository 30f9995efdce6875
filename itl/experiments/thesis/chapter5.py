"""Chapter 5 reproduced: the dialogue protocol under a plan of readings, each with two sources of θ.

``itl reproduce chapter-5 --out DIR`` runs ``itl experiment dialogue`` under each reading of ``READINGS``
(docs/method.md, Readings): ``code`` (what the authors' code does), ``thesis-text`` (what the thesis's text
defines), and ``code`` with each option set alone to another value.  Each reading runs twice:
``DIR/<reading>/theta_train`` (θ learned by SARSA for each agent on V_train, then 5 runs × 60 evaluation
tasks on all 13 symbols) and ``DIR/<reading>/theta_thesis`` (the same evaluation with the thesis's learned
values, which separates what the policy does from what our training learns; the trainer plays no part
there, so the trainer flips run only with θ=train).  ``code+f1=final`` is not run: its rows are the
``code`` runs' rows rescored (:mod:`itl.experiments.thesis.rescoring`).  The top level gets
``table_5_1.csv`` (every reading's Table 5.1 rows, with ``reading`` and ``theta`` columns) and
``plan.json``.  A rerun into the same folder resumes: finished runs are kept.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from itl.experiments.protocols.base import reading_text
from itl.experiments.protocols.dialogue import DialogueConfig, table_5_1
from itl.experiments.report.findings import TABLE_5_1, findings_table
from itl.experiments.report.io import atomic_write_csv, atomic_write_json
from itl.experiments.run.executors import Executor
from itl.experiments.thesis.chapter4 import Reading, run_one
from itl.experiments.thesis.rescoring import rescore_final

THETA_READINGS = ("train", "thesis")
CODE = Reading("code", {"f1": "first", "trainer": "code", "entropy_scope": "task", "new_symbol_label": "half",
                        "questions": "code", "entropy": "marginals", "act_value": "referent"})
THESIS_TEXT = Reading("thesis-text", {"f1": "first", "trainer": "algorithm2", "entropy_scope": "all",
                                      "new_symbol_label": "prior", "questions": "subsets", "entropy": "weights",
                                      "act_value": "model"})
OTHER_VALUES: dict[str, tuple[str, ...]] = {  # each option's values other than the code's
    "f1": ("final", "mean"), "trainer": ("plain", "algorithm2"), "entropy_scope": ("all",),
    "new_symbol_label": ("prior",), "questions": ("subsets",), "entropy": ("weights",), "act_value": ("model",),
    "featurizer": ("learned",)}
# θ sources an option runs under (default: both); perception through the learned encoder is run under the
# thesis's θ only (the trained θ's SARSA would add 20 min of 2 cores)
THETA_ONLY = {"trainer": ("train",), "featurizer": ("thesis",)}
RESCORED = {("f1", "final")}  # flips computed from the code reading's runs, not run


def flips(start: Reading, values: dict[str, tuple[str, ...]]) -> tuple[Reading, ...]:
    """``start`` with each option set alone to each of its other values: ``code+questions=subsets``."""
    return tuple(Reading(f"{start.name}+{k.replace('_', '-')}={v}", {**start.options, k: v})
                 for k, vs in values.items() for v in vs)


READINGS: tuple[Reading, ...] = (CODE, THESIS_TEXT) + flips(CODE, OTHER_VALUES)
# what `itl reproduce chapter-5` runs unless --readings says otherwise: reading -> its θ sources.  θ=train
# (SARSA on 300 tasks per agent and run, then the evaluation) costs about 20 min of 2 cores under the code
# reading, θ=thesis about 5, so the whole plan (--readings all, about 6 h) is trimmed to the code reading under both,
# the thesis-text reading under the thesis's θ and the free rescoring; `--readings thesis-text` runs that
# reading with trained θ too (SARSA's 300 tasks per agent take about 1.5 h of 2 cores), its results committed
DEFAULT_PLAN: dict[str, tuple[str, ...]] = {"code": THETA_READINGS, "code+f1=final": THETA_READINGS,
                                            "thesis-text": ("thesis",)}
# folder -> at most this many runs, in every plan: the thesis-text reading under the thesis's θ takes about
# 20 min of CPU per run (every agent asks about 22 questions per task), so it keeps 2 runs; its trained θ
# has the protocol's 5 (its agents ask none)
DEFAULT_RUNS: dict[str, int] = {"thesis-text/theta_thesis": 2}


@dataclass(frozen=True)
class PlannedRun:
    """One folder of the plan: a reading under one θ source; ``rescored_from`` names the folder whose rows
    it rescores instead of running."""

    folder: str
    reading: Reading
    theta: str
    rescored_from: str | None = None
    runs: int | None = None  # fewer runs than the base config's (a trimmed plan), None: the base's


def _flipped(reading: Reading) -> tuple[str, str] | None:
    """The (option, value) a flip reading changes from ``code``, None for another reading."""
    changed = [(k, v) for k, v in reading.options.items() if CODE.options.get(k) != v]
    return changed[0] if len(changed) == 1 and reading.name.startswith(CODE.name + "+") else None


def plan(readings: Sequence[Reading] = READINGS, thetas: Sequence[str] = THETA_READINGS,
         thetas_of: Mapping[str, Sequence[str]] | None = None,
         runs_of: Mapping[str, int] | None = None) -> list[PlannedRun]:
    """Every folder of the chapter once, reading by reading, θ=train before θ=thesis; a rescored folder
    after the run it rescores (which is planned even if its reading is not among ``readings``).
    ``thetas_of``: reading name -> the only θ sources it runs under (e.g. :data:`DEFAULT_PLAN`);
    ``runs_of``: folder -> at most this many runs (default :data:`DEFAULT_RUNS`)."""
    runs: list[PlannedRun] = []
    for reading in readings:
        flip = _flipped(reading)
        for theta in thetas:
            if flip and theta not in THETA_ONLY.get(flip[0], THETA_READINGS):
                continue
            if thetas_of is not None and theta not in thetas_of.get(reading.name, THETA_READINGS):
                continue
            source = None
            if flip in RESCORED:
                source = f"{CODE.name}/theta_{theta}"
                if all(r.folder != source for r in runs):
                    runs.append(PlannedRun(source, CODE, theta))
            folder = f"{reading.name}/theta_{theta}"
            if all(r.folder != folder for r in runs):
                runs.append(PlannedRun(folder, reading, theta, source, (DEFAULT_RUNS if runs_of is None
                                                                         else runs_of).get(folder)))
    return runs


def config(runs: int = 5, tasks: int = 60, seed: int = 0, scenes: str = "sim", train_tasks: int = 300
           ) -> DialogueConfig:
    """The protocol's defaults (what ``itl experiment dialogue`` runs without options)."""
    return DialogueConfig(runs=runs, tasks=tasks, seed=seed, scenes=scenes, train_tasks=train_tasks)


def to_config(run: PlannedRun, base: DialogueConfig) -> DialogueConfig:
    """The runner's config of a planned folder: ``base`` with the reading's options and the θ source (α, γ, ε
    left to the reading's trainer unless ``base`` sets them away from its own trainer's)."""
    own = DialogueConfig(trainer=base.trainer)
    sarsa = {k: getattr(base, k) for k in ("alpha", "gamma", "epsilon") if getattr(base, k) != getattr(own, k)}
    runs = base.runs if run.runs is None else min(base.runs, run.runs)
    return dataclasses.replace(base, **{**dict(run.reading.options), "theta": run.theta, "runs": runs,
                                        **dict.fromkeys(("alpha", "gamma", "epsilon")), **sarsa})


Runner = Callable[[DialogueConfig, Path, Executor | None, bool], pd.DataFrame]


def rescore(run: PlannedRun, base: DialogueConfig, out: Path) -> pd.DataFrame:
    """Write a rescored folder: results.csv and stats.csv (Table 5.1) of its source's rows under its reading,
    and ``rescored.json`` naming the source."""
    cfg = to_config(run, base)
    source = pd.read_csv(out / str(run.rescored_from) / "results.csv", keep_default_na=False)
    results = rescore_final(source, cfg.a_referent)
    folder = out / run.folder
    folder.mkdir(parents=True, exist_ok=True)
    atomic_write_csv(folder / "results.csv", results)
    atomic_write_csv(folder / "stats.csv", table_5_1(results, cfg))
    atomic_write_json(folder / "rescored.json", {"from": run.rescored_from, "f1": cfg.f1})
    return results


def execute(runs: Sequence[PlannedRun], base: DialogueConfig, out: str | Path, executor: Executor | None = None,
            progress: bool = True, runner: Runner = run_one) -> list[str]:
    """Run (or resume) every planned folder once in plan order, rescored folders from their source; returns
    the folders written."""
    out = Path(out)
    for run in runs:
        if run.rescored_from is None:
            runner(to_config(run, base), out / run.folder, executor, progress)
        else:
            rescore(run, base, out)
    return [r.folder for r in runs]


def _table(run: PlannedRun, base: DialogueConfig, out: Path) -> pd.DataFrame:
    """The folder's Table 5.1 rows (marked "not run" when it has no results), ``reading`` its name, the
    reading's options in ``options``."""
    cfg = to_config(run, base)
    path = out / run.folder / "results.csv"
    if path.is_file():
        table = table_5_1(pd.read_csv(path, keep_default_na=False), cfg)
    else:
        ran = set(cfg.agents)
        findings = [f for f in TABLE_5_1 if set(f.comparison.split("-")) <= ran]
        table = findings_table(findings, {}, reading_text(cfg), table="5.1")
    table.insert(table.columns.get_loc("reading") + 1, "options", table["reading"])
    table.insert(table.columns.get_loc("options") + 1, "theta", run.theta)
    return table.assign(reading=run.reading.name)


def with_present(runs: Sequence[PlannedRun], out: str | Path) -> list[PlannedRun]:
    """``runs`` and, after them, every other folder of the whole plan that holds results (a reading run on its
    own, ``--readings thesis-text`` say), so that the table covers every folder the command's plan left."""
    have = {r.folder for r in runs}
    return [*runs, *(r for r in plan() if r.folder not in have and (Path(out) / r.folder / "results.csv").is_file())]


def assemble(runs: Sequence[PlannedRun], base: DialogueConfig, out: str | Path) -> pd.DataFrame:
    """Write ``table_5_1.csv`` and ``plan.json`` from the finished folders (those of ``runs``, then any other
    folder of the plan with results); returns the table."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    runs = with_present(runs, out)
    table = pd.concat([_table(r, base, out) for r in runs], ignore_index=True)
    atomic_write_csv(out / "table_5_1.csv", table)
    atomic_write_json(out / "plan.json", [
        {"folder": r.folder, "reading": r.reading.name, "options": dict(r.reading.options), "theta": r.theta,
         "rescored_from": r.rescored_from,
         "status": "ok" if (out / r.folder / "results.csv").is_file() else "not run"} for r in runs])
    return table


def plan_text(runs: Sequence[PlannedRun]) -> str:
    """The plan for people: folder, θ source, reading flags (or the folder it rescores)."""
    lines = []
    for r in runs:
        how = f"rescored from {r.rescored_from}" if r.rescored_from else f"--theta {r.theta} {r.reading.flags()}" + (
            f" --runs {r.runs}" if r.runs is not None else "")
        lines.append(f"{r.folder:<44} {how}")
    return "\n".join(lines)


def reproduce(out: str | Path, cfg: DialogueConfig, executor: Executor | None = None, workers: int = 1,
              progress: bool = True, readings: Sequence[Reading] | None = None) -> pd.DataFrame:
    """Run (or resume) the plan of ``readings`` (default: :func:`default_plan`) into ``out``; writes and
    returns ``table_5_1.csv``."""
    del workers  # the executor does the work
    runs = default_plan() if readings is None else plan(readings)
    execute(runs, cfg, out, executor=executor, progress=progress)
    return assemble(runs, cfg, out)


def default_plan() -> list[PlannedRun]:
    """The plan ``itl reproduce chapter-5`` runs by default (:data:`DEFAULT_PLAN`)."""
    by_name = {r.name: r for r in READINGS}
    return plan([by_name[n] for n in DEFAULT_PLAN], thetas_of=DEFAULT_PLAN)
