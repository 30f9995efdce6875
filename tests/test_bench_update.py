"""``itl bench update``: the whole-Update benchmark answers as ProbLog does on the updated program."""

from __future__ import annotations

import pytest

from itl.benchmarking.update import bench_update, cases, format_rows
from itl.cli import main


def test_the_updated_belief_agrees_with_problog() -> None:
    row = bench_update("exactly", 4, repeats=1, cap=60.0)
    assert row["problog_status"] == "ok" and row["max_abs_diff"] <= 1e-12
    assert row["utterances"] >= 1 and row["symbols"] == 13 and row["delta"] == 5
    assert format_rows([row]).splitlines()[1].startswith("exactly           4       13")


def test_the_utterances_are_updates_of_the_belief() -> None:
    belief, utterances = cases("exactly", 4)
    before = belief.marginals()
    after = belief.hypothetical(utterances[0]).marginals()
    assert belief.marginals() == before and after != before  # a hypothetical update leaves the belief alone


def test_unknown_workload_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown workload 'nope'"):
        cases("nope", 4)


def test_the_command_prints_one_row_per_workload_and_size(capsys) -> None:
    assert main(["bench", "update", "--objects", "4", "--no-problog"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in out[1:5]] == ["chapter4", "new-symbol", "relational", "exactly"]


def test_the_relational_updates_agree_with_problog() -> None:
    """Large analysed formulas (nested quantifiers, counting): the updated belief answers as ProbLog's pipeline."""
    row = bench_update("relational", 4, repeats=1, cap=60.0)
    assert row["problog_status"] == "ok" and row["max_abs_diff"] <= 1e-12
    assert row["utterances"] >= 1 and row["symbols"] == 13 and row["delta"] == 4


@pytest.mark.parametrize(("argv", "fragment"), [
    (["bench", "update", "--objects", "33"], "--objects 33 is above the limit of 32 objects per scene"),
    (["bench", "update", "--objects", "3"], "update measures scenes of 4 to 32 objects"),
    (["bench", "infer", "--cap", "-1"], "--cap: expected a positive number of seconds"),
    (["bench", "decision", "--cap", "nan"], "--cap: expected a positive number of seconds"),
    (["bench", "decision", "--repeats", "0"], "--repeats must be at least 1, got 0"),
    (["bench", "engine", "--mem-cap", "-2"], "--mem-cap: expected a non-negative number"),
    (["bench", "engine", "--objects", "8,40"], "--objects 40 is above the limit of 32 objects per scene"),
])
def test_bad_limits_are_one_line_before_any_work(capsys, argv, fragment) -> None:
    assert main(argv) == 1
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1 and fragment in err


def test_an_interrupted_capped_run_leaves_no_child(tmp_path) -> None:
    """Ctrl-C while a benchmark's subprocess runs (in its own session, so the terminal's signal does not
    reach it): the child's process group is killed before the interrupt goes on."""
    import os
    import signal
    import time

    from itl.benchmarking.sandbox import run_capped

    pid_file = tmp_path / "pid"

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGALRM, interrupt)
    signal.setitimer(signal.ITIMER_REAL, 1.0)
    try:
        with pytest.raises(KeyboardInterrupt):
            run_capped(["sh", "-c", f"echo $$ > {pid_file}; exec sleep 30"], cap=60.0, mem_gib=None)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    pid = int(pid_file.read_text())
    for _ in range(50):  # the reaper thread collects the killed child
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.1)
    else:
        raise AssertionError(f"child {pid} still running after the interrupt")


def test_the_decision_bench_times_as_many_decisions_as_asked(capsys) -> None:
    import json

    assert main(["bench", "decision", "--objects", "4", "--no-problog", "--repeats", "2", "--format", "json"]) == 0
    (row,) = json.loads(capsys.readouterr().out)
    assert row["objects"] == 4 and row["repeats"] == 2 and 0 < row["min_s"] <= row["median_s"]


def test_the_engine_share_is_the_updates_own_conjunction() -> None:
    """What the first-Update column times apart is the Update's engine work: its marginals are the labels the
    hypothetical belief takes for its scene, bit for bit, and the belief it ran on is left unchanged."""
    import numpy as np

    from itl.benchmarking.update import engine_update

    belief, utterances = cases("chapter4", 4)
    before = belief.marginals()
    for f in utterances:
        labels = belief.hypothetical(f, source="test")._s.memory.scene_y
        engine = np.clip(list(engine_update(belief, f).values()), 0.0, 1.0).reshape(labels.shape)
        assert engine.tobytes() == labels.tobytes()
    assert belief.marginals() == before


def test_a_row_reports_the_first_update_and_its_engine_share() -> None:
    row = bench_update("chapter4", 4, repeats=1, problog=False)
    assert 0 < row["first_engine_median_ms"] and 0 < row["first_median_ms"]
    assert f"{row['first_median_ms']:>14.1f} (" in format_rows([row]).splitlines()[1]


def test_the_new_symbol_workload_recompiles_and_agrees_with_problog() -> None:
    """Every utterance of ``new-symbol`` brings a word the belief does not know: the Update adds it (a new
    theory, so no engine-alone time), and the updated program answers as ProbLog's pipeline does."""
    belief, utterances = cases("new-symbol", 4)
    for f in utterances:
        assert len(belief.hypothetical(f, source="test").vocabulary) == len(belief.vocabulary) + 1
    row = bench_update("new-symbol", 4, repeats=1, cap=60.0)
    assert row["first_engine_median_ms"] is None and row["utterances"] >= 1
    assert row["problog_status"] == "ok" and row["max_abs_diff"] <= 1e-12
    assert format_rows([row]).splitlines()[1].split()[:3] == ["new-symbol", "4", "13"]
