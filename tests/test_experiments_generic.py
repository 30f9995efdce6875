"""Generic experiments: protocol registry, sweeps over any field, executors (serial == local processes)."""

from dataclasses import replace

import pandas as pd
import pytest

from itl.cli import main
from itl.errors import ItlError
from itl.experiments.protocols.registry import get_protocol, protocol_names, protocol_of
from itl.experiments.protocols.resolution import RESULT_COLUMNS, ResolutionConfig
from itl.experiments.run.executors import Failure, Job, LocalProcessExecutor, SerialExecutor, execute
from itl.experiments.run.runner import run_experiment
from itl.experiments.run.sweeps import parse_sweep, run_sweep

CFG = ResolutionConfig(runs=2, tasks=4, tasks_per_scene=2, objects=(4, 5), scenes="synthetic", seed=2)


def test_registry_knows_resolution():
    proto = get_protocol("resolution")
    assert "resolution" in protocol_names() and protocol_of(CFG) is proto
    assert proto.columns == tuple(RESULT_COLUMNS) and proto.units(CFG) == CFG.tasks * len(CFG.agents)
    with pytest.raises(ItlError, match="unknown protocol"):
        get_protocol("juggling")


def _collect(executor, jobs):
    done = {}
    failures = executor.run(jobs, lambda job, out: done.__setitem__(job.run, out))
    return done, failures


def test_serial_and_local_processes_give_the_same_runs():
    jobs = [Job("resolution", CFG.to_dict(), r) for r in range(CFG.runs)]
    serial, f1 = _collect(SerialExecutor(), jobs)
    local, f2 = _collect(LocalProcessExecutor(2), jobs)
    assert f1 == f2 == [] and sorted(serial) == sorted(local) == [0, 1]
    for r in serial:
        pd.testing.assert_frame_equal(serial[r].frame, local[r].frame)
        assert serial[r].trace == local[r].trace
        direct = execute(jobs[r])
        assert direct.frame.to_csv() == serial[r].frame.to_csv()


def test_failures_are_reported_and_other_runs_continue():
    bad = {**CFG.to_dict(), "objects": [5, 4]}
    jobs = [Job("resolution", bad, 0), Job("resolution", CFG.to_dict(), 1)]
    done, failures = _collect(SerialExecutor(), jobs)
    assert list(done) == [1]
    assert len(failures) == 1 and isinstance(failures[0], Failure) and failures[0].job == jobs[0]
    assert "objects range 5-4" in failures[0].message


def test_sweep_over_an_arbitrary_field(tmp_path):
    assert parse_sweep(ResolutionConfig, "tau=0.5,0.8") == ("tau", "tau", [0.5, 0.8])
    assert parse_sweep(ResolutionConfig, "objects=4-5,6-7")[2] == [(4, 5), (6, 7)]
    assert parse_sweep(ResolutionConfig, "tasks-per-scene") == ("tasks-per-scene", "tasks_per_scene", [1, 2, 3])
    with pytest.raises(ItlError, match="not a sweepable setting"):
        parse_sweep(ResolutionConfig, "colour=1,2")
    with pytest.raises(ItlError, match="not a valid float"):
        parse_sweep(ResolutionConfig, "tau=low")
    table = run_sweep(CFG, "tau=0.5,0.8", tmp_path / "sw", progress=False)
    assert list(table["setting"].unique()) == ["tau=0.5", "tau=0.8"]
    assert set(table["comparison"]) == {"sem-base"} and set(table["metric"]) == {"cum_reward", "mean_f1"}
    for v in (0.5, 0.8):  # each setting is exactly the experiment with that field replaced
        alone = run_experiment(replace(CFG, tau=v), tmp_path / f"alone_{v}", progress=False)
        assert (tmp_path / "sw" / f"tau_{v}" / "results.csv").read_bytes() == (  # exact: same machine, same arithmetic: the contract's byte-identity
            tmp_path / f"alone_{v}" / "results.csv").read_bytes()
        assert len(alone) == CFG.runs * CFG.tasks * 2
    assert (tmp_path / "sw" / "differences.png").exists()


def test_any_agent_pairs_are_compared(tmp_path):
    cfg = replace(CFG, runs=2, agents=("sem", "base", "mix2"))
    run_experiment(cfg, tmp_path / "x", progress=False, pairs=[("mix2", "base")])
    stats = pd.read_csv(tmp_path / "x" / "stats.csv")
    assert set(stats["comparison"]) == {"mix2-base"}
    with pytest.raises(ItlError, match="do not run: corr"):
        run_experiment(cfg, tmp_path / "y", progress=False, pairs=[("sem", "corr")])


def test_cli_generic_sweep_and_bad_field(tmp_path, capsys):
    rc = main(["experiment", "resolution", "--scenes", "synthetic", "--runs", "2", "--tasks", "2", "--objects", "4-4",
               "--sweep", "quantifier_prob=0.2,0.9", "--out", str(tmp_path / "s"), "--no-progress"])
    assert rc == 0 and (tmp_path / "s" / "sweep.csv").exists()
    assert main(["experiment", "resolution", "--sweep", "nope=1", "--out", str(tmp_path / "b")]) == 1
    err = capsys.readouterr().err
    assert "not a sweepable setting" in err and "Traceback" not in err
