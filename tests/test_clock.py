"""Wall and CPU time: the chapter commands' closing line and each result folder's timing.json."""

from __future__ import annotations

import json

from itl.experiments.run.clock import Clock, duration
from itl.experiments.run.executors import Job, execute


def test_duration_reads_like_a_person_writes_it() -> None:
    assert duration(12.4) == "12 s"
    assert duration(245) == "4 min 05 s"
    assert duration(3723) == "1 h 02 min 03 s"


def test_clock_counts_the_cpu_this_process_spends() -> None:
    clock = Clock()
    total = sum(i * i for i in range(2_000_000))  # busy work the CPU clock must see
    assert total > 0 and clock.cpu > 0.0 and clock.wall > 0.0
    assert "CPU time" in clock.text() and "this process and its workers" in clock.text()
    assert "driver only" in Clock(driver_only=True).text()


def test_a_job_reports_its_cpu_time_and_the_folder_records_it(tmp_path) -> None:
    from itl.experiments.protocols.resolution import ResolutionConfig
    from itl.experiments.run.runner import run_experiment

    config = ResolutionConfig(runs=1, tasks=2, tasks_per_scene=1, objects=(3, 4), scenes="synthetic", seed=5)
    out = execute(Job("resolution", config.to_dict(), 0))
    assert out.cpu_seconds > 0.0
    run_experiment(config, tmp_path / "exp", progress=False)
    timing = json.loads((tmp_path / "exp" / "timing.json").read_text())
    assert timing["cpu_seconds"] > 0.0 and timing["runs_done"] == 1
