"""Confidence intervals and the paired t-test on learning curves (docs/method.md, Protocols, Scores)."""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats


def mean_ci(values: np.ndarray, confidence: float = 0.95, axis: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Mean and half-width of the Student-t confidence interval along ``axis`` (runs)."""
    values = np.asarray(values, dtype=float)
    n = values.shape[axis]
    mean = values.mean(axis=axis)
    if n < 2:
        return mean, np.zeros_like(mean)
    sem = values.std(axis=axis, ddof=1) / np.sqrt(n)
    return mean, sem * stats.t.ppf((1 + confidence) / 2, n - 1)


def curve_matrix(results: pd.DataFrame, agent: str, metric: str) -> np.ndarray:
    """Runs × tasks matrix of one agent's curve (rows sorted by run, columns by task index)."""
    sub = results[results["agent"] == agent]
    table = sub.pivot(index="run", columns="task", values=metric).sort_index().sort_index(axis=1)
    return table.to_numpy(dtype=float)


def paired_test(results: pd.DataFrame, agent_a: str, agent_b: str, metric: str) -> tuple[float, float]:
    """Paired t-test of ``agent_a`` vs ``agent_b`` on a curve; pairs are (same run, same task index).

    Returns (two-sided p-value, mean difference a − b).  Identical curves give p = 1.
    """
    a = curve_matrix(results, agent_a, metric).ravel()
    b = curve_matrix(results, agent_b, metric).ravel()
    if a.shape != b.shape or a.size == 0:
        raise ValueError(f"curves of {agent_a!r} and {agent_b!r} do not pair up ({a.shape} vs {b.shape})")
    diff = a - b
    if np.allclose(diff, diff[0]):
        # constant difference: the t statistic is undefined (zero variance)
        return (1.0 if diff[0] == 0 else 0.0), float(diff.mean())
    res = stats.ttest_rel(a, b)
    return float(res.pvalue), float(diff.mean())


def run_paired_test(results: pd.DataFrame, agent_a: str, agent_b: str, metric: str) -> float:
    """Paired t-test over runs of each run's mean over its curve: the run-level test (one pair per run,
    where the curve test's run × task pairs are strongly autocorrelated).  NaN with fewer than 2 runs."""
    a = curve_matrix(results, agent_a, metric).mean(axis=1)
    b = curve_matrix(results, agent_b, metric).mean(axis=1)
    diff = a - b
    if diff.size < 2:
        return float("nan")
    if np.allclose(diff, diff[0]):
        return 1.0 if diff[0] == 0 else 0.0  # exact: a zero difference of equal curves
    return float(stats.ttest_rel(a, b).pvalue)


def final_paired_test(results: pd.DataFrame, agent_a: str, agent_b: str, metric: str) -> tuple[float, float]:
    """Paired t-test of the curves' last values over runs (NaN p-value with fewer than 2 runs)."""
    a = curve_matrix(results, agent_a, metric)[:, -1]
    b = curve_matrix(results, agent_b, metric)[:, -1]
    diff = a - b
    if diff.size < 2:
        return float("nan"), float(diff.mean())
    if np.allclose(diff, diff[0]):
        return (1.0 if diff[0] == 0 else 0.0), float(diff.mean())
    return float(stats.ttest_rel(a, b).pvalue), float(diff.mean())


def comparison_table(results: pd.DataFrame, pairs: list[tuple[str, str]],
                     metrics: tuple[str, ...] = ("cum_reward", "mean_f1")) -> pd.DataFrame:
    """Tidy table ``comparison,metric,p_value,mean_difference`` for the given agent pairs.

    ``metric`` rows name the whole curve (pairs = same run and task index, as in the thesis);
    ``<metric>_final`` rows test only the last task's values, paired by run.
    """
    rows = []
    for a, b in pairs:
        for metric in metrics:
            p, d = paired_test(results, a, b, metric)
            rows.append({"comparison": f"{a}-{b}", "metric": metric, "p_value": p, "mean_difference": d})
        for metric in metrics:
            p, d = final_paired_test(results, a, b, metric)
            rows.append({"comparison": f"{a}-{b}", "metric": f"{metric}_final", "p_value": p, "mean_difference": d})
    return pd.DataFrame(rows, columns=["comparison", "metric", "p_value", "mean_difference"])
