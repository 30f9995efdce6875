"""Learning-curve pictures: cR and mF1 with 95% CIs (thesis Fig. 4.3) and sem − base differences.

Each band is the 95% percentile bootstrap interval of the mean over runs (:func:`band`: the runs are
resampled with replacement, 2000 times, seeded), so it lies within the runs' own values at every task and
respects whatever range the metric has: cR after t tasks within the runs' cR (within [−t, t] when a task
scores ±1), mF1 within [0, 1], a difference of mF1 curves within [−1, 1].  (The Student-t interval, with
t = 12.7 for 2 runs, reached far past those ranges.)  The legend, below the panels, says so.  Each agent
(or setting) has one colour for its line and its band and its own line style and marker, so that curves
that coincide stay distinguishable; the title is short, the configuration is written small under it.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from itl.experiments.report.statistics import curve_matrix  # noqa: E402
from itl.figure_data import save_figure  # noqa: E402
from itl.figure_text import fit_title  # noqa: E402

METRIC_LABELS = {"cum_reward": "cumulative reward (cR)", "mean_f1": "running mean F1 (mF1)"}
# the values a metric can take; a metric not listed is unbounded and its band is not clipped
METRIC_RANGES: dict[str, tuple[float, float]] = {"mean_f1": (0.0, 1.0)}
FIGSIZE = (10.0, 4.0)
TITLE_POINTS = 12.0  # matplotlib's "large", the default suptitle size
LABEL_POINTS = 10.0  # the default axis-label size
NOTE_POINTS = 8.0  # the configuration under the title
RESAMPLES, SEED = 2000, 0  # the bootstrap over runs
BAND_NOTE = "mean over runs; band: 95% bootstrap interval (runs resampled)"
STYLES = (("-", "o", 2.6), ("--", "s", 2.0), ("-.", "^", 1.6), (":", "D", 1.4))  # line style, marker, width


def difference_range(metric: str) -> tuple[float, float] | None:
    """The range of a − b for two curves of ``metric`` (None: unbounded)."""
    bounds = METRIC_RANGES.get(metric)
    return None if bounds is None else (bounds[0] - bounds[1], bounds[1] - bounds[0])


def band(runs_by_task: np.ndarray, bounds: tuple[float, float] | None = None, confidence: float = 0.95
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean over runs (rows) and the lower and upper edge of its percentile bootstrap interval: the runs
    resampled with replacement (:data:`RESAMPLES` times, seed :data:`SEED`).  A resampled mean lies within
    the runs' values, so the interval does (and within ``bounds`` when given); one run gives no width."""
    x = np.asarray(runs_by_task, dtype=float)
    mean = x.mean(axis=0)
    if x.shape[0] < 2:
        return mean, mean.copy(), mean.copy()
    picks = np.random.default_rng(SEED).integers(0, x.shape[0], size=(RESAMPLES, x.shape[0]))
    means = x[picks].mean(axis=1)  # resamples × tasks
    lower, upper = np.quantile(means, [(1 - confidence) / 2, (1 + confidence) / 2], axis=0)
    lo, hi = x.min(axis=0), x.max(axis=0)  # a mean's rounding may pass them by an ulp
    lower, upper = np.clip(lower, lo, hi), np.clip(upper, lo, hi)
    if bounds is not None:
        lower, upper = np.clip(lower, *bounds), np.clip(upper, *bounds)
    return mean, lower, upper


def _band(ax: plt.Axes, runs_by_task: np.ndarray, label: str, alpha: float,
          bounds: tuple[float, float] | None, index: int = 0) -> None:
    """Mean over runs with its bootstrap band in the line's colour, tasks numbered from 1."""
    mean, lower, upper = band(runs_by_task, bounds)
    x = np.arange(1, mean.size + 1)
    style, marker, width = STYLES[index % len(STYLES)]
    stride = max(len(STYLES), mean.size // 12)  # markers staggered: curves that coincide show every marker
    (line,) = ax.plot(x, mean, label=label, linestyle=style, marker=marker, lw=width, markersize=3 + width,
                      markevery=(index % stride, stride), zorder=3 + index)
    ax.fill_between(x, lower, upper, alpha=alpha, color=line.get_color(), lw=0)


def _note_coinciding(ax: plt.Axes, means: dict[str, np.ndarray]) -> None:
    """Say in the panel which mean curves coincide (within 1e-12), since their lines lie on each other."""
    groups: list[list[str]] = []
    for label, mean in means.items():
        group = next((g for g in groups if np.allclose(means[g[0]], mean, rtol=0.0, atol=1e-12)), None)
        group.append(label) if group is not None else groups.append([label])
    same = [" = ".join(g) for g in groups if len(g) > 1]
    if same:
        ax.text(0.02, 0.98, "coinciding means: " + "; ".join(same), transform=ax.transAxes, ha="left", va="top",
                fontsize=NOTE_POINTS, color="0.25", bbox={"fc": "white", "ec": "none", "alpha": 0.8})


def _finish(fig: plt.Figure, axes, ylabels: list[str], path: str | Path, title: str) -> Path:
    for ax, ylabel in zip(axes, ylabels, strict=True):
        ax.set_xlabel("task")
        ax.set_ylabel(fit_title(ylabel, fig.get_figheight() * 0.75, LABEL_POINTS))
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))  # tasks are whole numbers
        ax.grid(alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 4), title=BAND_NOTE,
               title_fontsize=NOTE_POINTS, frameon=False)
    head, _, configuration = title.partition(" (")
    if head:
        fig.suptitle(fit_title(head, fig.get_figwidth() * 0.95, TITLE_POINTS), fontsize=TITLE_POINTS)
    if configuration:
        fig.text(0.5, 0.925, fit_title("(" + configuration, fig.get_figwidth() * 0.95, NOTE_POINTS),
                 ha="center", va="top", fontsize=NOTE_POINTS, color="0.35")
    rows = 1 + (len(labels) > 4)
    fig.tight_layout(rect=(0, 0.06 + 0.05 * rows, 1, 0.88 if configuration else 0.95))
    path = save_figure(fig, path, dpi=120)
    plt.close(fig)
    return path


def learning_curves(results: pd.DataFrame, path: str | Path, title: str = "") -> Path:
    """One panel per metric; one line per agent with its 95% CI band over runs (clipped to the metric's range)."""
    fig, axes = plt.subplots(1, 2, figsize=FIGSIZE)
    for ax, metric in zip(axes, METRIC_LABELS, strict=True):
        curves = {f"π_{agent}": curve_matrix(results, agent, metric) for agent in sorted(results["agent"].unique())}
        for label, mat in curves.items():
            _band(ax, mat, label, 0.2, METRIC_RANGES.get(metric), len(ax.get_lines()))
        _note_coinciding(ax, {label: mat.mean(axis=0) for label, mat in curves.items()})
    return _finish(fig, axes, list(METRIC_LABELS.values()), path, title)


def difference_curves(results_by_setting: dict[str, pd.DataFrame], path: str | Path, agent_a: str = "sem",
                      agent_b: str = "base", title: str = "") -> Path:
    """Per setting of a sweep, the paired difference a − b of each curve with its 95% CI (clipped to the
    difference's range)."""
    fig, axes = plt.subplots(1, 2, figsize=FIGSIZE)
    for ax, metric in zip(axes, METRIC_LABELS, strict=True):
        for setting, results in results_by_setting.items():
            diff = curve_matrix(results, agent_a, metric) - curve_matrix(results, agent_b, metric)
            _band(ax, diff, setting, 0.2, difference_range(metric), len(ax.get_lines()))
        ax.axhline(0.0, color="black", lw=0.8)
    return _finish(fig, axes, [f"{label}:\nπ_{agent_a} − π_{agent_b}" for label in METRIC_LABELS.values()], path, title)
