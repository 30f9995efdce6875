"""The thesis's findings as predicates and the tables that set ours beside them, on synthetic results
frames whose answers are known (p-values checked against scipy directly)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from itl.experiments.report import findings as thesis

RUNS, TASKS = 4, 10


def frame(curves: dict[str, dict[str, np.ndarray]]) -> pd.DataFrame:
    """Tidy results from agent -> metric -> runs × tasks matrix (rows in a shuffled order)."""
    rows = []
    for agent, metrics in curves.items():
        for r in range(RUNS):
            for t in range(TASKS):
                rows.append({"run": r, "agent": agent, "task": t, **{m: float(v[r, t]) for m, v in metrics.items()}})
    return pd.DataFrame(rows).sample(frac=1.0, random_state=0).reset_index(drop=True)


def curves(gap: float, seed: int, final_gap: float | None = None, base_level: float = 0.0) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    out = {}
    for agent, shift in (("sem", gap), ("base", 0.0)):
        cr = base_level + shift * np.arange(TASKS) + rng.normal(0, 1, (RUNS, TASKS))
        f1 = 0.5 + shift * 0.1 + rng.normal(0, 0.05, (RUNS, TASKS))
        if final_gap is not None and agent == "sem":
            f1[:, -1] = 0.5 + final_gap + rng.normal(0, 0.01, RUNS)
        out[agent] = {"cum_reward": cr, "mean_f1": f1}
    if final_gap is not None:
        out["base"]["mean_f1"][:, -1] = 0.5 + rng.normal(0, 0.01, RUNS)
    return frame(out)


def scipy_run_p(results: pd.DataFrame, metric: str) -> float:
    """The run-level test by hand: each run's curve mean, paired over runs."""
    m = {a: results[results.agent == a].groupby("run")[metric].mean().sort_index().to_numpy() for a in ("sem", "base")}
    return float(stats.ttest_rel(m["sem"], m["base"]).pvalue)


def scipy_curve_p(results: pd.DataFrame, metric: str) -> tuple[float, float]:
    m = {a: results[results.agent == a].sort_values(["run", "task"])[metric].to_numpy().reshape(RUNS, TASKS)
         for a in ("sem", "base")}
    return float(stats.ttest_rel(m["sem"].ravel(), m["base"].ravel()).pvalue), float(
        stats.ttest_rel(m["sem"][:, -1], m["base"][:, -1]).pvalue)


def test_table_4_3_against_scipy_and_the_findings() -> None:
    res = curves(gap=1.0, seed=1, base_level=-1.0)
    table = thesis.table_4_3(res, "thesis")
    assert list(table.columns) == thesis.TABLE_COLUMNS
    assert list(zip(table.metric, table.comparison, strict=True)) == [("cR", "sem-base"), ("mF1", "sem-base"),
                                                                      ("cR", "sem"), ("cR", "base")]
    for metric, row in zip(("cum_reward", "mean_f1"), table.itertuples(), strict=False):
        p, p_final = scipy_curve_p(res, metric)
        assert row.p_value == pytest.approx(p, rel=1e-12) and row.p_value_final == pytest.approx(p_final, rel=1e-12)
        assert row.p_value_runs == pytest.approx(scipy_run_p(res, metric), rel=1e-12)
        assert row.significant is True and row.finding_matched is True and row.status == "ok"
    assert table.thesis_p.tolist()[:2] == [7.6e-13, 4.3e-13]  # exact: thesis constants
    sem_final = res[(res.agent == "sem") & (res.task == TASKS - 1)].cum_reward.mean()
    base_final = res[(res.agent == "base") & (res.task == TASKS - 1)].cum_reward.mean()
    assert sem_final > 0 > base_final
    assert table.final_mean.tolist()[2:] == pytest.approx([sem_final, base_final], abs=1e-12)
    assert table.finding_matched.tolist()[2:] == [False, True]  # π_sem's cR rises: the thesis's fall is not matched
    assert table.ours.tolist()[2:] == [f"π_sem ends at cR {sem_final:.3g}", f"π_base ends at cR {base_final:.3g}"]
    p, p_final = scipy_curve_p(res, "cum_reward")
    p_runs = scipy_run_p(res, "cum_reward")
    assert table.ours[0].endswith(f"(curve p {p:.2g}, run-level p {p_runs:.2g}); final gap {sem_final - base_final:+.3g} "
                                  f"(p {p_final:.2g})")
    assert table.id.tolist() == ["T4.3-01", "T4.3-02", "F4.3-01", "F4.3-01"]


def test_table_4_3_without_results_says_not_run() -> None:
    table = thesis.table_4_3(None, "thesis")
    assert (table.status == "not run: main").all() and (table.finding_matched == "").all()
    assert table.p_value.isna().all() and (table.significant == "").all()


def test_table_4_4_grid_claims_and_trends() -> None:
    by_setting = {s: curves(gap=1.0, seed=i) for i, s in enumerate(thesis.TABLE_4_4_SETTINGS)}
    by_setting["objects=4-6"] = curves(gap=0.0, seed=50)  # same distribution: not significant
    by_setting["quantifier_prob=0.9"] = curves(gap=1.0, seed=51, final_gap=-0.2)  # ends below on mF1
    for k, s in enumerate(thesis.TPS):  # a gap growing with tasks per scene
        by_setting[s] = curves(gap=0.5 * (k + 1), seed=60 + k)
    table = thesis.table_4_4(by_setting, "thesis")
    single = table[~table.setting.str.contains("<")]
    # every setting × metric once, and the final-value claim at 0.9 (thesis §4.4.2, Fig. 4.6b) beside its cell
    assert sorted(zip(single.setting, single.metric, strict=True)) == sorted(
        [(s, m) for s in thesis.TABLE_4_4_SETTINGS for m in ("cR", "mF1")] + [("quantifier_prob=0.9", "mF1")])
    for row in single.itertuples():
        metric = {"cR": "cum_reward", "mF1": "mean_f1"}[row.metric]
        p, p_final = scipy_curve_p(by_setting[row.setting], metric)
        assert row.p_value == pytest.approx(p, rel=1e-12) and row.p_value_final == pytest.approx(p_final, rel=1e-12)
        assert row.significant is bool(p < 0.05)
    cell = table.set_index(["setting", "metric"])
    p46 = scipy_curve_p(by_setting["objects=4-6"], "mean_f1")[0]
    assert cell.finding_matched.dtype == bool  # every cell now has a thesis value, so every cell has a verdict
    assert bool(cell.loc[("objects=4-6", "mF1"), "finding_matched"]) is bool(p46 >= 0.05)
    assert cell.loc[("quantifier_prob=0.9", "mF1"), "finding_matched"].tolist() == [True, True]  # above; ends below
    # every cell has the thesis's value now (the initial-setup cells and the cR column too)
    assert single[single.finding != "π_sem's final mF1 below π_base's"].thesis_p.notna().all()
    assert cell.loc[("objects=6-8", "cR"), "thesis_p"] == pytest.approx(7.6e-13)
    assert bool(cell.loc[("objects=6-8", "cR"), "finding_matched"]) is True
    assert bool(cell.loc[(" < ".join(thesis.TPS), "mF1"), "finding_matched"]) is True
    weaker = bool(cell.loc[("objects=6-8 < objects=8-10", "mF1"), "finding_matched"])
    p68, p810 = (scipy_curve_p(by_setting[s], "mean_f1")[0] for s in ("objects=6-8", "objects=8-10"))
    assert weaker is bool(p810 > p68)
    # a shrinking gap does not match "grows"; a missing setting gives no verdict
    for k, s in enumerate(thesis.TPS):
        by_setting[s] = curves(gap=0.5 * (3 - k), seed=70 + k)
    del by_setting["objects=8-10"]
    again = thesis.table_4_4(by_setting, "thesis").set_index(["setting", "metric"])
    assert again.loc[(" < ".join(thesis.TPS), "mF1"), "finding_matched"] is False
    diffs = [thesis.comparison_stats(by_setting[s], "sem", "base", "mean_f1")["mean_difference"] for s in thesis.TPS]
    assert again.loc[(" < ".join(thesis.TPS), "mF1"), "ours"].startswith(
        "curve gap " + " → ".join(f"{d:.3g}" for d in diffs) + "; curve p ")
    assert again.loc[("objects=8-10", "mF1"), "status"] == "not run: objects=8-10"
    assert again.loc[("objects=6-8 < objects=8-10", "mF1"), "finding_matched"] == ""


def test_rows_run_keeps_only_the_settings_that_ran() -> None:
    from itl.experiments.thesis.chapter6 import table_6_2

    default = curves(gap=1.0, seed=3)
    full = table_6_2({"priors=default": default}, "questions=eig", [("sem", "base")])
    assert len(full) == 3 * 2 and (full.status != "ok").sum() == 4  # exact: a count of rows; two prior settings not run
    compact = thesis.rows_run(full)
    assert list(compact.index) == [0, 1] and set(compact.setting) == {"priors=default"}
    assert (compact.status == "ok").all() and compact.equals(full[full.setting == "priors=default"].reset_index(drop=True))
    by_setting = {s: curves(gap=1.0, seed=i) for i, s in enumerate(thesis.TABLE_4_4_SETTINGS[:2])}
    t44 = thesis.table_4_4(by_setting, "thesis")
    kept = thesis.rows_run(t44)
    assert not kept.empty and len(kept) < len(t44)
    assert set(kept.setting) <= set(by_setting) and not kept.status.str.startswith("not run").any()
    assert thesis.rows_run(thesis.table_4_3(None, "thesis")).empty


def test_readings_table_against_scipy() -> None:
    res = curves(gap=0.3, seed=9)
    opts = {"thesis": {"a_referent": "set", "task_theory": "stored", "support_fallback": "random"},
            "previous": {"a_referent": "member", "task_theory": "hypothetical", "support_fallback": "first"}}
    table = thesis.readings_table({"previous": res}, opts)
    assert table.reading.tolist() == ["thesis", "thesis", "previous", "previous"]
    assert table.status.tolist() == ["not run", "not run", "ok", "ok"]
    for row, metric in zip(table.iloc[2:].itertuples(), ("cum_reward", "mean_f1"), strict=True):
        p, p_final = scipy_curve_p(res, metric)
        last = res[res.task == TASKS - 1].pivot(index="run", columns="agent", values=metric)
        assert row.p_value_final == pytest.approx(p_final, rel=1e-12) and row.p_value == pytest.approx(p, rel=1e-12)
        assert row.final_difference == pytest.approx((last["sem"] - last["base"]).mean(), abs=1e-12)
        assert row.support_fallback == "first"


@pytest.mark.parametrize("findings", [thesis.TABLE_4_3, thesis.TABLE_4_4, thesis.TABLE_5_1, thesis.TABLE_6_2,
                                      thesis.TABLE_6_2_BY_TASKS])
def test_thesis_data_is_consistent(findings) -> None:
    """A claim of (non-)significance agrees with the thesis's own p-value; sweep settings are in the grid."""
    for f in findings:
        if f.thesis_p is not None and {"significant", "greater", "less"} & set(f.claims):
            assert f.thesis_p < 0.05, f
        if "not_significant" in f.claims:  # the thesis's "later not conclusive" gives no p-value
            assert (f.thesis_p is not None and f.thesis_p >= 0.05) or (f.thesis_p is None and f.tasks), f
        if f.table == "4.4":
            assert set(f.settings) <= set(thesis.TABLE_4_4_SETTINGS)
    assert not math.isnan(sum(v.mean for v in thesis.TABLE_6_4))


# the thesis's Table 6.2, cell by cell: prior setting -> comparison -> (p on cR, p on mF1)
THESIS_6_2 = {
    "default": {"sem-base": (1e-22, 1e-30), "sem-corr": (4e-26, 3e-42), "base-corr": (1e-21, 4e-8)},
    "optimistic": {"sem-base": (0.7, 5e-37), "sem-corr": (4e-28, 3e-32), "base-corr": (1e-26, 0.9)},
    "pessimistic": {"sem-base": (0.7, 3e-17), "sem-corr": (3e-28, 2e-6), "base-corr": (7e-25, 9e-14)},
}


def test_table_6_2_has_all_18_cells_with_the_thesis_values() -> None:
    from itl.experiments.thesis.chapter6 import table_6_2

    keys = [(f.settings, f.comparison, f.metric) for f in thesis.TABLE_6_2]
    assert len(keys) == len(set(keys)) == 18  # one finding per cell: chapter 6 looks them up by cell
    rng = np.random.default_rng(5)
    res = frame({a: {"cum_reward": rng.normal(k, 1, (RUNS, TASKS)), "mean_f1": rng.normal(0.1 * k, 0.05, (RUNS, TASKS))}
                 for k, a in enumerate(("corr", "base", "sem"))})
    pairs = [("sem", "base"), ("sem", "corr"), ("base", "corr")]
    table = table_6_2({f"priors={s}": res for s in THESIS_6_2}, "thesis", pairs)
    assert len(table) == 18 and (table.status == "ok").all()
    for row in table.itertuples():
        p_cr, p_mf = THESIS_6_2[row.setting.removeprefix("priors=")][row.comparison]
        assert row.thesis_p == (p_cr if row.metric == "cR" else p_mf)
        a, b = row.comparison.split("-")
        assert row.finding == (f"π_{a} > π_{b}, p < 0.05" if row.thesis_p < 0.05 else "not significant")
        # sem > base > corr by a wide margin everywhere: the matches are exactly the thesis's significant cells
        assert row.finding_matched is (row.thesis_p < 0.05)
    # the same gaps the other way (corr > base > sem): significant, but the wrong way, so never a match
    flipped = res.assign(agent=res.agent.map({"corr": "sem", "sem": "corr", "base": "base"}))
    wrong = table_6_2({f"priors={s}": flipped for s in THESIS_6_2}, "thesis", pairs)
    sig = wrong[wrong.thesis_p < 0.05]
    assert (sig.significant == True).all() and (sig.mean_difference < 0).all()  # noqa: E712
    assert not sig.finding_matched.any()


LONG = 60


def long_frame(early_gap: float, late_gap: float, tasks: int = LONG, seed: int = 0) -> pd.DataFrame:
    """π_sem and π_base over ``tasks`` tasks: π_sem's cR ahead by ``early_gap`` on tasks 0-19 and by
    ``late_gap`` after; with late_gap 0 the later differences are ± pairs (mean exactly 0, p = 1)."""
    rng = np.random.default_rng(seed)
    base = rng.normal(0, 1, (RUNS, tasks))
    noise = rng.normal(0, 0.3, (RUNS, tasks))
    noise[:, 20::2] = -noise[:, 21::2]  # (tasks is even)
    sem = base + noise + np.where(np.arange(tasks) < 20, early_gap, late_gap)
    rows = [{"run": r, "agent": a, "task": t, "cum_reward": float(m[r, t]), "mean_f1": 0.5}
            for a, m in (("sem", sem), ("base", base)) for r in range(RUNS) for t in range(tasks)]
    return pd.DataFrame(rows).sample(frac=1.0, random_state=1).reset_index(drop=True)


def _scipy_p(res: pd.DataFrame, lo: int, hi: int) -> float:
    sub = res[(res.task >= lo) & (res.task < hi)].sort_values(["agent", "run", "task"])
    a, b = (sub[sub.agent == x].cum_reward.to_numpy() for x in ("sem", "base"))
    return float(stats.ttest_rel(a, b).pvalue)


def test_first_20_tasks_and_later_claims_use_those_tasks_alone() -> None:
    res = long_frame(early_gap=1.0, late_gap=0.0)
    table = thesis.table_6_2_by_tasks({"priors=optimistic": res, "priors=pessimistic": res}, "thesis")
    assert list(table.columns) == thesis.TABLE_COLUMNS
    assert table.setting.tolist() == ["priors=optimistic, tasks 0-19", "priors=optimistic, tasks 20-59",
                                      "priors=pessimistic, tasks 0-19", "priors=pessimistic, tasks 20-59"]
    assert set(table.metric) == {"cR"} and set(table.comparison) == {"sem-base"} and table.thesis_p.isna().all()
    for row, (lo, hi) in zip(table.itertuples(), [(0, 20), (20, 60)] * 2, strict=True):
        assert row.p_value == pytest.approx(_scipy_p(res, lo, hi), rel=1e-12) and row.status == "ok"
        last = res[res.task == hi - 1].pivot(index="run", columns="agent", values="cum_reward")
        assert row.final_difference == pytest.approx((last["sem"] - last["base"]).mean(), abs=1e-12)
        assert row.finding_matched is True
    assert table.p_value[0] < 1e-10 and table.p_value[1] == pytest.approx(1.0, abs=1e-12)
    # the whole curve mixes both parts: its p is neither
    whole = thesis.comparison_stats(res, "sem", "base", "cum_reward")["p_value"]
    assert whole == pytest.approx(_scipy_p(res, 0, LONG), rel=1e-12) and whole != table.p_value[0]
    # a gap that persists makes "not conclusive later" fail; a stream too short to hold tasks 20-59, or a
    # setting not run, gives no verdict
    persists = thesis.table_6_2_by_tasks({"priors=optimistic": long_frame(1.0, 1.0)}, "thesis")
    assert persists.finding_matched.tolist() == [True, False, "", ""]
    assert persists.status.tolist()[2:] == ["not run: priors=pessimistic"] * 2
    short = thesis.table_6_2_by_tasks({"priors=optimistic": long_frame(1.0, 0.0, tasks=30)}, "thesis")
    assert short.status[0] == "ok" and short.status[1] == "not run: priors=optimistic tasks 20-59"
    assert short.finding_matched[1] == "" and math.isnan(short.p_value[1])


def test_a_task_range_must_be_nonempty() -> None:
    with pytest.raises(ValueError, match="task range"):
        thesis.Finding("6.2", ("priors=default",), "cum_reward", "sem-base", ("greater",), None, "x", (20, 20))
