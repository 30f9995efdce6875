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


def test_band_is_the_bootstrap_interval_of_the_runs_within_their_values() -> None:
    runs = np.array([[1.0, 0.2, 0.5], [0.4, 0.3, 0.5], [0.7, 0.1, 0.5]])
    mean, lower, upper = plots.band(runs)
    assert np.allclose(mean, runs.mean(axis=0), atol=1e-15)
    # the percentile bootstrap by hand: the same resamples of the runs, their means' 2.5 % and 97.5 % points
    picks = np.random.default_rng(plots.SEED).integers(0, 3, size=(plots.RESAMPLES, 3))
    means = runs[picks].mean(axis=1)
    assert np.allclose(lower, np.clip(np.quantile(means, 0.025, axis=0), runs.min(0), runs.max(0)), atol=1e-15)
    assert np.allclose(upper, np.clip(np.quantile(means, 0.975, axis=0), runs.min(0), runs.max(0)), atol=1e-15)
    assert (lower >= runs.min(axis=0)).all() and (upper <= runs.max(axis=0)).all()
    assert lower[2] == upper[2] == 0.5  # exact: equal runs, every resampled mean is 0.5
    assert lower[0] < mean[0] < upper[0]
    one = plots.band(runs[:1])
    assert np.array_equal(one[1], runs[0]) and np.array_equal(one[2], runs[0])  # one run: no width


def test_learning_curves_keep_bands_in_the_metrics_range(tmp_path, monkeypatch) -> None:
    """mF1 in [0, 1]; cR after t tasks of ±1 rewards in [−t, t], and within the runs' own values
    (the Student-t interval of 2 runs reached far past both: ±12.7 at task 1)."""
    figures = _kept_figure(monkeypatch)
    results = _results()
    plots.learning_curves(results, tmp_path / "curves.png", title="t")
    cr_ax, f1_ax = figures[0].axes
    f1_edges = np.concatenate(_band_edges(f1_ax))
    assert f1_edges.min() >= 0.0 and f1_edges.max() <= 1.0
    t = np.arange(1, TASKS + 1)
    for agent, band_ in zip(("base", "sem"), cr_ax.collections, strict=True):  # agents sorted: base first
        cr = plots.curve_matrix(results, agent, "cum_reward")
        lower, upper = band_.get_paths()[0].vertices[1:TASKS + 1, 1], band_.get_paths()[0].vertices[TASKS + 2:-1, 1][::-1]
        assert (np.abs(lower) <= t).all() and (np.abs(upper) <= t).all()
        assert (lower >= cr.min(axis=0) - 1e-12).all() and (upper <= cr.max(axis=0) + 1e-12).all()
    stats_half = stats.t.ppf(0.975, 1) * plots.curve_matrix(results, "sem", "cum_reward").std(axis=0, ddof=1) / np.sqrt(2)
    assert (stats_half[0] > 1.0) or (stats_half > 1.0).any()  # the old interval did leave the range here


def test_one_colour_per_agent_and_distinct_line_styles(tmp_path, monkeypatch) -> None:
    figures = _kept_figure(monkeypatch)
    plots.learning_curves(_results(), tmp_path / "curves.png", title="rearrangement: 2 runs (questions=eig)")
    fig = figures[0]
    for ax in fig.axes:
        lines, bands = ax.get_lines(), ax.collections
        for line, band_ in zip(lines, bands, strict=True):
            assert np.allclose(band_.get_facecolor()[0][:3], plots.matplotlib.colors.to_rgb(line.get_color()))
        assert len({line.get_linestyle() for line in lines}) == len(lines) == 2
        assert len({line.get_marker() for line in lines}) == 2
        assert ax.get_legend() is None  # the legend is the figure's, below the panels, off the bands
    legend = fig.legends[0]
    assert "bootstrap" in legend.get_title().get_text()
    assert fig._suptitle.get_text() == "rearrangement: 2 runs" and any("questions=eig" in t.get_text() for t in fig.texts)


def test_difference_curves_keep_mf1_bands_in_minus_1_1(tmp_path, monkeypatch) -> None:
    figures = _kept_figure(monkeypatch)
    plots.difference_curves({"a": _results(1), "b": _results(2)}, tmp_path / "d.png", title="t")
    edges = np.concatenate(_band_edges(figures[0].axes[1]))
    assert edges.min() >= -1.0 and edges.max() <= 1.0
    assert plots.difference_range("mean_f1") == (-1.0, 1.0) and plots.difference_range("cum_reward") is None  # exact: a constant range


def test_curve_titles_and_labels_fit_the_figure(tmp_path, monkeypatch) -> None:
    figures = _kept_figure(monkeypatch)
    title = ("reference resolution: 5 runs × 60 tasks (a-referent=set, task-theory=stored, "
             "support-fallback=random, feature-noise=0.1, relational=0.0)")
    plots.difference_curves({"priors=default": _results()}, tmp_path / "d.png", agent_a="sem", agent_b="base",
                            title=title)
    fig = figures[0]
    renderer = fig.canvas.get_renderer()
    box = fig.bbox
    texts = [*fig.texts, *(ax.yaxis.label for ax in fig.axes)]
    for text in texts:
        ext = text.get_window_extent(renderer)
        assert box.x0 <= ext.x0 and ext.x1 <= box.x1 and box.y0 <= ext.y0 and ext.y1 <= box.y1, text.get_text()
    shown = " ".join(t.get_text() for t in fig.texts).replace("\n", " ")  # the suptitle is the first
    assert shown == title  # a short title, the configuration under it: wrapped, nothing dropped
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


def test_decision_bar_labels_are_readable(decision) -> None:
    """The actions' labels are as large as the axis labels (they were 7 pt, tiny at a notebook's width)."""
    from itl.dialogue.plots import decision_bars

    ax = decision_bars(decision)
    sizes = {t.get_fontsize() for t in ax.get_yticklabels()}
    assert min(sizes) >= ax.xaxis.label.get_fontsize()
    plots.plt.close(ax.figure)


def test_dot_figure_draws_every_node_and_edge_of_the_circuit() -> None:
    """Without Graphviz the notebook's circuit is a matplotlib picture of the same DOT text."""
    from itl.analysis.reference import xi_sem
    from itl.belief import Belief
    from itl.experiments.thesis import worked_example as we
    from itl.language.parser import parse_refexpr
    from itl.reasoning.dot_figure import dot_figure, layers, parse_dot

    small = Belief(["o1", "o2"], we.EMBEDDINGS[:2], tau=we.TAU)
    small.update(xi_sem(parse_refexpr("the one red cube"), ["o2"], small.objects))
    dot = small.to_dot()
    nodes, edges = parse_dot(dot)
    assert sum(shape == "circle" for _, shape in nodes.values()) == small.theory.node_count  # exact: a count of nodes
    assert len(edges) == dot.count(" -> ")
    records = {label for label, shape in nodes.values() if shape == "record"}
    assert records & {"cube(o2) | red(o2)", "red(o2) | cube(o2)"}  # o2's red cube: a prime and its sub
    depth = layers(nodes, edges)
    assert all(depth[b] > depth[a] for a, b, _ in edges)  # every arrow points down
    fig = dot_figure(dot)
    assert len(fig.axes[0].texts) == len(nodes) + len(edges)
    plots.plt.close(fig)


def test_explanation_html_wraps_between_words() -> None:
    from html import escape

    from itl.experiments.thesis import worked_example as we

    e = we.build_beliefs()["b23"].explain("blue(o1)")
    html = e._repr_html_()
    body = html.split(">", 1)[1].rsplit("<", 1)[0]
    assert "word-break: normal" in html and max(map(len, body.splitlines())) <= 100
    assert " ".join(body.split()) == " ".join(escape(str(e)).split())  # every word, none split


def test_coinciding_curves_are_named_in_the_panel(tmp_path, monkeypatch) -> None:
    figures = _kept_figure(monkeypatch)
    results = _results()
    twin = results[results["agent"] == "sem"].assign(agent="mix1")  # π_mix1's curves are π_sem's
    plots.learning_curves(pd.concat([results, twin]), tmp_path / "curves.png", title="t")
    for ax in figures[0].axes:
        (note,) = [t.get_text() for t in ax.texts]
        assert note == "coinciding means: π_mix1 = π_sem"
    plots.plt.close(figures[0])
    figures.clear()
    plots.learning_curves(results, tmp_path / "curves.png", title="t")
    assert all(not ax.texts for ax in figures[0].axes)  # the two agents' curves differ here
