"""``itl bench update``: the whole-Update benchmark answers as ProbLog does on the updated program."""

from __future__ import annotations

import pytest

from itl.benchmarking.update import bench_update, cases, format_rows
from itl.cli import main


def test_the_updated_belief_agrees_with_problog() -> None:
    row = bench_update("exactly", 4, repeats=1, cap=60.0)
    assert row["problog_status"] == "ok" and row["max_abs_diff"] <= 1e-12
    assert row["utterances"] >= 1 and row["symbols"] == 13 and row["delta"] == 5
    assert format_rows([row]).splitlines()[1].startswith("exactly         4       13")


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
    assert [line.split()[0] for line in out[1:3]] == ["chapter4", "exactly"]
