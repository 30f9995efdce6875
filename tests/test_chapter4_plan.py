"""``itl reproduce chapter-4``: the plan as data, the option gate, the sweep-holds rule, assembly."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pandas as pd
import pytest

from itl.cli import main
from itl.errors import ItlError
from itl.experiments import chapter4 as c4
from itl.experiments.resolution import RESULT_COLUMNS, ResolutionConfig
from itl.experiments.runner import run_experiment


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
    assert [r.reading.name for r in mains] == ["thesis", "previous", "previous+a-referent=set",
                                               "previous+task-theory=stored", "previous+support-fallback=random"]
    for r in mains[2:]:  # each differs from the previous reading in exactly one option
        diff = {k for k in c4.OPTIONS if r.reading.options[k] != c4.PREVIOUS_OPTIONS[k]}
        assert len(diff) == 1 and all(r.reading.options[k] == c4.THESIS_OPTIONS[k] for k in diff)
    sweeps = [r for r in runs if r.sweep]
    assert len(sweeps) == 9 and {r.reading.name for r in sweeps} == {"thesis"}
    shared = [r for r in sweeps if r.folder == "readings/thesis"]
    assert [r.setting for r in shared] == ["tasks_per_scene=2", "objects=6-8", "quantifier_prob=0.7"]
    assert len({r.folder for r in runs}) == 5 + 6
    short = c4.plan(sweeps=("tasks-per-scene",), holds="scenes", base=ResolutionConfig(tasks=8, tasks_per_scene=2))
    assert [dict(r.overrides)["tasks"] for r in short if r.sweep] == [4, 8, 12]  # 4 scenes held


def test_options_the_code_lacks_are_refused_when_run_and_used_once_they_exist(monkeypatch) -> None:
    base = ResolutionConfig()
    thesis_run, previous_run, fallback_run = c4.plan(sweeps=())[:2] + [c4.plan(sweeps=())[4]]
    with pytest.raises(c4.OptionNotAvailable, match="a-referent set is not yet available"):
        c4.to_config(thesis_run, base)
    assert c4.to_config(previous_run, base).support_fallback == "first"
    assert c4.to_config(fallback_run, base).support_fallback == "random"

    @dataclasses.dataclass(frozen=True)
    class Future(ResolutionConfig):  # what the new runner's config will carry
        a_referent: str = "set"
        task_theory: str = "stored"

    monkeypatch.setattr(c4, "ResolutionConfig", Future)
    cfg = c4.to_config(thesis_run, Future())
    assert (cfg.a_referent, cfg.task_theory, cfg.support_fallback) == ("set", "stored", "random")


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


def test_execute_skips_unavailable_runs_and_assembles_the_rest(tmp_path) -> None:
    seen: list[tuple[str, ResolutionConfig]] = []

    def fake_runner(config, folder, workers, progress):
        seen.append((str(folder.relative_to(tmp_path)), config))
        folder.mkdir(parents=True)
        _fake_results(config).to_csv(folder / "results.csv", index=False)

    runs = c4.plan(sweep_reading=c4.READINGS[4], base=ResolutionConfig(runs=3, tasks=12))
    skipped = []
    status = c4.execute(runs, ResolutionConfig(runs=3, tasks=12), tmp_path, runner=fake_runner,
                        on_skip=lambda r, why: skipped.append(r.folder))
    assert skipped == ["readings/thesis", "readings/previous+a-referent=set", "readings/previous+task-theory=stored"]
    assert len(seen) == len({f for f, _ in seen}) == 2 + 6  # each folder run once
    tables = c4.assemble(runs, tmp_path, status)
    t43 = pd.read_csv(tmp_path / "table_4_3.csv", keep_default_na=False)
    assert set(t43.reading) == {r.reading.name for r in runs if r.sweep is None}
    assert (t43[t43.reading == "thesis"].status == "not run: main").all()
    assert (t43[t43.reading == "previous"].status == "ok").all()
    t44 = tables["table_4_4"]
    assert (t44.status == "ok").all() and set(t44.reading) == {"previous+support-fallback=random"}
    plan = json.loads((tmp_path / "plan.json").read_text())
    thesis_entry = next(p for p in plan if p["folder"] == "readings/thesis")
    assert thesis_entry["status"].startswith("not yet available")
    assert (tmp_path / "differences_objects.png").is_file() and not (tmp_path / "curves.png").exists()
    readings = pd.read_csv(tmp_path / "readings.csv", keep_default_na=False)
    assert readings.set_index(["reading", "metric"]).loc[("previous", "mF1"), "status"] == "ok"


def test_cli_errors_are_one_line(tmp_path, capsys) -> None:
    assert main(["reproduce", "chapter-4"]) == 1
    assert "needs --out" in capsys.readouterr().err
    assert main(["reproduce", "chapter-4", "--out", str(tmp_path), "--readings", "mine"]) == 1
    assert "unknown reading mine" in capsys.readouterr().err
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
