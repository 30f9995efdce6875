"""``itl reproduce chapter-4``: the plan of runs (as data), the one adapter onto the experiment runner,
and the assembly of ``table_4_3.csv``, ``table_4_4.csv``, ``readings.csv`` and the plots from finished
result folders.

The plan: the default protocol under the thesis reading (docs/method.md, Readings; defaults ``a-referent set``,
``task-theory stored``, ``support-fallback random``); under the previous reading (``member``,
``hypothetical``, ``first`` — what a results folder without these fields used); under the previous reading
with each thesis choice switched on alone; under the thesis reading with each
previous choice switched back alone; and under the thesis reading with harder perception
(``--feature-noise 0.1``: not a reading of the thesis, but the remaining candidate for the thesis's
falling cR curves); and under the thesis reading seen through the learned encoder (``--featurizer learned``,
a generic label-free encoder, weaker than the hand-crafted default on shape and texture).  Then the three sweeps of Table 4.4 under the thesis, the previous and the noisy
thesis reading.  A sweep setting equal to the default protocol reuses that reading's default folder.

Beyond the thesis, the objects sweep goes on under the thesis reading to 14-16 and 28-32 objects
(:data:`EXTENSION`): scenes the thesis left out as too large for exact inference.  Their rows in
``table_4_4.csv`` say so and carry no thesis value; ``differences_objects_extension.png`` draws the
whole sweep.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from itl.errors import ItlError
from itl.experiments.protocols.resolution import PREVIOUS_READING, READING_FIELDS, ResolutionConfig
from itl.experiments.report import findings as thesis
from itl.experiments.run.executors import Executor

OPTIONS = READING_FIELDS
THESIS_OPTIONS = {k: getattr(ResolutionConfig(), k) for k in OPTIONS}  # the config's defaults are the thesis
PREVIOUS_OPTIONS = dict(PREVIOUS_READING)

SWEEP_VALUES: dict[str, tuple[str, tuple[Any, ...]]] = {
    "tasks-per-scene": ("tasks_per_scene", (1, 2, 3)),
    "objects": ("objects", ((4, 6), (6, 8), (8, 10))),
    "quantifier-prob": ("quantifier_prob", (0.5, 0.7, 0.9)),
}
EXTENSION: tuple[tuple[int, int], ...] = ((14, 16), (28, 32))  # the objects sweep beyond the thesis's 8-10
EXTENSION_FINDING = thesis.BEYOND_THESIS
SWEEP_HOLDS = ("tasks", "scenes")
HELD_TASKS, HELD_SCENES = 60, 30  # N = 60 tasks (the thesis) or the 30 scenes of the default protocol


@dataclass(frozen=True)
class Reading:
    """A named choice of the protocol's readings (docs/method.md, Readings)."""

    name: str
    options: Mapping[str, Any] = field(default_factory=dict)  # ResolutionConfig fields

    def flags(self) -> str:
        return " ".join(f"--{k.replace('_', '-')} {v}" for k, v in self.options.items())


THESIS = Reading("thesis", THESIS_OPTIONS)
PREVIOUS = Reading("previous", PREVIOUS_OPTIONS)


def _one_changed(start: Reading, to: Mapping[str, Any]) -> tuple[Reading, ...]:
    """``start`` with each option set alone to its value in ``to``: ``previous+task-theory=stored``."""
    return tuple(Reading(f"{start.name}+{k.replace('_', '-')}={v}", {**start.options, k: v}) for k, v in to.items())


NOISE = 0.1  # σ at which the default featurizer's colour accuracy falls to ≈ 0.86 (docs/results/README.md, itl bench separability)
(NOISY,) = _one_changed(THESIS, {"feature_noise": NOISE})
# perception through the label-free encoder shipped with the package, below the quality floor on shape and
# texture (itl/grounding/encoder/MODEL_CARD.md): not the thesis's reading, a generic encoder's mistakes
(LEARNED,) = _one_changed(THESIS, {"featurizer": "learned"})
READINGS: tuple[Reading, ...] = (THESIS, PREVIOUS) + _one_changed(PREVIOUS, THESIS_OPTIONS) \
    + _one_changed(THESIS, PREVIOUS_OPTIONS) + (NOISY, LEARNED)
SWEEP_READINGS: tuple[Reading, ...] = (THESIS, PREVIOUS, NOISY)


@dataclass(frozen=True)
class PlannedRun:
    """One experiment of the plan: a reading, protocol overrides, and where its results go."""

    folder: str
    reading: Reading
    overrides: Mapping[str, Any]
    setting: str  # thesis.MAIN or a sweep setting label such as "objects=4-6"
    sweep: str | None = None
    extension: bool = False  # a setting beyond the thesis's (EXTENSION)


def setting_label(field_name: str, value: Any) -> str:
    """``objects=4-6``, ``tasks_per_scene=1``: the setting names of :mod:`itl.experiments.report.findings`."""
    return f"{field_name}={value[0]}-{value[1]}" if isinstance(value, tuple) else f"{field_name}={value}"


def sweep_overrides(sweep: str, value: Any, holds: str = "tasks", tasks: int = HELD_TASKS,
                    scenes: int = HELD_SCENES) -> dict[str, Any]:
    """Protocol overrides of one sweep setting.  For tasks per scene, ``holds="tasks"`` keeps N = ``tasks``
    (60: more tasks per scene means fewer scenes), ``holds="scenes"`` keeps ``scenes`` scenes (30: N = 30 ×
    tasks per scene); the thesis does not say which it held."""
    if sweep not in SWEEP_VALUES:
        raise ItlError(f"unknown sweep {sweep!r}; expected one of {', '.join(SWEEP_VALUES)}")
    if holds not in SWEEP_HOLDS:
        raise ItlError(f"--sweep-holds must be one of {', '.join(SWEEP_HOLDS)}, got {holds!r}")
    field_name, _ = SWEEP_VALUES[sweep]
    if field_name != "tasks_per_scene":
        return {field_name: value}
    if not isinstance(value, int) or isinstance(value, bool) or value < 1:
        raise ItlError(f"tasks per scene must be a positive integer, got {value!r}")
    return {"tasks_per_scene": value, "tasks": tasks if holds == "tasks" else scenes * value}


def plan(readings: Sequence[Reading] = READINGS, sweeps: Sequence[str] = tuple(SWEEP_VALUES),
         sweep_readings: Sequence[Reading] = SWEEP_READINGS, holds: str = "tasks",
         base: ResolutionConfig | None = None, extension: Sequence[tuple[int, int]] = EXTENSION
         ) -> list[PlannedRun]:
    """Every run of the chapter, default protocol first, then each sweep reading's sweeps; a sweep setting
    equal to the default protocol points at that reading's default folder (which is planned once even if
    the reading is not among ``readings``).  When the thesis reading sweeps the objects, ``extension``'s
    object ranges follow under it."""
    base = base or ResolutionConfig()
    held = {"tasks": base.tasks, "scenes": math.ceil(base.tasks / base.tasks_per_scene)}
    runs = [PlannedRun(f"readings/{r.name}", r, {}, thesis.MAIN) for r in readings]
    for reading in sweep_readings:
        for sweep in sweeps:
            field_name, values = SWEEP_VALUES[sweep]
            for value in values:
                overrides = sweep_overrides(sweep, value, holds, **held)
                label = setting_label(field_name, value)
                if all(getattr(base, k) == v for k, v in overrides.items()):
                    folder = f"readings/{reading.name}"
                else:
                    folder = f"sweeps/{reading.name}/{sweep}/{label.replace('=', '_')}"
                runs.append(PlannedRun(folder, reading, overrides, label, sweep))
    if "objects" in sweeps and any(r.name == THESIS.name for r in sweep_readings):
        for value in extension:
            label = setting_label("objects", value)
            runs.append(PlannedRun(f"sweeps/{THESIS.name}/objects/{label.replace('=', '_')}", THESIS,
                                   {"objects": value}, label, "objects", extension=True))
    return runs


def to_config(run: PlannedRun, base: ResolutionConfig) -> ResolutionConfig:
    """The runner's config for a planned run: ``base`` with the reading's options and the run's overrides."""
    return dataclasses.replace(base, **dict(run.reading.options), **dict(run.overrides))


Runner = Callable[[ResolutionConfig, Path, Executor | None, bool], pd.DataFrame]


def run_one(config: ResolutionConfig, folder: Path, executor: Executor | None, progress: bool) -> pd.DataFrame:
    """The one adapter onto the experiment runner (resumes a folder's finished runs)."""
    from itl.experiments.run.runner import run_experiment

    workers = getattr(executor, "workers", 1)  # only recorded in timing.json: the executor does the work
    return run_experiment(config, folder, workers=workers, progress=progress, executor=executor)


def execute(runs: Sequence[PlannedRun], base: ResolutionConfig, out: str | Path, executor: Executor | None = None,
            progress: bool = True, runner: Runner = run_one) -> list[str]:
    """Run (or resume) every planned folder once, in plan order; returns the folders run."""
    out = Path(out)
    done: list[str] = []
    for run in runs:
        if run.folder not in done:
            runner(to_config(run, base), out / run.folder, executor, progress)
            done.append(run.folder)
    return done


def load_results(folder: Path) -> pd.DataFrame | None:
    """The merged results of a finished run folder, or None."""
    path = folder / "results.csv"
    return pd.read_csv(path, keep_default_na=False) if path.is_file() else None


def _suffix(reading: str) -> str:
    """Plot names: the thesis reading's are plain (``curves.png``), another's carry its name."""
    return "" if reading == THESIS.name else "_" + reading.replace("+", "_").replace("=", "")


def _used_options(folder: Path, run: PlannedRun) -> dict[str, Any]:
    """The readings and feature noise a folder was run with (its config.json), else the planned ones."""
    path = folder / "config.json"
    used = json.loads(path.read_text()) if path.is_file() else dict(run.reading.options)
    return {k: used[k] for k in (*OPTIONS, "feature_noise") if k in used}


def assemble(runs: Sequence[PlannedRun], out: str | Path) -> dict[str, pd.DataFrame]:
    """Write table_4_3.csv, table_4_4.csv (one block per sweep reading), readings.csv, plan.json and the
    plots (learning curves of the thesis and each sweep reading, difference curves per sweep) from
    the finished folders; a folder without results gives rows marked "not run"."""
    from itl.experiments.report.io import atomic_write_csv, atomic_write_json
    from itl.experiments.report.plots import difference_curves, learning_curves

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    loaded = {r.folder: load_results(out / r.folder) for r in runs}
    mains = [r for r in runs if r.sweep is None]
    by_reading = {r.reading.name: loaded[r.folder] for r in mains}
    t43 = pd.concat([thesis.table_4_3(by_reading[r.reading.name], r.reading.name) for r in mains],
                    ignore_index=True)
    sweep_runs = [r for r in runs if r.sweep is not None and not r.extension]
    sweep_readings = list(dict.fromkeys(r.reading.name for r in sweep_runs))
    t44_blocks = []
    for name in sweep_readings:
        mine = [r for r in sweep_runs if r.reading.name == name]
        t44_blocks.append(thesis.table_4_4({r.setting: loaded[r.folder] for r in mine
                                            if loaded[r.folder] is not None}, name))
        for sweep in dict.fromkeys(r.sweep for r in mine):
            settings = {r.setting: loaded[r.folder] for r in mine if r.sweep == sweep and loaded[r.folder] is not None}
            if settings:
                difference_curves(settings, out / f"differences_{sweep}{_suffix(name)}.png",
                                  title=f"π_sem − π_base, sweep over {sweep} ({name} reading)")
    beyond = [r for r in runs if r.extension]
    if beyond:
        t44_blocks.append(_extension_rows(beyond, loaded))
        thesis_objects = {r.setting: loaded[r.folder] for r in runs if r.sweep == "objects"
                          and r.reading.name == THESIS.name and loaded[r.folder] is not None}
        if any(loaded[r.folder] is not None for r in beyond):
            difference_curves(thesis_objects, out / "differences_objects_extension.png",
                              title="π_sem − π_base over the object count, beyond the thesis's 8-10 (thesis reading)")
    t44 = (pd.concat(t44_blocks, ignore_index=True) if t44_blocks
           else pd.DataFrame(columns=thesis.TABLE_COLUMNS))
    for name in dict.fromkeys([THESIS.name, *sweep_readings]):
        default = loaded.get(f"readings/{name}")
        if default is not None:
            learning_curves(default, out / f"curves{_suffix(name)}.png", title=f"reference resolution, {name} reading")
    readings = thesis.readings_table(by_reading, {r.reading.name: _used_options(out / r.folder, r) for r in mains})
    atomic_write_csv(out / "table_4_3.csv", t43)
    atomic_write_csv(out / "table_4_4.csv", t44)
    atomic_write_csv(out / "readings.csv", readings)
    atomic_write_json(out / "plan.json", [
        {"folder": r.folder, "reading": r.reading.name, "options": dict(r.reading.options),
         "overrides": {k: list(v) if isinstance(v, tuple) else v for k, v in r.overrides.items()},
         "setting": r.setting, "sweep": r.sweep, **({"extension": True} if r.extension else {}),
         "status": "ok" if loaded[r.folder] is not None else "not run"} for r in runs])
    return {"table_4_3": t43, "table_4_4": t44, "readings": readings}


def _extension_rows(runs: Sequence[PlannedRun], loaded: Mapping[str, pd.DataFrame | None]) -> pd.DataFrame:
    """Table 4.4's rows of the settings beyond the thesis: ours only, labelled as such."""
    return pd.concat([thesis.beyond_thesis_rows({r.setting: loaded[r.folder] for r in runs if r.reading.name == name},
                                                name, table="4.4")
                      for name in dict.fromkeys(r.reading.name for r in runs)], ignore_index=True)


def plan_text(runs: Sequence[PlannedRun]) -> str:
    """The plan for people: folder, reading flags, overrides."""
    seen, lines = set(), []
    for r in runs:
        shared = " (shared)" if r.folder in seen else ""
        seen.add(r.folder)
        over = json.dumps({k: list(v) if isinstance(v, tuple) else v for k, v in r.overrides.items()})
        lines.append(f"{r.setting:<22} {r.folder:<58} {r.reading.flags()}  {over}{shared}")
    return "\n".join(lines)
