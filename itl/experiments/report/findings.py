"""The thesis's results as data, each finding a checkable predicate, and the tables that set
ours beside them (``table_4_3.csv``, ``table_4_4.csv``, ``readings.csv``).

A :class:`Finding` states what the thesis reports about one setting × metric — its p-value where the
thesis gives one (read from :mod:`itl.experiments.report.thesis_values` by the finding's id), and a claim: the
direction and significance (``greater`` / ``less``: π_a above / below π_b with p < 0.05 on the curve test, so
that a significant gap the wrong way is not a match; ``significant`` where the thesis states no direction;
``not_significant``), a final-value claim (``final_below``: π_a's last
value below π_b's), a per-agent claim (``falls``: the agent's mean cR ends below its start, 0;
``ends_positive``), or a trend across the settings of a sweep (``grows``: the mean curve difference
increases along the settings; ``weaker``: the last setting's p-value is larger than the first's).
Significance is the thesis's: the paired t-test on the learning curves (pairs = run × task index, the
"curve test").  Beside it, the run-level test (pairs = runs, each run's mean over its curve: ``p_value_runs``,
since a run's task points are strongly autocorrelated the curve test is liberal) and the test on final values
(pairs = runs).  A finding about part of the stream
(``tasks``: the first 20 tasks, say) has both tests on those tasks alone.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import pandas as pd

from itl.experiments.report.statistics import curve_matrix, final_paired_test, paired_test, run_paired_test
from itl.experiments.report.thesis_values import (
    TABLE_4_4_IDS,
    TABLE_5_1_IDS,
    TABLE_6_2_IDS,
    TABLE_6_4_NUMBERS,
    thesis_p,
)

ALPHA = 0.05
METRICS = ("cum_reward", "mean_f1")
METRIC_NAMES = {"cum_reward": "cR", "mean_f1": "mF1"}
MAIN = "main"  # the default protocol: 2 tasks per scene, 6-8 objects, quantifier probability 0.7
CLAIMS = ("greater", "less", "significant", "not_significant", "final_below", "falls", "ends_positive", "grows", "weaker")


@dataclass(frozen=True)
class Finding:
    """One reported result.  ``comparison`` is ``"a-b"`` (agents) or one agent; ``settings`` the sweep
    settings it is about (one, or several for a trend); ``claims`` must all hold for a match; ``tasks``,
    when given, the task indices (start, stop), stop excluded, the claim is about: its statistics are of
    those tasks alone (the thesis's claims about the first tasks of a stream and the later ones)."""

    table: str
    settings: tuple[str, ...]
    metric: str
    comparison: str
    claims: tuple[str, ...]
    thesis_p: float | None
    statement: str
    tasks: tuple[int, int] | None = None
    id: str = ""  # the thesis finding's id (thesis_values), "" for ours only

    def __post_init__(self) -> None:
        bad = [c for c in self.claims if c not in CLAIMS]
        if bad or self.metric not in METRICS:
            raise ValueError(f"finding {self.statement!r}: unknown claims {bad} or metric {self.metric!r}")
        if self.tasks is not None and not 0 <= self.tasks[0] < self.tasks[1]:
            raise ValueError(f"finding {self.statement!r}: task range {self.tasks} is empty or negative")

    @property
    def setting(self) -> str:
        setting = self.settings[0] if len(self.settings) == 1 else " < ".join(self.settings)
        return setting if self.tasks is None else f"{setting}, {task_range_text(self.tasks)}"

    def check(self, stats: Mapping[str, Mapping[str, float]]) -> bool | None:
        """Whether the claims hold for ``stats`` (setting -> :func:`comparison_stats` or
        :func:`agent_stats` of this finding's metric); None when a setting is missing."""
        if any(s not in stats for s in self.settings):
            return None
        first, last = stats[self.settings[0]], stats[self.settings[-1]]
        ok = True
        for claim in self.claims:
            if claim == "greater":
                ok &= first["p_value"] < ALPHA and first["mean_difference"] > 0
            elif claim == "less":
                ok &= first["p_value"] < ALPHA and first["mean_difference"] < 0
            elif claim == "significant":
                ok &= first["p_value"] < ALPHA
            elif claim == "not_significant":
                ok &= not first["p_value"] < ALPHA
            elif claim == "final_below":
                ok &= first["final_difference"] < 0
            elif claim == "falls":
                ok &= first["final_mean"] < 0
            elif claim == "ends_positive":
                ok &= first["final_mean"] > 0
            elif claim == "grows":
                diffs = [stats[s]["mean_difference"] for s in self.settings]
                ok &= all(b > a for a, b in zip(diffs, diffs[1:], strict=False))
            elif claim == "weaker":
                ok &= last["p_value"] > first["p_value"]
        return bool(ok)


def task_range_text(tasks: tuple[int, int]) -> str:
    """``(0, 20)`` -> ``"tasks 0-19"``: the range as a row's setting names it."""
    return f"tasks {tasks[0]}-{tasks[1] - 1}"


def _f(table: str, setting: str | tuple[str, ...], metric: str, comparison: str, claims: str, p: float | str | None,
       statement: str, tasks: tuple[int, int] | None = None, id: str = "") -> Finding:
    """A finding; ``p`` a finding id reads the thesis's p-value (and sets ``id``)."""
    settings = (setting,) if isinstance(setting, str) else tuple(setting)
    if isinstance(p, str):
        id, p = p, thesis_p(p)
    return Finding(table, settings, metric, comparison, tuple(claims.split()), p, statement, tasks, id)


CR, MF1 = "cum_reward", "mean_f1"
TPS = ("tasks_per_scene=1", "tasks_per_scene=2", "tasks_per_scene=3")
OBJ = ("objects=4-6", "objects=6-8", "objects=8-10")
QP = ("quantifier_prob=0.5", "quantifier_prob=0.7", "quantifier_prob=0.9")

TABLE_4_3: tuple[Finding, ...] = (
    _f("4.3", MAIN, CR, "sem-base", "greater", "T4.3-01", "π_sem > π_base on cR, p < 0.05"),
    _f("4.3", MAIN, MF1, "sem-base", "greater", "T4.3-02", "π_sem > π_base on mF1, p < 0.05"),
    _f("4.3", MAIN, CR, "sem", "falls", None, "π_sem's cR falls over the 60 tasks (ends below 0)", id="F4.3-01"),
    _f("4.3", MAIN, CR, "base", "falls", None, "π_base's cR falls over the 60 tasks (ends below 0)", id="F4.3-01"),
)

_T44_SETTINGS = {"1 task per scene": TPS[0], "2 tasks per scene": TPS[1], "3 tasks per scene": TPS[2],
                 "4-6 objects": OBJ[0], "6-8 objects": OBJ[1], "8-10 objects": OBJ[2],
                 "quantifier prob. 0.5": QP[0], "quantifier prob. 0.7": QP[1], "quantifier prob. 0.9": QP[2]}


def _t44(words: str, metric: str, id: str) -> Finding:
    """A Table 4.4 cell: π_sem above π_base (p < 0.05), or not significant where the thesis's p is ≥ 0.05."""
    name = METRIC_NAMES[metric]
    if thesis_p(id) < ALPHA:
        return _f("4.4", _T44_SETTINGS[words], metric, "sem-base", "greater", id, f"π_sem > π_base on {name}, p < 0.05")
    return _f("4.4", _T44_SETTINGS[words], metric, "sem-base", "not_significant", id, f"not significant on {name}")


TABLE_4_4: tuple[Finding, ...] = tuple(
    _t44(words, CR if m == "cR" else MF1, id) for (words, m), id in TABLE_4_4_IDS.items()) + (
    _f("4.4", TPS, MF1, "sem-base", "grows", None, "the mF1 gap grows with tasks per scene", id="F4.4-02"),
    _f("4.4", (OBJ[1], OBJ[2]), MF1, "sem-base", "weaker", None, "8-10 objects weaker than 6-8 on mF1"),
    _f("4.4", QP[2], MF1, "sem-base", "final_below", None, "π_sem's final mF1 below π_base's", id="F4.6-03"),
)
# the settings and metrics of Table 4.4 that the thesis gives no value for still get a row
TABLE_4_4_SETTINGS: tuple[str, ...] = TPS + OBJ + QP


def _pair(table: str, setting: str, comparison: str, metric: str, id: str, direction: str | None) -> Finding:
    """A pairwise cell with the thesis's p ``id``: not significant where p ≥ 0.05; otherwise significant in
    ``direction`` (``"a"``: π_a above π_b, ``"b"``: below, None: the thesis states none)."""
    if thesis_p(id) >= ALPHA:
        return _f(table, setting, metric, comparison, "not_significant", id, "not significant")
    a, b = comparison.split("-")
    if direction is None:
        return _f(table, setting, metric, comparison, "significant", id, "significant (no direction stated)")
    hi, lo = (a, b) if direction == "a" else (b, a)
    return _f(table, setting, metric, comparison, "greater" if direction == "a" else "less", id,
              f"π_{hi} > π_{lo}, p < 0.05")


# the direction of each Table 5.1 cell: π_sem above every other agent (§5.4.2, Fig. 5.2); π_mix2 above π_base and
# π_mix1 on cR (Fig. 5.2a: it ends above 0, they do not) and on mF1 above π_base (FSA grounding, Fig. 5.2b); the
# text states none for base-mix1 mF1
_T51_DIRECTION = {("sem-base", "cR"): "a", ("sem-base", "mF1"): "a", ("sem-mix1", "cR"): "a",
                  ("sem-mix1", "mF1"): "a", ("sem-mix2", "cR"): "a", ("sem-mix2", "mF1"): "a",
                  ("base-mix2", "cR"): "b", ("base-mix2", "mF1"): "b", ("mix1-mix2", "cR"): "b"}
TABLE_5_1: tuple[Finding, ...] = tuple(
    _pair("5.1", MAIN, c, CR if m == "cR" else MF1, id, _T51_DIRECTION.get((c, m)))
    for (c, m), id in TABLE_5_1_IDS.items()) + (
    _f("5.1", MAIN, CR, "sem", "ends_positive", None, "Fig. 5.2: π_sem ends with cR > 0", id="F5.2-02"),
    _f("5.1", MAIN, CR, "mix2", "ends_positive", None, "Fig. 5.2: π_mix2 ends with cR > 0", id="F5.2-02"),
)

# §4.4, citing the NAACL 2022 paper: the full referential expression beats its head alone; the thesis gives
# the claim (p < 0.05), not a p-value, and no table: ours is written as "4.4-relational"
RELATIONAL: tuple[Finding, ...] = (
    _f("4.4-relational", MAIN, CR, "sem-head", "greater", None, "π_sem > π_head on cR, p < 0.05", id="S4.4-02"),
    _f("4.4-relational", MAIN, MF1, "sem-head", "greater", None, "π_sem > π_head on mF1, p < 0.05", id="S4.4-02"),
)

# all 18 cells: prior setting × comparison × (cR, mF1); where significant, the first agent above the second
# (§6.4.2: π_sem above both, both conversational agents above π_corr)
TABLE_6_2: tuple[Finding, ...] = tuple(
    _pair("6.2", f"priors={s}", c, CR if m == "cR" else MF1, id, "a") for (s, c, m), id in TABLE_6_2_IDS.items())
# §6's text on the biased priors: π_sem leads π_base over the first 20 tasks, later the cR gap is not
# conclusive (no p-values given); separate from TABLE_6_2, whose rows are one per setting × comparison × metric
FIRST_TASKS, LATER_TASKS = (0, 20), (20, 60)
TABLE_6_2_BY_TASKS: tuple[Finding, ...] = tuple(
    f for setting in ("priors=optimistic", "priors=pessimistic") for f in (
        _f("6.2", setting, CR, "sem-base", "greater", None, "π_sem > π_base on cR over the first 20 tasks, "
           "p < 0.05", FIRST_TASKS, id="F6.34-03"),
        _f("6.2", setting, CR, "sem-base", "not_significant", None, "later, the cR gap is not conclusive",
           LATER_TASKS, id="F6.34-03")))
TABLE_6_2_NOTES = ("Optimistic priors pull π_base's mF1 down to π_corr's (the base-corr mF1 row under "
                   "optimistic priors: not significant).",)


@dataclass(frozen=True)
class ReportedValue:
    """A mean ± 95% CI the thesis prints (Table 6.4, fruit domain, real robot); ``marked`` = its asterisk."""

    agent: str
    metric: str
    mean: float
    ci: float
    marked: bool = False


TABLE_6_4: tuple[ReportedValue, ...] = tuple(
    ReportedValue(agent, CR if m == "cR" else MF1, mean, ci, marked)
    for (agent, m), (mean, ci, marked) in TABLE_6_4_NUMBERS.items())


# ---- our side: statistics of results frames ----------------------------------------------------------

def comparison_stats(results: pd.DataFrame, a: str, b: str, metric: str) -> dict[str, float]:
    """Curve test (pairs = run × task), run-level test (pairs = runs, each run's curve mean) and final-value
    test (pairs = runs) of π_a − π_b on ``metric``."""
    p, diff = paired_test(results, a, b, metric)
    p_runs = run_paired_test(results, a, b, metric)
    p_final, gap = final_paired_test(results, a, b, metric)
    return {"p_value": p, "mean_difference": diff, "p_value_runs": p_runs, "p_value_final": p_final,
            "final_difference": gap}


def agent_stats(results: pd.DataFrame, agent: str, metric: str) -> dict[str, float]:
    """The agent's mean over runs of its last value."""
    return {"final_mean": float(curve_matrix(results, agent, metric)[:, -1].mean())}


def _stats(results: pd.DataFrame, comparison: str, metric: str) -> dict[str, float]:
    if "-" in comparison:
        a, b = comparison.split("-")
        return comparison_stats(results, a, b, metric)
    return agent_stats(results, comparison, metric)


TABLE_COLUMNS = ["table", "id", "reading", "setting", "metric", "comparison", "finding", "thesis_p", "p_value",
                 "mean_difference", "p_value_runs", "p_value_final", "final_difference", "final_mean", "significant",
                 "finding_matched", "ours", "status"]


def _ours(comparison: str, metric: str, settings: Sequence[str], stats: Mapping[str, Mapping[str, float]]) -> str:
    """Our side in words: the gap and both p-values, an agent's final value, or a trend along settings."""
    if any(s not in stats for s in settings):
        return ""
    if len(settings) > 1:
        diffs = " → ".join(f"{stats[s]['mean_difference']:.3g}" for s in settings)
        ps = " → ".join(f"{stats[s]['p_value']:.2g}" for s in settings)
        return f"curve gap {diffs}; curve p {ps}"
    one = stats[settings[0]]
    if "-" not in comparison:
        return f"π_{comparison} ends at {METRIC_NAMES[metric]} {one['final_mean']:.3g}"
    return (f"curve gap {one['mean_difference']:+.3g} (curve p {one['p_value']:.2g}, run-level p "
            f"{one['p_value_runs']:.2g}); final gap {one['final_difference']:+.3g} (p {one['p_value_final']:.2g})")


def tasks_in_range(results: pd.DataFrame, tasks: tuple[int, int]) -> pd.DataFrame | None:
    """The rows of tasks start..stop-1; None unless every agent and run played every task of the range
    (a claim about tasks 20-59 is not checked on a 30-task stream)."""
    sub = results[(results["task"] >= tasks[0]) & (results["task"] < tasks[1])]
    played = sub.groupby(["run", "agent"])["task"].nunique()
    if sub.empty or (played != tasks[1] - tasks[0]).any():
        return None
    return sub


def _row(finding: Finding | None, table: str, reading: str, setting: str, metric: str, comparison: str,
         by_setting: Mapping[str, pd.DataFrame]) -> dict[str, Any]:
    settings = finding.settings if finding else (setting,)
    if finding is not None and finding.tasks is not None:
        ranged = {s: tasks_in_range(by_setting[s], finding.tasks) for s in settings if s in by_setting}
        missing = [s if s not in ranged else f"{s} {task_range_text(finding.tasks)}"
                   for s in settings if ranged.get(s) is None]
        by_setting = {s: r for s, r in ranged.items() if r is not None}
    else:
        missing = [s for s in settings if s not in by_setting]
    stats = {s: _stats(by_setting[s], comparison, metric) for s in settings if s in by_setting}
    one = stats.get(settings[0], {}) if len(settings) == 1 else {}
    nan = float("nan")
    p = one.get("p_value", nan)
    matched = finding.check(stats) if finding else None
    return {"table": table, "id": finding.id if finding else "", "reading": reading, "setting": finding.setting if finding else setting,
            "metric": METRIC_NAMES[metric], "comparison": comparison,
            "finding": finding.statement if finding else "(no thesis value)",
            "thesis_p": finding.thesis_p if finding and finding.thesis_p is not None else nan,
            "p_value": p, "mean_difference": one.get("mean_difference", nan),
            "p_value_runs": one.get("p_value_runs", nan), "p_value_final": one.get("p_value_final", nan), "final_difference": one.get("final_difference", nan),
            "final_mean": one.get("final_mean", nan),
            "significant": "" if math.isnan(p) else bool(p < ALPHA),
            "finding_matched": "" if matched is None else matched,
            "ours": _ours(comparison, metric, settings, stats),
            "status": "not run: " + ", ".join(missing) if missing else "ok"}


def rows_run(table: pd.DataFrame) -> pd.DataFrame:
    """The rows of a findings or readings table whose settings were all run (``status`` "ok"), renumbered
    from 0: the compact view a notebook shows.  The CSVs keep every row, those not run included."""
    return table[table["status"] == "ok"].reset_index(drop=True)


def findings_table(findings: Sequence[Finding], by_setting: Mapping[str, pd.DataFrame], reading: str,
                   grid: Sequence[str] = (), table: str | None = None, comparison: str = "sem-base"
                   ) -> pd.DataFrame:
    """One row per finding, plus one per ``grid`` setting × metric no finding covers (our values only)."""
    table = table or (findings[0].table if findings else "")
    rows = [_row(f, f.table, reading, f.setting, f.metric, f.comparison, by_setting) for f in findings]
    covered = {(f.settings[0], f.metric) for f in findings
               if len(f.settings) == 1 and f.comparison == comparison and f.tasks is None}
    for s in grid:
        for metric in METRICS:
            if (s, metric) not in covered:
                rows.append(_row(None, table, reading, s, metric, comparison, by_setting))
    order = {s: i for i, s in enumerate(grid)}
    metric_order = {METRIC_NAMES[m]: i for i, m in enumerate(METRICS)}
    frame = pd.DataFrame(rows, columns=TABLE_COLUMNS)
    # by setting (grid order), a trend after the settings it spans, cR before mF1; findings order otherwise
    keys = [(order.get(s.split(" < ")[-1], -1), " < " in s, metric_order[m])
            for s, m in zip(frame["setting"], frame["metric"], strict=True)]
    idx = sorted(range(len(keys)), key=keys.__getitem__) if grid else list(range(len(keys)))
    return frame.iloc[idx].reset_index(drop=True)


BEYOND_THESIS = "beyond the thesis (no thesis value)"


def beyond_thesis_rows(by_setting: Mapping[str, pd.DataFrame | None], reading: str, table: str,
                       comparison: str = "sem-base") -> pd.DataFrame:
    """Rows of settings the thesis did not run (ours only, one per setting × metric), labelled as such;
    a setting whose results are ``None`` is "not run"."""
    rows = findings_table((), {s: r for s, r in by_setting.items() if r is not None}, reading,
                          grid=list(by_setting), table=table, comparison=comparison)
    rows["finding"] = BEYOND_THESIS
    return rows


def table_4_3(results: pd.DataFrame | None, reading: str) -> pd.DataFrame:
    """Table 4.3 (π_sem vs π_base, default protocol) with the thesis's p-values beside ours."""
    return findings_table(TABLE_4_3, {} if results is None else {MAIN: results}, reading)


def relational_table(results: pd.DataFrame | None, reading: str) -> pd.DataFrame:
    """The §4.4 (NAACL 2022) claim, π_sem above π_head with relational instructions, beside ours."""
    return findings_table(RELATIONAL, {} if results is None else {MAIN: results}, reading)


def table_4_4(by_setting: Mapping[str, pd.DataFrame], reading: str) -> pd.DataFrame:
    """Table 4.4 (the sweeps): every setting × metric, with the thesis's p-value and claim where given."""
    return findings_table(TABLE_4_4, by_setting, reading, grid=TABLE_4_4_SETTINGS)


def table_6_2_by_tasks(by_setting: Mapping[str, pd.DataFrame], reading: str) -> pd.DataFrame:
    """The thesis's claims on parts of the stream under the biased priors (π_sem ahead of π_base on cR over
    the first 20 tasks, not conclusive over tasks 20-59): Table 6.2's columns, the range in ``setting``."""
    return findings_table(TABLE_6_2_BY_TASKS, by_setting, reading)


READINGS_COLUMNS = ["reading", "a_referent", "task_theory", "support_fallback", "feature_noise", "metric",
                    "final_difference",
                    "p_value_final", "mean_difference", "p_value", "p_value_runs", "significant", "status"]


def readings_table(by_reading: Mapping[str, pd.DataFrame | None], options: Mapping[str, Mapping[str, str]]
                   ) -> pd.DataFrame:
    """The π_sem − π_base gap (final value and curve) and its p per reading; ``None`` = not run."""
    rows = []
    nan = float("nan")
    for name, opts in options.items():
        results = by_reading.get(name)
        for metric in METRICS:
            s = comparison_stats(results, "sem", "base", metric) if results is not None else {}
            p = s.get("p_value", nan)
            rows.append({"reading": name, **{k: opts.get(k, "") for k in READINGS_COLUMNS[1:5]},
                         "metric": METRIC_NAMES[metric], "final_difference": s.get("final_difference", nan),
                         "p_value_final": s.get("p_value_final", nan), "mean_difference": s.get("mean_difference", nan),
                         "p_value": p, "p_value_runs": s.get("p_value_runs", nan),
                         "significant": "" if math.isnan(p) else bool(p < ALPHA),
                         "status": "ok" if results is not None else "not run"})
    return pd.DataFrame(rows, columns=READINGS_COLUMNS)
