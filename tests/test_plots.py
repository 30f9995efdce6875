"""Learning-curve and decision pictures: CI bands inside the metric's range, text that fits and is never cut
inside a word."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from itl.experiments.report import plots
from itl.figure_text import chars_across, fit_title, wrap_words

TASKS = 6


def _results(seed: int = 0) -> pd.DataFrame:
    """Two runs × two agents whose mF1 curves disagree a lot: the 2-run t interval (t = 12.7) leaves [0, 1]."""
    rng = np.random.default_rng(seed)
    rows = []
    for run in range(2):
        for agent in ("sem", "base"):
            f1 = rng.uniform(0.0, 1.0, TASKS) if run else np.ones(TASKS)
            reward = rng.choice([-1.0, 1.0], TASKS)
            rows += [{"run": run, "agent": agent, "task": t, "cum_reward": reward[: t + 1].sum(),
                      "mean_f1": f1[: t + 1].mean()} for t in range(TASKS)]
    return pd.DataFrame(rows)


def _kept_figure(monkeypatch) -> list:
    figures: list = []
    monkeypatch.setattr(plots.plt, "close", figures.append)
    return figures


def _band_edges(ax) -> list[np.ndarray]:
    return [c.get_paths()[0].vertices[:, 1] for c in ax.collections]


def test_band_is_the_t_interval_clipped_to_the_bounds() -> None:
    runs = np.array([[1.0, 0.2, 0.5], [0.4, 0.3, 0.5]])
    mean, lower, upper = plots.band(runs, (0.0, 1.0))
    half = stats.t.ppf(0.975, 1) * runs.std(axis=0, ddof=1) / np.sqrt(2)
    assert np.allclose(mean, runs.mean(axis=0), atol=1e-15)
    assert np.allclose(lower, np.maximum(runs.mean(axis=0) - half, 0.0), atol=1e-15)
    assert np.allclose(upper, np.minimum(runs.mean(axis=0) + half, 1.0), atol=1e-15)
    assert upper[0] == 1.0 and lower[0] == 0.0  # the first task's interval spans past both ends
    assert lower[2] == upper[2] == 0.5  # equal runs: no width
    _, lo, hi = plots.band(runs)  # unbounded: the raw interval
    assert hi[0] == pytest.approx(0.7 + half[0], abs=1e-12) and lo[0] == pytest.approx(0.7 - half[0], abs=1e-12)


def test_learning_curves_keep_mf1_bands_in_0_1_and_leave_cr_unclipped(tmp_path, monkeypatch) -> None:
    figures = _kept_figure(monkeypatch)
    results = _results()
    plots.learning_curves(results, tmp_path / "curves.png", title="t")
    cr_ax, f1_ax = figures[0].axes
    f1_edges = np.concatenate(_band_edges(f1_ax))
    assert f1_edges.min() >= 0.0 and f1_edges.max() <= 1.0
    assert f1_edges.min() == 0.0 or f1_edges.max() == 1.0  # the data do reach past the range: clipping acted
    cr = plots.curve_matrix(results, "base", "cum_reward")
    mean, half = plots.mean_ci(cr)
    base_edges = _band_edges(cr_ax)[0]  # agents sorted: base first
    assert np.isclose(base_edges.max(), (mean + half).max()) and np.isclose(base_edges.min(), (mean - half).min())


def test_difference_curves_keep_mf1_bands_in_minus_1_1(tmp_path, monkeypatch) -> None:
    figures = _kept_figure(monkeypatch)
    plots.difference_curves({"a": _results(1), "b": _results(2)}, tmp_path / "d.png", title="t")
    edges = np.concatenate(_band_edges(figures[0].axes[1]))
    assert edges.min() >= -1.0 and edges.max() <= 1.0
    assert plots.difference_range("mean_f1") == (-1.0, 1.0) and plots.difference_range("cum_reward") is None


def test_curve_titles_and_labels_fit_the_figure(tmp_path, monkeypatch) -> None:
    figures = _kept_figure(monkeypatch)
    title = ("reference resolution: 5 runs × 60 tasks (a-referent=set, task-theory=stored, "
             "support-fallback=random, feature-noise=0.1, relational=0.0)")
    plots.difference_curves({"priors=default": _results()}, tmp_path / "d.png", agent_a="sem", agent_b="base",
                            title=title)
    fig = figures[0]
    renderer = fig.canvas.get_renderer()
    box = fig.bbox
    texts = [fig._suptitle, *(ax.yaxis.label for ax in fig.axes)]
    for text in texts:
        ext = text.get_window_extent(renderer)
        assert box.x0 <= ext.x0 and ext.x1 <= box.x1 and box.y0 <= ext.y0 and ext.y1 <= box.y1, text.get_text()
    assert fig._suptitle.get_text().replace("\n", " ") == title  # wrapped, nothing dropped
    ticks = fig.axes[0].get_xticks()
    assert np.allclose(ticks, np.round(ticks))  # task numbers are whole


def test_wrap_words_breaks_between_words_only() -> None:
    text = "I think you are asking for this. (points to o5, o6, o12)"
    wrapped = wrap_words(text, 20)
    assert wrapped.replace("\n", " ") == text and max(map(len, wrapped.splitlines())) <= 20
    cut = wrap_words(text, 20, max_lines=2)
    assert cut.endswith(" …") and len(cut.splitlines()) == 2
    assert all(w in text.split() for w in cut.removesuffix(" …").split())  # whole words of the text only
    assert wrap_words("o123456789", 4) == "o123456789"  # one long word stays whole
    assert wrap_words("Before that, is this a red object? (points to o4)", 44) == (
        "Before that, is this a red object?\n(points to o4)")  # the pointing stays together
    assert wrap_words("a b c\nd e", 3) == "a b\nc\nd e"  # given breaks kept
    assert wrap_words("see (o1, o2, o3, o4, o5)", 10) == "see (o1,\no2, o3,\no4, o5)"  # too long to keep
    assert fit_title("a b", 10.0, 12.0) == "a b" and chars_across(10.0, 12.0) == 100


@pytest.fixture(scope="module")
def decision():
    """As in the notebook: unknown objects, "Show me the two red cubes.", every candidate scored."""
    from itl.analysis.task import task_theory
    from itl.belief import Belief
    from itl.dialogue import Act, DecisionSettings, Policy, candidate_questions
    from itl.language import parse_refexpr
    from itl.language.messages import PointAnswer

    objects = [f"o{i}" for i in range(1, 5)]
    b = Belief(objects, np.random.default_rng(0).normal(size=(4, 8)))
    r = parse_refexpr("the two red cubes")
    b.update(task_theory(r, objects), source="Show me the two red cubes.")
    r_hat = tuple(sorted(b.predict_referent(r), key=objects.index))
    policy = Policy((0.2, 1.5), DecisionSettings("sem"))
    return policy.decide(b, [Act(PointAnswer(pointing=r_hat), r), *candidate_questions(r, objects)])


def test_decision_bar_labels_keep_every_word_of_the_action(decision) -> None:
    from itl.dialogue.plots import decision_bars

    ax = decision_bars(decision)
    labels = [t.get_text() for t in ax.get_yticklabels()]
    assert len(labels) == len(decision.candidates)
    for label, c in zip(labels, decision.candidates, strict=True):
        assert label.removeprefix("▶ ").replace("\n", " ") == c.text  # nothing cut, ids whole
        assert max(map(len, label.removeprefix("▶ ").splitlines())) <= 44
    assert decision.candidates[0].text.endswith(", o4)") and len(decision.candidates[0].text) > 44  # wraps
    fig = ax.figure
    renderer = fig.canvas.get_renderer()
    fig.tight_layout()
    assert all(t.get_window_extent(renderer).x0 >= fig.bbox.x0 for t in ax.get_yticklabels())  # inside the figure
    plots.plt.close(fig)
