"""Wall and CPU time: the chapter commands' closing line and each result folder's timing.json."""

from __future__ import annotations

import json

from itl.experiments.report.clock import Clock, duration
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


def test_timings_table_lists_every_folder_and_the_total(tmp_path, capsys) -> None:
    import pytest

    from itl.cli import main
    from itl.errors import ItlError
    from itl.experiments.report.timings import timings, timings_markdown

    for folder, wall, cpu in (("chapter4/readings/thesis", 95.9, 180.2), ("chapter5/code/theta_train", 1188.0, None)):
        (tmp_path / folder).mkdir(parents=True)
        data = {"runs_done": 5, "workers": 2, "seconds": wall, **({"cpu_seconds": cpu} if cpu else {})}
        (tmp_path / folder / "timing.json").write_text(json.dumps(data))
    table = timings(tmp_path)
    assert table["folder"].tolist() == ["chapter4/readings/thesis", "chapter5/code/theta_train"]
    assert table["cpu_s"].isna().tolist() == [False, True]
    md = timings_markdown(table).splitlines()
    assert md[2] == "| `chapter4/readings/thesis` | 5 | 1 min 36 s | 3 min 00 s |"
    assert md[-1] == "| all 2 folders | | 21 min 24 s | - |"
    assert main(["reproduce", "timings", "--out", str(tmp_path), "--format", "csv"]) == 0
    assert capsys.readouterr().out.splitlines()[0] == "folder,runs_done,workers,wall_s,cpu_s"
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "timing.json").write_text("{")
    with pytest.raises(ItlError, match="broken/timing.json: not a timing file"):
        timings(tmp_path)
    (tmp_path / "empty").mkdir()
    with pytest.raises(ItlError, match="no timing.json under it"):
        timings(tmp_path / "empty")
