"""The Ray executor: the same bytes as the local executors, retry then report, Ctrl-C / SIGTERM, resume.

One local Ray instance (2 CPUs) serves the module; executors made inside it use that session and
leave it running.  Only the SIGTERM test starts its own instance, in a child ``itl`` process.
"""

import dataclasses
import importlib.util
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from itl.cli import main
from itl.cli.executor_options import EXECUTOR_CHOICES
from itl.errors import ItlError
from itl.experiments.protocols.registry import _REGISTRY, register
from itl.experiments.protocols.resolution import ResolutionConfig
from itl.experiments.run import runner
from itl.experiments.run.executor_factory import EXECUTORS, make_executor
from itl.experiments.run.executors import Job, units
from itl.experiments.run.runner import run_experiment

pytestmark = pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="needs the itl[ray] extra")

CFG = ResolutionConfig(runs=4, tasks=4, tasks_per_scene=2, objects=(4, 5), scenes="synthetic", seed=5)
CLI_CFG = ["experiment", "resolution", "--scenes", "synthetic", "--runs", "4", "--tasks", "4", "--tasks-per-scene",
           "2", "--objects", "4-5", "--seed", "5", "--no-progress"]
RAY_DAEMONS = ("raylet", "gcs_server")


def _describe(p: psutil.Process) -> str:
    try:
        return p.name() + " " + " ".join(p.cmdline())
    except psutil.Error:
        return ""


def _ray_processes(root: psutil.Process) -> list[psutil.Process]:
    """The Ray processes among ``root``'s descendants: daemons (programs of the ray package) and
    workers (titled ``ray::...``)."""
    ray_dir = os.path.dirname(importlib.util.find_spec("ray").origin)
    return [p for p in root.children(recursive=True) if ray_dir in _describe(p) or "ray::" in _describe(p)]


@pytest.fixture(scope="module")
def session():
    """A local Ray instance, started and shut down by a RayExecutor; no Ray process outlives it."""
    from itl.experiments.run.ray_executor import RayExecutor

    with RayExecutor(2) as executor:  # imports ray: a local instance on the loopback address
        executor.start()
        ray = executor._ray
        assert [node["NodeManagerAddress"] for node in ray.nodes()] == ["127.0.0.1"]
        yield ray
    assert not ray.is_initialized()
    _, alive = psutil.wait_procs(_ray_processes(psutil.Process()), timeout=15)
    assert alive == []


@pytest.fixture(scope="module")
def clean(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("clean")
    run_experiment(CFG, out, progress=False)
    return out


@pytest.fixture
def faulty():
    from tests import faulty_protocol

    register(faulty_protocol.PROTOCOL)
    yield faulty_protocol
    _REGISTRY.pop(faulty_protocol.NAME, None)


def _same_outputs(a: Path, b: Path) -> None:
    names = ["results.csv", "stats.csv", "traces.txt"] + [f"runs/run_{r:03d}.csv" for r in range(CFG.runs)]
    for name in names:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name  # exact: same machine, same arithmetic: the contract's byte-identity


def _stop_after(monkeypatch, finished: int) -> None:
    """Ctrl-C in the driver right after the ``finished``-th run has been written."""
    real = runner.write_run

    def write_then_interrupt(out, run, output):
        real(out, run, output)
        if len(list((out / "runs").glob("*.csv"))) == finished:
            raise KeyboardInterrupt

    monkeypatch.setattr(runner, "write_run", write_then_interrupt)


def test_ray_writes_the_same_bytes_as_local(tmp_path, session, clean):
    assert main([*CLI_CFG, "--executor", "ray", "--workers", "2", "--out", str(tmp_path / "ray")]) == 0
    _same_outputs(clean, tmp_path / "ray")
    assert session.is_initialized()  # the command used the running session and left it to its owner


def test_reproduce_chapter_4_on_ray_writes_the_same_tables_as_local(tmp_path, session):
    args = ["reproduce", "chapter-4", "--readings", "thesis", "--sweep-readings", "thesis", "--no-sweeps",
            "--runs", "2", "--tasks", "4", "--scenes", "synthetic", "--no-progress"]
    assert main([*args, "--out", str(tmp_path / "local")]) == 0
    assert main([*args, "--executor", "ray", "--workers", "2", "--out", str(tmp_path / "ray")]) == 0
    for name in ("table_4_3.csv", "readings.csv", "readings/thesis/results.csv"):
        assert (tmp_path / "ray" / name).read_bytes() == (tmp_path / "local" / name).read_bytes(), name  # exact: same machine, same arithmetic: the contract's byte-identity


def test_progress_is_reported_per_finished_run(session):
    jobs = [Job("resolution", CFG.to_dict(), r) for r in range(2)]
    done, ticks = [], []
    failures = make_executor(2, "ray").run(jobs, lambda job, output: done.append(job.run), ticks.append)
    assert failures == [] and sorted(done) == [0, 1]
    assert ticks == [units(jobs[0])] * 2 == [CFG.tasks * len(CFG.agents)] * 2


def test_worker_failure_is_retried_then_reported_and_other_runs_land(tmp_path, session, clean, faulty):
    marker = tmp_path / "markers"
    marker.mkdir()
    cfg = faulty.FaultyConfig(**dataclasses.asdict(CFG), fail_once=(0,), fail_while=(2,), marker_dir=str(marker))
    (marker / "broken_2").touch()
    out = tmp_path / "x"
    with pytest.raises(ItlError, match=r"^1 of 4 runs failed .*; run 2: RuntimeError: injected failure in run 2 "
                                       r"\(after 2 attempts\)$"):
        run_experiment(cfg, out, executor=make_executor(2, "ray"), progress=False)

    def attempts(run: int) -> int:
        return len((marker / f"attempts_{run}").read_text().splitlines())

    assert [attempts(r) for r in range(4)] == [2, 1, 2, 1]  # the flaky run 0 landed on its retry
    assert sorted(p.name for p in (out / "runs").glob("*.csv")) == ["run_000.csv", "run_001.csv", "run_003.csv"]
    for r in (0, 1, 3):
        assert (out / "runs" / f"run_{r:03d}.csv").read_bytes() == (clean / "runs" / f"run_{r:03d}.csv").read_bytes()  # exact: same machine, same arithmetic: the contract's byte-identity
    assert not (out / "results.csv").exists()
    (marker / "broken_2").unlink()  # the fault is fixed: a rerun (here with the local executor) resumes
    run_experiment(cfg, out, progress=False)
    assert attempts(2) == 3 and attempts(0) == 2
    _same_outputs(clean, out)


def test_interrupted_local_run_resumes_on_ray(tmp_path, session, clean, monkeypatch):
    _stop_after(monkeypatch, 2)
    with pytest.raises(KeyboardInterrupt):
        run_experiment(CFG, tmp_path / "x", progress=False)
    assert len(list((tmp_path / "x" / "runs").glob("*.csv"))) == 2
    monkeypatch.undo()
    run_experiment(CFG, tmp_path / "x", executor=make_executor(2, "ray"), progress=False)
    _same_outputs(clean, tmp_path / "x")


def test_ctrl_c_cancels_the_ray_tasks_and_the_run_resumes_locally(tmp_path, session, clean, monkeypatch):
    cancelled = []
    real_cancel = session.cancel

    def spy(ref, *, force=False, **kw):
        cancelled.append(force)
        return real_cancel(ref, force=force, **kw)

    monkeypatch.setattr(session, "cancel", spy)
    _stop_after(monkeypatch, 1)
    with pytest.raises(KeyboardInterrupt):
        run_experiment(CFG, tmp_path / "x", executor=make_executor(2, "ray"), progress=False)
    assert cancelled == [True] * (CFG.runs - 1)  # every outstanding task, forcibly
    assert len(list((tmp_path / "x" / "runs").glob("*.csv"))) == 1
    monkeypatch.undo()
    run_experiment(CFG, tmp_path / "x", workers=2, progress=False)
    _same_outputs(clean, tmp_path / "x")


def test_sigterm_shuts_down_the_local_instance(tmp_path):
    """A child ``itl experiment --executor ray`` gets SIGTERM while its tasks run: it exits 143 and
    none of the Ray processes it started (GCS, raylet, workers) survives."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("RAY_ADDRESS")}
    code = "import sys; from itl.cli import main; sys.exit(main(sys.argv[1:]))"
    args = [*CLI_CFG, "--tasks", "200", "--executor", "ray", "--workers", "2", "--out", str(tmp_path / "x")]
    child = subprocess.Popen([sys.executable, "-c", code, *args], env=env, stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)
    try:
        parent = psutil.Process(child.pid)
        deadline = time.monotonic() + 90
        started: list[psutil.Process] = []
        while time.monotonic() < deadline and child.poll() is None:
            started = _ray_processes(parent)
            names = " ".join(map(_describe, started))
            if all(d in names for d in RAY_DAEMONS) and "_execute_task" in names:
                break
            time.sleep(0.2)
        else:
            pytest.fail(f"the Ray tasks never started: {child.stderr.read() if child.poll() is not None else ''}")
        child.send_signal(signal.SIGTERM)
        assert child.wait(timeout=60) == 128 + signal.SIGTERM
        _, alive = psutil.wait_procs(started, timeout=20)
        assert alive == [], [p.name() for p in alive]
        assert "Traceback" not in child.stderr.read()
    finally:
        if child.poll() is None:
            child.kill()


def test_ray_options_and_their_errors(tmp_path, capsys, monkeypatch):
    assert EXECUTOR_CHOICES == EXECUTORS
    assert main([*CLI_CFG, "--ray-address", "auto", "--out", str(tmp_path / "a")]) == 1
    assert capsys.readouterr().err.strip() == "itl experiment: error: --ray-address needs --executor ray"
    for address, message in [("127.0.0.1:1", "cannot reach the Ray cluster at 127.0.0.1:1: Connection refused"),
                             ("head", "--ray-address 'head': expected auto or HOST:PORT")]:
        assert main([*CLI_CFG, "--executor", "ray", "--ray-address", address, "--out", str(tmp_path / "c")]) == 1
        assert capsys.readouterr().err.strip() == f"itl experiment: error: {message}"
        assert not (tmp_path / "c").exists()  # refused before the output folder is made
    monkeypatch.setitem(sys.modules, "ray", None)  # as if the extra were not installed
    assert main([*CLI_CFG, "--executor", "ray", "--out", str(tmp_path / "b")]) == 1
    err = capsys.readouterr().err.strip()
    assert err == "itl experiment: error: --executor ray needs Ray, which is not installed: pip install 'itl[ray]'"
    assert not (tmp_path / "b").exists()
    with pytest.raises(ValueError, match="unknown executor 'dask'"):
        make_executor(2, "dask")
