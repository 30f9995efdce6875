"""End-to-end runs of the reference-resolution experiment: determinism, resume, outputs."""

import json

import pandas as pd
import pytest

import itl.experiments.protocols.resolution as resolution
from itl.cli import main
from itl.errors import ItlError
from itl.experiments.protocols.resolution import ResolutionConfig
from itl.experiments.run.runner import run_experiment

CFG = ResolutionConfig(runs=3, tasks=6, tasks_per_scene=2, objects=(4, 5), scenes="synthetic", seed=11)


def test_same_seed_same_csv(tmp_path):
    a = run_experiment(CFG, tmp_path / "a", progress=False)
    run_experiment(CFG, tmp_path / "b", progress=False)
    assert (tmp_path / "a" / "results.csv").read_bytes() == (tmp_path / "b" / "results.csv").read_bytes()  # exact: same machine, same arithmetic: the contract's byte-identity
    assert len(a) == CFG.runs * CFG.tasks * len(CFG.agents)
    assert set(a.columns) >= {"run", "agent", "task", "scene", "instruction", "predicted", "truth", "reward",
                              "f1", "cum_reward", "mean_f1"}
    for (_, _), g in a.groupby(["run", "agent"]):
        g = g.sort_values("task")
        assert g["cum_reward"].tolist() == g["reward"].cumsum().tolist()
        assert g["mean_f1"].tolist() == pytest.approx(g["f1"].expanding().mean().tolist(), abs=1e-12)
    stats = pd.read_csv(tmp_path / "a" / "stats.csv")
    assert list(stats.columns) == ["a_referent", "task_theory", "support_fallback", "comparison", "metric", "p_value", "mean_difference"]
    assert (tmp_path / "a" / "curves.png").stat().st_size > 10_000
    traces = (tmp_path / "a" / "traces.txt").read_text()
    assert traces.count("Teacher: Show me") == CFG.runs * CFG.tasks * len(CFG.agents)
    assert "Learner: I think you are asking for this. (points to" in traces


def test_other_seed_other_csv(tmp_path):
    run_experiment(CFG, tmp_path / "a", progress=False)
    run_experiment(ResolutionConfig(**{**CFG.to_dict(), "objects": (4, 5), "agents": ("sem", "base"), "seed": 12}),
                   tmp_path / "b", progress=False)
    assert (tmp_path / "a" / "results.csv").read_bytes() != (tmp_path / "b" / "results.csv").read_bytes()  # exact: two different experiments on one machine differ in their bytes


def test_resume_after_interruption_gives_same_csv(tmp_path, monkeypatch):
    run_experiment(CFG, tmp_path / "full", progress=False)
    calls = []
    real = resolution.run_once

    def crashing(config, run, **kw):
        calls.append(run)
        if run == 2:
            raise KeyboardInterrupt
        return real(config, run, **kw)

    monkeypatch.setattr(resolution, "run_once", crashing)
    with pytest.raises(KeyboardInterrupt):
        run_experiment(CFG, tmp_path / "resumed", progress=False)
    assert not (tmp_path / "resumed" / "results.csv").exists()
    assert sorted(p.name for p in (tmp_path / "resumed" / "runs").glob("*.csv")) == ["run_000.csv", "run_001.csv"]
    calls.clear()
    monkeypatch.setattr(resolution, "run_once", lambda config, run, **kw: (calls.append(run), real(config, run, **kw))[1])
    run_experiment(CFG, tmp_path / "resumed", progress=False)
    assert calls == [2]  # finished runs are not redone
    assert (tmp_path / "resumed" / "results.csv").read_bytes() == (tmp_path / "full" / "results.csv").read_bytes()  # exact: same machine, same arithmetic: the contract's byte-identity


def test_resume_refuses_other_settings(tmp_path):
    run_experiment(CFG, tmp_path / "x", progress=False)
    other = ResolutionConfig(**{**CFG.to_dict(), "objects": (4, 5), "agents": ("sem", "base"), "tasks": 8})
    with pytest.raises(ItlError, match="tasks"):
        run_experiment(other, tmp_path / "x", progress=False)
    assert json.loads((tmp_path / "x" / "config.json").read_text())["tasks"] == CFG.tasks


def test_parallel_workers_match_serial(tmp_path):
    run_experiment(CFG, tmp_path / "serial", progress=False)
    run_experiment(CFG, tmp_path / "parallel", workers=2, progress=False)
    assert (tmp_path / "serial" / "results.csv").read_bytes() == (tmp_path / "parallel" / "results.csv").read_bytes()  # exact: same machine, same arithmetic: the contract's byte-identity


def test_cli_experiment_and_errors(tmp_path, capsys):
    out = tmp_path / "cli"
    rc = main(["experiment", "resolution", "--scenes", "synthetic", "--runs", "1", "--tasks", "4", "--objects", "4-5",
               "--out", str(out), "--no-progress"])
    assert rc == 0 and (out / "results.csv").exists()
    assert main(["experiment", "resolution", "--objects", "8-4", "--out", str(tmp_path / "bad")]) == 1
    err = capsys.readouterr().err
    assert "objects range 8-4" in err and "Traceback" not in err
    assert main(["experiment", "resolution", "--agents", "sem,robot", "--out", str(tmp_path / "bad2")]) == 1
    assert "unknown agents ['robot']" in capsys.readouterr().err


def test_simulated_short_run_is_deterministic(tmp_path):
    cfg = ResolutionConfig(runs=1, tasks=4, tasks_per_scene=2, objects=(4, 5), seed=3)
    run_experiment(cfg, tmp_path / "a", progress=False)
    run_experiment(cfg, tmp_path / "b", progress=False)
    a = (tmp_path / "a" / "results.csv").read_bytes()
    assert a == (tmp_path / "b" / "results.csv").read_bytes()  # exact: same machine, same arithmetic: the contract's byte-identity
    assert len(pd.read_csv(tmp_path / "a" / "results.csv")) == 8
