"""``itl reproduce chapter-4``: the plan of runs (as data), the one adapter onto the experiment runner,
and the assembly of ``table_4_3.csv``, ``table_4_4.csv``, ``readings.csv`` and the plots from finished
result folders.

The plan: the default protocol under the thesis reading (DESIGN §9.1 defaults: ``a-referent set``,
``task-theory stored``, ``support-fallback random``), under the previous reading (``member``,
``hypothetical``, ``first`` — what itl did before issue 10), and under the previous reading with each
thesis choice switched on alone (the way issue 10 measured "store Φ(t)"); then the three sweeps of
Table 4.4 under one reading (the thesis's by default).  A sweep setting equal to the default protocol
reuses the default run's folder.

Options the experiment code does not implement yet are part of the plan but refused, with a clear
"not yet available" error, when their run is reached: :func:`to_config` passes a reading option only if
:class:`ResolutionConfig` has a field for it, and otherwise accepts only the value today's code hard-wires.
So nothing claims results for an option that does not exist, and the plan needs no edit once it does.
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
from itl.experiments import thesis
from itl.experiments.resolution import ResolutionConfig

OPTIONS = ("a_referent", "task_theory", "support_fallback")
THESIS_OPTIONS = {"a_referent": "set", "task_theory": "stored", "support_fallback": "random"}
PREVIOUS_OPTIONS = {"a_referent": "member", "task_theory": "hypothetical", "support_fallback": "first"}
# what the experiment code does for an option it has no ResolutionConfig field for (yet)
HARD_WIRED = {"a_referent": "member", "task_theory": "hypothetical"}

SWEEP_VALUES: dict[str, tuple[str, tuple[Any, ...]]] = {
    "tasks-per-scene": ("tasks_per_scene", (1, 2, 3)),
    "objects": ("objects", ((4, 6), (6, 8), (8, 10))),
    "quantifier-prob": ("quantifier_prob", (0.5, 0.7, 0.9)),
}
SWEEP_HOLDS = ("tasks", "scenes")
HELD_TASKS, HELD_SCENES = 60, 30  # N = 60 tasks (DESIGN §9.1) or the 30 scenes of the default protocol


class OptionNotAvailable(ItlError):
    """A planned run needs a protocol option the experiment code does not implement yet."""


@dataclass(frozen=True)
class Reading:
    """A named choice of the protocol's readings (DESIGN §9.1)."""

    name: str
    options: Mapping[str, str] = field(default_factory=dict)

    def flags(self) -> str:
        return " ".join(f"--{k.replace('_', '-')} {v}" for k, v in self.options.items())


THESIS = Reading("thesis", THESIS_OPTIONS)
PREVIOUS = Reading("previous", PREVIOUS_OPTIONS)
READINGS: tuple[Reading, ...] = (THESIS, PREVIOUS) + tuple(
    Reading(f"previous+{k.replace('_', '-')}={v}", {**PREVIOUS_OPTIONS, k: v}) for k, v in THESIS_OPTIONS.items())


@dataclass(frozen=True)
class PlannedRun:
    """One experiment of the plan: a reading, protocol overrides, and where its results go."""

    folder: str
    reading: Reading
    overrides: Mapping[str, Any]
    setting: str  # thesis.MAIN or a sweep setting label such as "objects=4-6"
    sweep: str | None = None


def setting_label(field_name: str, value: Any) -> str:
    """``objects=4-6``, ``tasks_per_scene=1``: the setting names of :mod:`itl.experiments.thesis`."""
    return f"{field_name}={value[0]}-{value[1]}" if isinstance(value, tuple) else f"{field_name}={value}"


def sweep_overrides(sweep: str, value: Any, holds: str = "tasks", tasks: int = HELD_TASKS,
                    scenes: int = HELD_SCENES) -> dict[str, Any]:
    """Protocol overrides of one sweep setting.  For tasks per scene, ``holds="tasks"`` keeps N = ``tasks``
    (60: more tasks per scene means fewer scenes), ``holds="scenes"`` keeps ``scenes`` scenes (30: N = 30 ×
    tasks per scene); the thesis does not say which it held (DESIGN §9.1)."""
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
         sweep_reading: Reading = THESIS, holds: str = "tasks", base: ResolutionConfig | None = None
         ) -> list[PlannedRun]:
    """Every run of the chapter, default protocol first; sweep settings equal to the default protocol
    point at the default run's folder (listed once)."""
    base = base or ResolutionConfig()
    held = {"tasks": base.tasks, "scenes": math.ceil(base.tasks / base.tasks_per_scene)}
    runs = [PlannedRun(f"readings/{r.name}", r, {}, thesis.MAIN) for r in readings]
    for sweep in sweeps:
        field_name, values = SWEEP_VALUES[sweep]
        for value in values:
            overrides = sweep_overrides(sweep, value, holds, **held)
            label = setting_label(field_name, value)
            if all(getattr(base, k) == v for k, v in overrides.items()):
                folder = f"readings/{sweep_reading.name}"
            else:
                folder = f"sweeps/{sweep_reading.name}/{sweep}/{label.replace('=', '_')}"
            runs.append(PlannedRun(folder, sweep_reading, overrides, label, sweep))
    return runs


def to_config(run: PlannedRun, base: ResolutionConfig) -> ResolutionConfig:
    """The runner's config for a planned run; OptionNotAvailable if the reading needs an option the
    experiment code lacks."""
    fields = {f.name for f in dataclasses.fields(ResolutionConfig)}
    kw: dict[str, Any] = {}
    for opt, value in run.reading.options.items():
        if opt in fields:
            kw[opt] = value
        elif HARD_WIRED.get(opt) != value:
            raise OptionNotAvailable(f"{run.folder}: --{opt.replace('_', '-')} {value} is not yet available "
                                     f"(the experiment code only does {opt.replace('_', '-')} {HARD_WIRED.get(opt)})")
    return dataclasses.replace(base, **kw, **dict(run.overrides))


Runner = Callable[[ResolutionConfig, Path, int, bool], pd.DataFrame]


def run_with_today_runner(config: ResolutionConfig, folder: Path, workers: int, progress: bool) -> pd.DataFrame:
    """THE adapter onto the experiment runner: re-point this one function at a new runner."""
    from itl.experiments.runner import run_experiment

    return run_experiment(config, folder, workers=workers, progress=progress)


def execute(runs: Sequence[PlannedRun], base: ResolutionConfig, out: str | Path, workers: int = 1,
            progress: bool = True, runner: Runner = run_with_today_runner,
            on_skip: Callable[[PlannedRun, str], None] | None = None) -> dict[str, str]:
    """Run every planned run not yet finished (each folder once); returns folder -> status
    (``ok`` or the reason it was not run).  A run the code cannot do yet is skipped, not faked."""
    out = Path(out)
    status: dict[str, str] = {}
    for run in runs:
        if run.folder in status:
            continue
        try:
            config = to_config(run, base)
        except OptionNotAvailable as exc:
            status[run.folder] = f"not yet available: {exc}"
            if on_skip:
                on_skip(run, str(exc))
            continue
        runner(config, out / run.folder, workers, progress)
        status[run.folder] = "ok"
    return status


def load_results(folder: Path) -> pd.DataFrame | None:
    """The merged results of a finished run folder, or None."""
    path = folder / "results.csv"
    return pd.read_csv(path, keep_default_na=False) if path.is_file() else None


def assemble(runs: Sequence[PlannedRun], out: str | Path, status: Mapping[str, str] | None = None
             ) -> dict[str, pd.DataFrame]:
    """Write table_4_3.csv, table_4_4.csv, readings.csv, plan.json and the plots from finished folders."""
    from itl.experiments.io import atomic_write_csv, atomic_write_json
    from itl.experiments.plots import difference_curves, learning_curves

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    loaded = {r.folder: load_results(out / r.folder) for r in runs}
    mains = [r for r in runs if r.sweep is None]
    by_reading = {r.reading.name: loaded[r.folder] for r in mains}
    t43 = pd.concat([thesis.table_4_3(by_reading[r.reading.name], r.reading.name) for r in mains],
                    ignore_index=True)
    sweep_runs = [r for r in runs if r.sweep is not None]
    sweep_reading = sweep_runs[0].reading.name if sweep_runs else THESIS.name
    by_setting = {r.setting: loaded[r.folder] for r in sweep_runs if loaded[r.folder] is not None}
    t44 = thesis.table_4_4(by_setting, sweep_reading)
    readings = thesis.readings_table(by_reading, {r.reading.name: r.reading.options for r in mains})
    atomic_write_csv(out / "table_4_3.csv", t43)
    atomic_write_csv(out / "table_4_4.csv", t44)
    atomic_write_csv(out / "readings.csv", readings)
    for r in mains:
        if by_reading[r.reading.name] is not None and r.reading.name == THESIS.name:
            learning_curves(by_reading[r.reading.name], out / "curves.png", title="reference resolution, thesis reading")
    for sweep in dict.fromkeys(r.sweep for r in sweep_runs):
        settings = {r.setting: loaded[r.folder] for r in sweep_runs if r.sweep == sweep and loaded[r.folder] is not None}
        if settings:
            difference_curves(settings, out / f"differences_{sweep}.png",
                              title=f"π_sem − π_base, sweep over {sweep} ({sweep_reading} reading)")
    status = dict(status or {})
    atomic_write_json(out / "plan.json", [
        {"folder": r.folder, "reading": r.reading.name, "options": dict(r.reading.options),
         "overrides": {k: list(v) if isinstance(v, tuple) else v for k, v in r.overrides.items()},
         "setting": r.setting, "sweep": r.sweep,
         "status": "ok" if loaded[r.folder] is not None else status.get(r.folder, "not run")} for r in runs])
    return {"table_4_3": t43, "table_4_4": t44, "readings": readings}


def plan_text(runs: Sequence[PlannedRun]) -> str:
    """The plan for people: folder, reading flags, overrides."""
    seen, lines = set(), []
    for r in runs:
        shared = " (shared)" if r.folder in seen else ""
        seen.add(r.folder)
        over = json.dumps({k: list(v) if isinstance(v, tuple) else v for k, v in r.overrides.items()})
        lines.append(f"{r.setting:<22} {r.folder:<58} {r.reading.flags()}  {over}{shared}")
    return "\n".join(lines)
