"""Learning-curve pictures: cR and mF1 with 95% CIs (thesis Fig. 4.3) and sem − base differences.

Each band is the Student-t 95% confidence interval of the mean over runs (:func:`mean_ci`), clipped to
the range the metric can take: mF1 lies in [0, 1], so its band is drawn within [0, 1] and the band of a
difference of two mF1 curves within [−1, 1].  cR has no fixed range (it grows with the number of tasks,
and question costs push a task's reward below −1), so its band is not clipped.  With few runs the
interval is wide (t = 12.7 for 2 runs): a band that touches a bound says the interval reaches past it.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from itl.experiments.report.statistics import curve_matrix, mean_ci  # noqa: E402
from itl.figure_text import fit_title  # noqa: E402

METRIC_LABELS = {"cum_reward": "cumulative reward (cR)", "mean_f1": "running mean F1 (mF1)"}
# the values a metric can take; a metric not listed is unbounded and its band is not clipped
METRIC_RANGES: dict[str, tuple[float, float]] = {"mean_f1": (0.0, 1.0)}
FIGSIZE = (10.0, 4.0)
TITLE_POINTS = 12.0  # matplotlib's "large", the default suptitle size
LABEL_POINTS = 10.0  # the default axis-label size


def difference_range(metric: str) -> tuple[float, float] | None:
    """The range of a − b for two curves of ``metric`` (None: unbounded)."""
    bounds = METRIC_RANGES.get(metric)
    return None if bounds is None else (bounds[0] - bounds[1], bounds[1] - bounds[0])


def band(runs_by_task: np.ndarray, bounds: tuple[float, float] | None = None
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean over runs and the lower and upper edge of its 95% CI, clipped to ``bounds`` when given."""
    mean, half = mean_ci(runs_by_task)
    lower, upper = mean - half, mean + half
    if bounds is not None:
        lower, upper = np.clip(lower, *bounds), np.clip(upper, *bounds)
    return mean, lower, upper


def _band(ax: plt.Axes, runs_by_task: np.ndarray, label: str, alpha: float,
          bounds: tuple[float, float] | None) -> None:
    """Mean over runs with its 95% CI band, tasks numbered from 1."""
    mean, lower, upper = band(runs_by_task, bounds)
    x = np.arange(1, mean.size + 1)
    ax.plot(x, mean, label=label)
    ax.fill_between(x, lower, upper, alpha=alpha)


def _finish(fig: plt.Figure, axes, ylabels: list[str], path: str | Path, title: str) -> Path:
    for ax, ylabel in zip(axes, ylabels, strict=True):
        ax.set_xlabel("task")
        ax.set_ylabel(fit_title(ylabel, fig.get_figheight() * 0.75, LABEL_POINTS))
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))  # tasks are whole numbers
        ax.grid(alpha=0.3)
        ax.legend()
    if title:
        fig.suptitle(fit_title(title, fig.get_figwidth() * 0.95, TITLE_POINTS), fontsize=TITLE_POINTS)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def learning_curves(results: pd.DataFrame, path: str | Path, title: str = "") -> Path:
    """One panel per metric; one line per agent with its 95% CI band over runs (clipped to the metric's range)."""
    fig, axes = plt.subplots(1, 2, figsize=FIGSIZE)
    for ax, metric in zip(axes, METRIC_LABELS, strict=True):
        for agent in sorted(results["agent"].unique()):
            mat = curve_matrix(results, agent, metric)
            _band(ax, mat, f"π_{agent}", 0.25, METRIC_RANGES.get(metric))
    return _finish(fig, axes, list(METRIC_LABELS.values()), path, title)


def difference_curves(results_by_setting: dict[str, pd.DataFrame], path: str | Path, agent_a: str = "sem",
                      agent_b: str = "base", title: str = "") -> Path:
    """Per setting of a sweep, the paired difference a − b of each curve with its 95% CI (clipped to the
    difference's range)."""
    fig, axes = plt.subplots(1, 2, figsize=FIGSIZE)
    for ax, metric in zip(axes, METRIC_LABELS, strict=True):
        for setting, results in results_by_setting.items():
            diff = curve_matrix(results, agent_a, metric) - curve_matrix(results, agent_b, metric)
            _band(ax, diff, setting, 0.2, difference_range(metric))
        ax.axhline(0.0, color="black", lw=0.8)
    return _finish(fig, axes, [f"{label}:\nπ_{agent_a} − π_{agent_b}" for label in METRIC_LABELS.values()], path, title)
