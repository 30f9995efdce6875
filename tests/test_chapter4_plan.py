"""``itl reproduce chapter-4``: the plan as data, readings reaching the config, the sweep-holds rule, assembly."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pandas as pd
import pytest

from itl.cli import main
from itl.errors import ItlError
from itl.experiments.protocols.resolution import RESULT_COLUMNS, ResolutionConfig
from itl.experiments.run.runner import run_experiment
from itl.experiments.thesis import chapter4 as c4


def test_sweep_holds_maps_to_tasks_and_scenes() -> None:
    assert c4.sweep_overrides("tasks-per-scene", 3, "tasks") == {"tasks_per_scene": 3, "tasks": 60}
    assert c4.sweep_overrides("tasks-per-scene", 3, "scenes") == {"tasks_per_scene": 3, "tasks": 90}
    assert c4.sweep_overrides("tasks-per-scene", 1, "scenes") == {"tasks_per_scene": 1, "tasks": 30}
    assert c4.sweep_overrides("tasks-per-scene", 2, "scenes") == {"tasks_per_scene": 2, "tasks": 60}  # = default
    assert c4.sweep_overrides("objects", (4, 6), "scenes") == {"objects": (4, 6)}
    for holds in c4.SWEEP_HOLDS:
        for v in (1, 2, 3):
            o = c4.sweep_overrides("tasks-per-scene", v, holds)
            scenes = -(-o["tasks"] // v)
            assert (o["tasks"] == 60) if holds == "tasks" else (scenes == 30)
    with pytest.raises(ItlError, match="sweep-holds"):
        c4.sweep_overrides("tasks-per-scene", 2, "runs")
    with pytest.raises(ItlError, match="unknown sweep"):
        c4.sweep_overrides("colours", 2)


def test_plan_lists_every_run_once_and_shares_the_default_setting() -> None:
    runs = c4.plan()
    mains = [r for r in runs if r.sweep is None]
    assert [r.reading.name for r in mains] == [
        "thesis", "previous", "previous+a-referent=set", "previous+task-theory=stored",
        "previous+support-fallback=random", "thesis+a-referent=member", "thesis+task-theory=hypothetical",
        "thesis+support-fallback=first", "thesis+feature-noise=0.1", "thesis+featurizer=learned"]
    assert c4.THESIS.options == {"a_referent": "set", "task_theory": "stored", "support_fallback": "random"}
    assert c4.PREVIOUS.options == {"a_referent": "member", "task_theory": "hypothetical", "support_fallback": "first"}
    for r, start, to in [(r, c4.PREVIOUS_OPTIONS, c4.THESIS_OPTIONS) for r in mains[2:5]] + [
            (r, c4.THESIS_OPTIONS, c4.PREVIOUS_OPTIONS) for r in mains[5:8]]:  # exactly one option changed
        diff = {k for k in c4.OPTIONS if r.reading.options[k] != start[k]}
        assert len(diff) == 1 and all(r.reading.options[k] == to[k] for k in diff)
    assert dict(mains[8].reading.options) == {**c4.THESIS_OPTIONS, "feature_noise": c4.NOISE}
    assert dict(mains[9].reading.options) == {**c4.THESIS_OPTIONS, "featurizer": "learned"}
    assert len({r.reading.name for r in mains}) == len(mains) == 10
    beyond = [r for r in runs if r.extension]
    assert [(r.folder, r.reading.name, dict(r.overrides), r.setting, r.sweep) for r in beyond] == [
        ("sweeps/thesis/objects/objects_14-16", "thesis", {"objects": (14, 16)}, "objects=14-16", "objects"),
        ("sweeps/thesis/objects/objects_28-32", "thesis", {"objects": (28, 32)}, "objects=28-32", "objects")]
    assert runs[-2:] == beyond and not any(r.extension for r in c4.plan(sweeps=("quantifier-prob",)))
    assert not any(r.extension for r in c4.plan(sweep_readings=(c4.PREVIOUS,)))  # the thesis reading's sweep only
    sweeps = [r for r in runs if r.sweep and not r.extension]
    noisy = "thesis+feature-noise=0.1"
    assert len(sweeps) == 3 * 9 and [r.reading.name for r in sweeps] == ["thesis"] * 9 + ["previous"] * 9 + [noisy] * 9
    for name in ("thesis", "previous", noisy):
        shared = [r for r in sweeps if r.folder == f"readings/{name}"]
        assert [r.setting for r in shared] == ["tasks_per_scene=2", "objects=6-8", "quantifier_prob=0.7"]
        assert all(r.reading.name == name for r in shared)
    assert len({r.folder for r in runs}) == 10 + 3 * 6 + 2
    short = c4.plan(sweeps=("tasks-per-scene",), holds="scenes", base=ResolutionConfig(tasks=8, tasks_per_scene=2))
    assert [dict(r.overrides)["tasks"] for r in short if r.sweep] == [4, 8, 12] * 3  # 4 scenes held


def test_each_runs_reading_and_overrides_reach_its_config() -> None:
    base = ResolutionConfig(runs=3, tasks=12, seed=4, feature_noise=0.1)
    for run in c4.plan(base=base):
        cfg = c4.to_config(run, base)
        assert all(getattr(cfg, k) == v for k, v in {**run.reading.options, **run.overrides}.items())
        assert set(c4.OPTIONS) <= set(run.reading.options)
        untouched = {"runs", "seed", "scenes"} | ({"tasks", "feature_noise"} - set(run.overrides)
                                                  - set(run.reading.options))
        assert all(getattr(cfg, k) == getattr(base, k) for k in untouched)
    # a reading's options override whatever reading the base config carries
    previous = next(r for r in c4.plan(sweeps=()) if r.reading.name == "previous")
    cfg = c4.to_config(previous, dataclasses.replace(base, a_referent="set", support_fallback="random"))
    assert (cfg.a_referent, cfg.task_theory, cfg.support_fallback) == ("member", "hypothetical", "first")


def _fake_results(config: ResolutionConfig) -> pd.DataFrame:
    rng = np.random.default_rng(config.seed + config.tasks_per_scene)
    rows = []
    for run in range(config.runs):
        for agent, shift in (("sem", 0.2), ("base", 0.0)):
            f1 = np.clip(0.5 + shift + rng.normal(0, 0.1, config.tasks), 0, 1)
            rew = np.where(rng.random(config.tasks) < 0.5 + shift, 1, -1)
            for t in range(config.tasks):
                rows.append({"run": run, "agent": agent, "task": t, "scene": 0, "instruction": "", "quantifier": "",
                             "predicted": "", "truth": "", "correct": int(rew[t] > 0), "reward": int(rew[t]),
                             "f1": f1[t], "cum_reward": float(rew[: t + 1].sum()),
                             "mean_f1": float(f1[: t + 1].mean()), "vocabulary": 0})
    return pd.DataFrame(rows, columns=RESULT_COLUMNS)


def test_execute_runs_every_folder_once_and_assembles(tmp_path) -> None:
    seen: list[tuple[str, ResolutionConfig, object]] = []
    executor = object()  # passed through untouched to the runner

    def fake_runner(config, folder, ex, progress):
        seen.append((str(folder.relative_to(tmp_path)), config, ex))
        folder.mkdir(parents=True, exist_ok=True)
        _fake_results(config).to_csv(folder / "results.csv", index=False)

    base = ResolutionConfig(runs=3, tasks=12)
    runs = c4.plan(base=base)
    done = c4.execute(runs, base, tmp_path, executor=executor, progress=False, runner=fake_runner)
    folders = list(dict.fromkeys(r.folder for r in runs))
    assert done == folders and [f for f, _, _ in seen] == folders  # plan order, each folder once
    assert all(ex is executor for _, _, ex in seen)
    by_folder = {r.folder: r for r in runs}
    for folder, config, _ in seen:
        assert config == c4.to_config(by_folder[folder], base)

    (tmp_path / "sweeps/previous/objects/objects_4-6/results.csv").unlink()  # one folder unfinished
    tables = c4.assemble(runs, tmp_path)
    t43 = pd.read_csv(tmp_path / "table_4_3.csv", keep_default_na=False)
    assert list(dict.fromkeys(t43.reading)) == [r.name for r in c4.READINGS]
    assert (t43.status == "ok").all() and len(t43) == 4 * len(c4.READINGS)
    assert {"thesis_p", "p_value", "p_value_final", "significant", "finding_matched"} <= set(t43.columns)
    t44 = tables["table_4_4"]
    assert list(dict.fromkeys(t44.reading)) == ["thesis", "previous", "thesis+feature-noise=0.1"]
    assert (t44[t44.reading == "thesis"].status == "ok").all()
    beyond = t44[t44.finding == c4.EXTENSION_FINDING]  # the last rows: ours only, no thesis value
    assert list(beyond.setting) == ["objects=14-16"] * 2 + ["objects=28-32"] * 2 and list(beyond.index) == list(t44.index[-4:])
    assert (beyond.reading == "thesis").all() and beyond.thesis_p.isna().all() and (beyond.status == "ok").all()
    assert not (t44.finding.iloc[:-4] == c4.EXTENSION_FINDING).any()
    assert (tmp_path / "differences_objects_extension.png").is_file()
    missing = t44[t44.status != "ok"]
    assert set(missing.reading) == {"previous"} and set(missing.status) == {"not run: objects=4-6"}
    assert len(missing) == 2  # its cR and mF1 cells
    plan = json.loads((tmp_path / "plan.json").read_text())
    assert [p["status"] for p in plan if p["status"] != "ok"] == ["not run"]
    assert [p["setting"] for p in plan if p.get("extension")] == ["objects=14-16", "objects=28-32"]
    for name in ("curves", "differences_objects", "differences_tasks-per-scene", "differences_quantifier-prob"):
        for suffix in ("", "_previous", "_thesis_feature-noise0.1"):
            assert (tmp_path / f"{name}{suffix}.png").is_file()
    readings = pd.read_csv(tmp_path / "readings.csv", keep_default_na=False)
    assert len(readings) == 2 * len(c4.READINGS) and (readings.status == "ok").all()
    row = readings.set_index(["reading", "metric"]).loc[("thesis+task-theory=hypothetical", "mF1")]
    assert (row.a_referent, row.task_theory, row.support_fallback) == ("set", "hypothetical", "random")
    noisy = readings.set_index(["reading", "metric"]).loc[("thesis+feature-noise=0.1", "cR")]
    assert (noisy.task_theory, float(noisy.feature_noise)) == ("stored", c4.NOISE)


def test_execute_with_the_real_runner(tmp_path) -> None:
    from itl.experiments.run.executors import SerialExecutor

    base = ResolutionConfig(runs=1, tasks=2, objects=(4, 4), scenes="synthetic")
    runs = c4.plan([c4.PREVIOUS], sweeps=(), sweep_readings=())
    assert c4.execute(runs, base, tmp_path, executor=SerialExecutor(), progress=False) == ["readings/previous"]
    config = json.loads((tmp_path / "readings/previous/config.json").read_text())
    assert {k: config[k] for k in c4.OPTIONS} == c4.PREVIOUS_OPTIONS
    tables = c4.assemble(runs, tmp_path)
    assert tables["table_4_3"].status.eq("ok").all()
    assert tables["readings"].feature_noise.tolist() == [0.0, 0.0]  # exact: configured, read from the folder's config.json


def test_cli_errors_are_one_line(tmp_path, capsys) -> None:
    assert main(["reproduce", "chapter-4"]) == 1
    assert "needs --out" in capsys.readouterr().err
    assert main(["reproduce", "chapter-4", "--out", str(tmp_path), "--readings", "mine"]) == 1
    assert "unknown reading mine" in capsys.readouterr().err
    assert main(["reproduce", "chapter-4", "--out", str(tmp_path), "--sweep-readings", "thesis,mine"]) == 1
    assert "unknown reading mine" in capsys.readouterr().err
    assert main(["reproduce", "chapter-4", "--out", str(tmp_path), "--workers", "0"]) == 1
    assert "--workers" in capsys.readouterr().err
    assert main(["reproduce", "chapter-4", "--plan", "--no-sweeps"]) == 0
    assert "readings/previous+support-fallback=random" in capsys.readouterr().out


def test_rerun_with_another_reading_into_the_same_folder_is_refused(tmp_path) -> None:
    cfg = ResolutionConfig(runs=1, tasks=2, objects=(4, 4), scenes="synthetic", support_fallback="first")
    run_experiment(cfg, tmp_path, progress=False)
    assert json.loads((tmp_path / "config.json").read_text())["support_fallback"] == "first"
    with pytest.raises(ItlError, match="support_fallback"):
        run_experiment(dataclasses.replace(cfg, support_fallback="random"), tmp_path, progress=False)
    with pytest.raises(ItlError, match="feature_noise"):
        run_experiment(dataclasses.replace(cfg, feature_noise=0.1), tmp_path, progress=False)
    # a folder written before the option existed was made with `first`, and resumes only as `first`
    old = json.loads((tmp_path / "config.json").read_text())
    del old["support_fallback"], old["feature_noise"]
    (tmp_path / "config.json").write_text(json.dumps(old))
    run_experiment(cfg, tmp_path, progress=False)
    with pytest.raises(ItlError, match="support_fallback"):
        run_experiment(dataclasses.replace(cfg, support_fallback="random"), tmp_path, progress=False)
