"""Pictures of the dialogue policy: θ over training, and one decision laid open."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from itl.figure_data import save_figure  # noqa: E402
from itl.figure_text import wrap_words  # noqa: E402


def theta_trajectory_plot(trajectory: pd.DataFrame, path: str | Path, trainer: str | None = None) -> Path:
    """θ1 (information gain) and θ2 (expected reward) after every training task, one line per run × agent;
    the title names the ``trainer`` that made them."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    if trainer is not None:
        fig.suptitle(f"θ over SARSA training (trainer: {trainer})", fontsize=10)
    for ax, col, label in zip(axes, ("theta_info", "theta_reward"), ("θ1 (weight of I)", "θ2 (weight of E[R])"),
                              strict=True):
        for (run, agent), g in trajectory.groupby(["run", "agent"], sort=True):
            ax.plot(g["task"] + 1, g[col], label=f"π_{agent} run {run}", lw=1)
        ax.set_xlabel("training task")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    path = save_figure(fig, path, dpi=120)
    plt.close(fig)
    return path


LABEL_POINTS = 10.0  # the actions' labels: as large as the axis labels, readable at the notebook's width


def decision_bars(decision: Any, ax: Any = None, width: int = 44, max_lines: int = 2) -> Any:
    """Bar chart of I, E[R] and Q for every candidate action of one :class:`~itl.dialogue.policy.Decision`.

    Each action's text is wrapped between words onto at most ``max_lines`` lines of ``width`` characters
    (so "(points to o5, o6)" keeps its object ids whole); without ``ax`` the figure is as tall as the
    labels need.
    """
    cands = decision.candidates
    labels = [("▶ " if c is decision.chosen else "") + wrap_words(c.text, width, max_lines) for c in cands]
    lines = max((t.count("\n") + 1 for t in labels), default=1)
    if ax is None:
        _, ax = plt.subplots(figsize=(11, (0.2 * lines + 0.3) * len(cands) + 1.5))
    y = np.arange(len(cands))
    bar = 0.27
    for k, (attr, label) in enumerate((("info_gain", "I[b,a]"), ("expected_reward", "E[R(a)]"), ("q", "Q(b,a)"))):
        ax.barh(y + (k - 1) * bar, [getattr(c, attr) for c in cands], height=bar, label=label)
    ax.set_yticks(y, labels, fontsize=LABEL_POINTS)
    ax.invert_yaxis()
    ax.axvline(0, color="black", lw=0.8)
    ax.legend()
    ax.grid(alpha=0.3, axis="x")
    return ax
