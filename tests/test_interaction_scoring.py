"""Metrics and statistics on hand-computed cases."""

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from itl.experiments.report.statistics import comparison_table, mean_ci, paired_test
from itl.interaction.scoring import cumulative_reward, running_mean, set_f1


def test_set_f1_hand_cases():
    assert set_f1({"o1"}, {"o1"}) == 1.0  # exact: F1 of small sets, a ratio of small integers
    assert set_f1({"o1"}, {"o2"}) == 0.0  # exact: F1 of small sets, a ratio of small integers
    # TP=1 (o1), FP=1 (o3), FN=1 (o2): 2/(2+1+1)
    assert set_f1({"o1", "o3"}, {"o1", "o2"}) == pytest.approx(0.5, abs=0)
    # TP=2, FP=0, FN=1: 4/5
    assert set_f1({"o1", "o2"}, {"o1", "o2", "o4"}) == pytest.approx(0.8, abs=1e-15)
    assert set_f1(set(), set()) == 1.0  # exact: F1 of small sets, a ratio of small integers
    assert set_f1(set(), {"o1"}) == 0.0  # exact: F1 of small sets, a ratio of small integers


def test_cumulative_reward_and_running_mean():
    assert cumulative_reward([1, -1, -1, 1, 1]).tolist() == [1, 0, -1, 0, 1]
    assert running_mean([1.0, 0.0, 0.5, 0.5]).tolist() == [1.0, 0.5, 0.5, 0.5]  # exact: running means of dyadic values
    assert running_mean([]).size == 0


def _frame(a_curve, b_curve):
    rows = []
    for agent, mat in (("sem", a_curve), ("base", b_curve)):
        for run, curve in enumerate(mat):
            for task, v in enumerate(curve):
                rows.append({"run": run, "agent": agent, "task": task, "cum_reward": v, "mean_f1": v / 10})
    return pd.DataFrame(rows)


def test_paired_test_matches_scipy_on_flattened_pairs():
    rng = np.random.default_rng(3)
    a = rng.normal(1.0, 1.0, size=(4, 6))
    b = rng.normal(0.0, 1.0, size=(4, 6))
    p, d = paired_test(_frame(a, b), "sem", "base", "cum_reward")
    ref = stats.ttest_rel(a.ravel(), b.ravel())
    assert p == pytest.approx(ref.pvalue, rel=1e-12)
    assert d == pytest.approx((a - b).mean(), rel=1e-12)
    table = comparison_table(_frame(a, b), [("sem", "base")])
    assert list(table.columns) == ["comparison", "metric", "p_value", "mean_difference"]
    assert table["metric"].tolist() == ["cum_reward", "mean_f1", "cum_reward_final", "mean_f1_final"]
    final = table.set_index("metric").loc["cum_reward_final"]
    ref_final = stats.ttest_rel(a[:, -1], b[:, -1])
    assert final["p_value"] == pytest.approx(ref_final.pvalue, rel=1e-12)
    assert final["mean_difference"] == pytest.approx((a[:, -1] - b[:, -1]).mean(), rel=1e-12)


def test_paired_test_identical_curves():
    a = np.arange(12.0).reshape(2, 6)
    p, d = paired_test(_frame(a, a), "sem", "base", "cum_reward")
    assert (p, d) == (1.0, 0.0)  # exact: identical curves: the literal p = 1, a zero mean difference


def test_mean_ci_half_width():
    vals = np.array([[1.0], [2.0], [3.0]])
    mean, half = mean_ci(vals)
    assert mean[0] == 2.0  # exact: the mean of 1, 2, 3
    assert half[0] == pytest.approx(stats.t.ppf(0.975, 2) * 1.0 / np.sqrt(3), rel=1e-12)
