"""Table 6.4: per agent cR, mF1 and attempts per task beside the thesis's, each row's finding checked."""

from __future__ import annotations

import pandas as pd
import pytest

from itl.experiments.protocols.fruit import FINDINGS_6_4, table_6_4


def frame(values: dict[str, list[tuple[float, float, list[int]]]]) -> pd.DataFrame:
    """Results of two tasks per run: per agent and run (final cR, final mF1, corrections per task)."""
    rows = []
    for agent, runs in values.items():
        for run, (cr, mf1, corrections) in enumerate(runs):
            for task, c in enumerate(corrections):
                last = task == len(corrections) - 1
                rows.append({"run": run, "agent": agent, "task": task, "attempts": c,
                             "cum_reward": cr if last else 0.0, "mean_f1": mf1 if last else 0.0})
    return pd.DataFrame(rows)


def cell(table: pd.DataFrame, agent: str, metric: str) -> pd.Series:
    return table[(table["agent"] == agent) & (table["metric"] == metric)].iloc[0]


def test_by_hand_sem_apart_mf1_overlapping_corr_three_attempts() -> None:
    results = frame({"corr": [(-4.0, 0.5, [2, 2]), (-3.0, 0.6, [2, 2])],
                     "base": [(-3.0, 0.5, [0, 1]), (-2.0, 0.5, [1, 0])],
                     "sem": [(1.0, 0.5, [0, 0]), (1.0, 0.6, [0, 0])]})
    t = table_6_4(results, "eig")
    assert list(t["agent"].unique()) == ["corr", "base", "sem"] and len(t) == 9
    c = cell(t, "corr", "attempts")  # corrections + 1 = 3 in every task
    # within 2.5-3.5 the value is the calibration target of --confusion, so the table says calibrated, not a match
    assert (c["mean"], c["ci95"], c["thesis_mean"], c["finding_matched"]) == (3.0, 0.0, 3.0, "calibrated")  # exact: counts
    assert c["finding"] == FINDINGS_6_4["attempts"] and cell(t, "sem", "attempts")["finding_matched"] == ""
    # cR: sem's two runs both 1.0 (CI 0), base's [-3, -2]: mean -2.5, half 12.706 * 0.5 = 6.35 -> reaches 3.85
    half = 12.706204736174694 * 0.5
    assert cell(t, "base", "cR")["ci95"] == pytest.approx(half, rel=1e-12)
    assert not cell(t, "sem", "cR")["finding_matched"] and not cell(t, "base", "cR")["finding_matched"]
    assert cell(t, "sem", "mF1")["mean"] == pytest.approx(55.0, abs=1e-12)
    assert all(cell(t, a, "mF1")["finding_matched"] is True for a in ("corr", "base", "sem"))
    assert cell(t, "sem", "cR")["thesis_mean"] == 0.47 and bool(cell(t, "sem", "cR")["thesis_marked"])  # exact: a thesis constant


def test_sem_apart_when_the_intervals_part() -> None:
    results = frame({"corr": [(-4.0, 0.5, [1, 3]), (-4.0, 0.5, [3, 1])],
                     "sem": [(1.0, 0.9, [0, 0]), (1.0, 0.9, [0, 0])]})
    t = table_6_4(results, "eig")
    assert cell(t, "sem", "cR")["finding_matched"] is True and cell(t, "corr", "cR")["finding_matched"] is True
    assert cell(t, "sem", "mF1")["finding_matched"] is False  # 90 % and 50 %, no spread: apart
    assert cell(t, "corr", "attempts")["mean"] == 3.0  # exact: the mean of equal counts


def test_without_sem_no_cr_finding() -> None:
    t = table_6_4(frame({"corr": [(-1.0, 0.5, [5, 5])], "base": [(0.0, 0.5, [0, 0])]}), "never")
    assert cell(t, "corr", "cR")["finding_matched"] == "" and cell(t, "corr", "attempts")["finding_matched"] is False
