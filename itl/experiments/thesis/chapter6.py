"""Chapter 6 outputs: the rearrangement protocol under the three prior settings, and the fruit experiment.

``run_rearrangement`` runs one experiment per prior setting into ``OUT/priors_<setting>/`` (each with the
runner's results.csv, stats.csv, curves.png, traces.txt, plus turns.csv) and writes at the top of ``OUT``:
results.csv / turns.csv / stats.csv over all settings (a ``priors`` column), ``table_6_2.csv`` (Table 6.2's
rows with the thesis's p-values beside ours), ``curves_<setting>.png`` and ``differences_<a>-<b>.png``
(Figs 6.2–6.4: curves per setting, and the paired differences of each comparison across the settings),
``traces.txt`` and ``table_6_3.txt`` (a blocks conversation in the style of Table 6.3: one task as each agent
played it).  ``run_fruit`` writes the runner's artefacts, turns.csv, ``table_6_4.csv`` and ``table_6_3.txt``
(the thesis's Table 6.3: the fruit dialogues of two consecutive environments per agent).  ``rescore_tables``
rebuilds every folder's tables from its results.csv / turns.csv, without running anything.
"""

from __future__ import annotations

import shutil
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any

import pandas as pd

from itl.experiments.protocols.rearrangement import PRIOR_SETTINGS, RearrangementConfig, turns_from_trace
from itl.experiments.report.findings import METRICS, TABLE_6_2, TABLE_COLUMNS, _row, table_6_2_by_tasks
from itl.experiments.report.io import atomic_write_csv, atomic_write_json, atomic_write_text
from itl.experiments.report.plots import difference_curves
from itl.experiments.report.statistics import comparison_table
from itl.experiments.run.executors import Executor
from itl.experiments.run.runner import agent_pairs, run_experiment
from itl.experiments.thesis.chapter4 import Reading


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


FRUIT_TRACE_AGENTS = ("corr", "base", "sem")  # Table 6.3's order


def table_6_3_fruit(turns: pd.DataFrame, run: int = 0, tasks: Sequence[int] = (0, 1)) -> str:
    """Table 6.3 as the thesis has it: each agent's dialogue in two consecutive environments of the fruit
    experiment (run ``run``: one ordering), a reward in brackets after the turn that earned it."""
    order = [a for a in FRUIT_TRACE_AGENTS if a in set(turns["agent"])]
    out = [f"Table 6.3 (ours): the fruit experiment, run {run} (one ordering of the environments), "
           f"its tasks {', '.join(str(t) for t in tasks)}", ""]
    for agent in order:
        for task in tasks:
            sub = turns[(turns["run"] == run) & (turns["agent"] == agent) & (turns["task"] == task)]
            rewards = [float(r) for r in sub["reward"] if float(r) != 0.0]  # exact: turns without a reward are 0
            out.append(f"π_{agent}, environment {task + 1} (rewards {' '.join(f'[{r:g}]' for r in rewards)}, "
                       f"net {sum(rewards):+g})")
            for speaker, text, reward in zip(sub["speaker"], sub["utterance"], sub["reward"], strict=True):
                mark = f"  [{float(reward):g}]" if float(reward) != 0.0 else ""  # exact: as above
                out.append(f"  {'T' if speaker == 'teacher' else 'L'}: {text}{mark}")
            out.append("")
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


def settings_reading(config: RearrangementConfig) -> str:
    """The reading of a folder of all prior settings: every reading but ``priors`` (its rows name the setting)."""
    return ", ".join(f"{k.replace('_', '-')}={v}" for k, v in config.reading().items() if k != "priors")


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
    reading = settings_reading(config)
    table = table_6_2(by_setting, reading, pairs)
    table.insert(3, "questions", config.questions)
    atomic_write_csv(out / "table_6_2.csv", table)
    if ("sem", "base") in pairs:
        atomic_write_csv(out / "table_6_2_by_tasks.csv", table_6_2_by_tasks(by_setting, reading))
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
    atomic_write_text(out / "table_6_3.txt", table_6_3_fruit(write_turns(out)))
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


# ---- the plan of readings --------------------------------------------------------------------------

PARTS = ("rearrangement", "fruit")
CODE = Reading("code", {"f1": "first", "act_eig": "mean", "entropy_scope": "task", "new_symbol_label": "half",
                        "entropy": "marginals", "act_value": "referent", "move_quantifiers": "code",
                        "basket": "fixed", "confusion": 0.95})
# the thesis's text is silent on how a move act's two expressions share its I (Eq. 5.5 sums over "the possible
# answers"); the chapter-6 teacher never reveals both referents at once, so the text reading takes the code's mean
THESIS_TEXT = Reading("thesis-text", {"f1": "first", "act_eig": "mean", "entropy_scope": "all",
                                      "new_symbol_label": "prior", "entropy": "weights", "act_value": "model",
                                      "move_quantifiers": "protocol", "basket": "fixed", "confusion": 0.95})
OTHER_VALUES: dict[str, tuple[Any, ...]] = {  # each option's values other than the code's
    "f1": ("final", "mean"), "act_eig": ("pairs",), "entropy_scope": ("all",), "new_symbol_label": ("prior",),
    "entropy": ("weights",), "act_value": ("model",), "move_quantifiers": ("protocol",), "basket": ("grounded",),
    "confusion": (0.0,), "featurizer": ("learned",)}
# where a flip runs: the fruit runs are cheap (minutes), the rearrangement's are not; exact EIG over the
# (direct, landmark) pairs is the one expensive flip, so it runs in the fruit experiment only
FLIP_PARTS: dict[str, tuple[str, ...]] = {"act_eig": ("fruit",), "move_quantifiers": ("rearrangement",),
                                          "basket": ("fruit",), "confusion": ("fruit",),
                                          "featurizer": ("rearrangement",)}
RESCORED = {("f1", "final")}  # computed from the code reading's runs (itl.experiments.thesis.rescoring)


def flips(start: Reading, values: dict[str, tuple[Any, ...]]) -> tuple[Reading, ...]:
    """``start`` with each option set alone to each of its other values: ``code+act-eig=pairs``."""
    return tuple(Reading(f"{start.name}+{k.replace('_', '-')}={v}", {**start.options, k: v})
                 for k, vs in values.items() for v in vs)


READINGS: tuple[Reading, ...] = (CODE, THESIS_TEXT) + flips(CODE, OTHER_VALUES)
# what `itl reproduce chapter-6` runs unless --readings says otherwise: reading -> its parts.  The rearrangement
# protocol costs about 20 min of 2 cores per reading, a fruit reading about a minute, so the whole plan
# (--readings all, about 3 h) is trimmed to the code reading everywhere, the thesis-text reading and the flips
# the findings turn on in the fruit experiment, and the free rescoring
DEFAULT_PLAN: dict[str, tuple[str, ...]] = {
    "code": PARTS, "code+f1=final": PARTS, "thesis-text": ("fruit",), "code+act-eig=pairs": ("fruit",),
    "code+basket=grounded": ("fruit",), "code+confusion=0.0": ("fruit",)}


@dataclass(frozen=True)
class PlannedRun:
    """One reading of one part (rearrangement: all three prior settings; fruit); ``rescored_from`` names
    the folder whose rows it rescores instead of running."""

    folder: str
    reading: Reading
    part: str
    rescored_from: str | None = None


def _flipped(reading: Reading) -> str | None:
    changed = [k for k, v in reading.options.items() if CODE.options.get(k) != v]
    return changed[0] if len(changed) == 1 and reading.name.startswith(CODE.name + "+") else None


def plan(readings: Sequence[Reading] = READINGS, parts: Sequence[str] = PARTS,
         parts_of: Mapping[str, Sequence[str]] | None = None) -> list[PlannedRun]:
    """Every folder once, rearrangement's readings before the fruit's; a rescored folder after the run it
    rescores (planned even if its reading is not among ``readings``).  ``parts_of``: reading name -> the only
    parts it runs in (e.g. :data:`DEFAULT_PLAN`)."""
    runs: list[PlannedRun] = []
    for part in parts:
        for reading in readings:
            flip = _flipped(reading)
            if flip and part not in FLIP_PARTS.get(flip, PARTS):
                continue
            if parts_of is not None and part not in parts_of.get(reading.name, PARTS):
                continue
            source = None
            if flip and (flip, reading.options[flip]) in RESCORED:
                source = f"{part}/{CODE.name}"
                if all(r.folder != source for r in runs):
                    runs.append(PlannedRun(source, CODE, part))
            folder = f"{part}/{reading.name}"
            if all(r.folder != folder for r in runs):
                runs.append(PlannedRun(folder, reading, part, source))
    return runs


def to_config(run: PlannedRun, base: Any) -> Any:
    """``base`` (the part's config) with the reading's options that the part has."""
    names = {f.name for f in fields(base)}
    return replace(base, **{k: v for k, v in run.reading.options.items() if k in names})


def _named(table: pd.DataFrame, reading: str) -> pd.DataFrame:
    """``reading`` the reading's name, its options in words in ``options`` (when the table states them)."""
    if "reading" in table.columns:
        table.insert(table.columns.get_loc("reading") + 1, "options", table["reading"])
        return table.assign(reading=reading)
    table.insert(0, "reading", reading)
    return table


def _rescore(run: PlannedRun, cfg: Any, out: Path) -> pd.DataFrame:
    """A rescored folder's table from its source's rows (results.csv per setting, its table, rescored.json)."""
    from itl.experiments.protocols.fruit import table_6_4
    from itl.experiments.thesis.rescoring import rescore_final

    folder, source = out / run.folder, out / str(run.rescored_from)
    subfolders = [f"priors_{s}" for s in PRIOR_SETTINGS] if run.part == "rearrangement" else [""]
    by_setting = {}
    for sub in subfolders:
        results = rescore_final(pd.read_csv(source / sub / "results.csv", keep_default_na=False))
        (folder / sub).mkdir(parents=True, exist_ok=True)
        atomic_write_csv(folder / sub / "results.csv", results)
        by_setting[sub.replace("priors_", "priors=")] = results
    if run.part == "rearrangement":
        table = table_6_2(by_setting, settings_reading(cfg), agent_pairs(cfg))
        table.insert(3, "questions", cfg.questions)
        name = "table_6_2.csv"
        if ("sem", "base") in agent_pairs(cfg):
            atomic_write_csv(folder / "table_6_2_by_tasks.csv", table_6_2_by_tasks(by_setting, settings_reading(cfg)))
    else:
        table, name = table_6_4(by_setting[""], cfg.questions), "table_6_4.csv"
    atomic_write_csv(folder / name, table)
    atomic_write_json(folder / "rescored.json", {"from": run.rescored_from, "f1": cfg.f1})
    return table


def execute(runs: Sequence[PlannedRun], rearrangement: RearrangementConfig, fruit: Any, out: str | Path,
            executor: Executor | None = None, progress: bool = True) -> dict[str, pd.DataFrame]:
    """Run (or resume) every planned folder once in plan order; returns each folder's table."""
    out = Path(out)
    tables: dict[str, pd.DataFrame] = {}
    for run in runs:
        cfg = to_config(run, rearrangement if run.part == "rearrangement" else fruit)
        if run.rescored_from is not None:
            tables[run.folder] = _rescore(run, cfg, out)
        elif run.part == "rearrangement":
            tables[run.folder] = run_rearrangement(cfg, PRIOR_SETTINGS, out / run.folder, progress=progress,
                                                   executor=executor)
        else:
            tables[run.folder] = run_fruit(cfg, out / run.folder, progress=progress, executor=executor)
    return tables


def rescore_tables(runs: Sequence[PlannedRun], rearrangement: RearrangementConfig, fruit: Any, out: str | Path
                   ) -> list[str]:
    """Rebuild each finished folder's tables (Tables 6.2, 6.2 by tasks, 6.3, 6.4) from its committed per-run
    CSVs, rescored folders from their source; nothing is run.  Returns the folders rebuilt."""
    from itl.experiments.protocols.fruit import table_6_4

    out, done = Path(out), []
    for run in runs:
        cfg = to_config(run, rearrangement if run.part == "rearrangement" else fruit)
        folder = out / run.folder
        if run.rescored_from is not None:
            if (out / run.rescored_from).is_dir():
                _rescore(run, cfg, out)
                done.append(run.folder)
            continue
        if run.part == "rearrangement":
            paths = {f"priors={s}": folder / f"priors_{s}" / "results.csv" for s in PRIOR_SETTINGS}
            if not all(p.is_file() for p in paths.values()):
                continue
            by_setting = {k: pd.read_csv(p, keep_default_na=False) for k, p in paths.items()}
            table = table_6_2(by_setting, settings_reading(cfg), agent_pairs(cfg))
            table.insert(3, "questions", cfg.questions)
            atomic_write_csv(folder / "table_6_2.csv", table)
            if ("sem", "base") in agent_pairs(cfg):
                atomic_write_csv(folder / "table_6_2_by_tasks.csv", table_6_2_by_tasks(by_setting, settings_reading(cfg)))
        else:
            if not (folder / "results.csv").is_file():
                continue
            atomic_write_csv(folder / "table_6_4.csv", table_6_4(pd.read_csv(folder / "results.csv",
                                                                             keep_default_na=False), cfg.questions))
            if (folder / "turns.csv").is_file():
                atomic_write_text(folder / "table_6_3.txt",
                                  table_6_3_fruit(pd.read_csv(folder / "turns.csv", keep_default_na=False)))
        done.append(run.folder)
    return done


def assemble(runs: Sequence[PlannedRun], out: str | Path) -> dict[str, pd.DataFrame]:
    """``rearrangement/table_6_2.csv`` and ``fruit/table_6_4.csv`` over the readings (a ``reading`` column),
    and ``plan.json``, from the finished folders (a reading not run is left out and marked in plan.json; a
    folder of the whole plan outside ``runs`` that holds its table, a reading run on its own, is added)."""
    out = Path(out)
    have = {r.folder for r in runs}
    runs = [*runs, *(r for r in plan() if r.folder not in have and any((out / r.folder).glob("table_6_*.csv")))]
    tables = {}
    for part, name in (("rearrangement", "table_6_2"), ("rearrangement", "table_6_2_by_tasks"), ("fruit", "table_6_4")):
        blocks = [_named(pd.read_csv(out / r.folder / f"{name}.csv", keep_default_na=False), r.reading.name)
                  for r in runs if r.part == part and (out / r.folder / f"{name}.csv").is_file()]
        if blocks:
            tables[name] = pd.concat(blocks, ignore_index=True)
            atomic_write_csv(out / part / f"{name}.csv", tables[name])
    atomic_write_json(out / "plan.json", [
        {"folder": r.folder, "reading": r.reading.name, "part": r.part, "rescored_from": r.rescored_from,
         "options": {k: v for k, v in r.reading.options.items()},
         "status": "ok" if any((out / r.folder).glob("table_6_*.csv")) else "not run"} for r in runs])
    return tables


def _fruit_config() -> type:
    from itl.experiments.protocols.fruit import FruitConfig

    return FruitConfig


def plan_text(runs: Sequence[PlannedRun]) -> str:
    """The plan for people: folder and the reading's flags (or the folder it rescores)."""
    lines = []
    for r in runs:
        own = {f.name for f in fields(RearrangementConfig if r.part == "rearrangement" else _fruit_config())}
        how = f"rescored from {r.rescored_from}" if r.rescored_from else Reading(
            r.reading.name, {k: v for k, v in r.reading.options.items() if k in own}).flags()
        where = " (priors default, optimistic, pessimistic)" if r.part == "rearrangement" and not r.rescored_from else ""
        lines.append(f"{r.folder:<44} {how}{where}")
    return "\n".join(lines)


def reproduce_plan(out: str | Path, rearrangement: RearrangementConfig, fruit: Any,
                   readings: Sequence[Reading] | None = None, executor: Executor | None = None,
                   progress: bool = True) -> dict[str, pd.DataFrame]:
    """The chapter under every reading of ``readings`` (default: :func:`default_plan`, what ``itl reproduce
    chapter-6 --out DIR`` runs)."""
    runs = default_plan() if readings is None else plan(readings)
    execute(runs, rearrangement, fruit, out, executor=executor, progress=progress)
    return assemble(runs, out)


def default_plan() -> list[PlannedRun]:
    """The plan ``itl reproduce chapter-6`` runs by default (:data:`DEFAULT_PLAN`)."""
    by_name = {r.name: r for r in READINGS}
    return plan([by_name[n] for n in DEFAULT_PLAN], parts_of=DEFAULT_PLAN)
