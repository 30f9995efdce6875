"""One verdict per thesis finding and reading, computed from the result CSVs (the scoreboard's cells).

A :class:`Verdict` is ours in words, the curve test (pairs = run × task, the thesis's) and the run-level test
(pairs = runs, each run's curve mean) where the finding is a comparison, and ``matched``: ``yes`` / ``no``
(direction-aware: a claim of π_a above π_b is not matched by a significant gap the other way), ``calibrated``
(the protocol was tuned to reach this value: not a finding), ``n/a`` (the value is an input of this reading)
or ``not run``.  Each scorer in :data:`SCORERS` reads the thesis's value from
:mod:`itl.experiments.report.thesis_values` where it needs one, never a number typed here.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd
from scipy import stats as sps

from itl.experiments.report import findings as F
from itl.experiments.report.results_folder import ResultsFolder
from itl.experiments.report.statistics import curve_matrix, mean_ci, paired_test, run_paired_test
from itl.experiments.report.thesis_values import TABLE_6_4_IDS, TABLE_6_4_NUMBERS, value

YES, NO, CALIBRATED, NA, NOT_RUN = "yes", "no", "calibrated", "n/a", "not run"


@dataclass(frozen=True)
class Verdict:
    """Our side of one finding under one reading."""

    ours: str
    matched: str
    curve: str = ""
    run_level: str = ""
    matched_run_level: str = ""
    right_way: bool = False  # the gap points the thesis's way but is not significant (a sample-size question)
    cause: str = ""  # a cause class the scorer knows (e.g. perception), with its evidence after ": "


def _yn(ok: bool | None) -> str:
    return NOT_RUN if ok is None else YES if ok else NO


def _p(p: float) -> str:
    return "n/a" if math.isnan(p) else f"{p:.2g}"


def combine(parts: Sequence[Verdict]) -> Verdict:
    """All parts must match; ``not run`` if any is."""
    def allof(values: list[str]) -> str:
        if NOT_RUN in values:
            return NOT_RUN
        scored = [v for v in values if v in (YES, NO)]
        return "" if not scored else YES if all(v == YES for v in scored) else NO

    return Verdict(ours="; ".join(v.ours for v in parts if v.ours),
                   matched=allof([v.matched for v in parts]),
                   curve="; ".join(v.curve for v in parts if v.curve),
                   run_level="; ".join(v.run_level for v in parts if v.run_level),
                   matched_run_level=allof([v.matched_run_level for v in parts if v.matched_run_level]),
                   right_way=any(v.right_way for v in parts) and all(v.matched == YES or v.right_way for v in parts),
                   cause=next((v.cause for v in parts if v.cause), ""))


# ---- comparisons through the findings of itl.experiments.report.findings ----------------------------------

def _results_of(f: F.Finding, rf: ResultsFolder, reading: str, setting: str) -> pd.DataFrame | None:
    if f.table in ("4.3", "4.4"):
        return rf.chapter4(reading, setting)
    if f.table == "4.4-relational":
        return rf.relational()
    if f.table == "5.1":
        return rf.chapter5(reading)
    return rf.rearrangement(reading, setting.split("=")[1])


def finding_verdict(f: F.Finding, rf: ResultsFolder, reading: str) -> Verdict:
    """A finding of the per-table modules, checked under the curve test and again under the run-level test."""
    by_setting = {}
    for s in f.settings:
        res = _results_of(f, rf, reading, s)
        if res is not None and f.tasks is not None:
            res = F.tasks_in_range(res, f.tasks)
        if res is None:
            return Verdict(ours=f"{f.setting}: not run", matched=NOT_RUN)
        by_setting[s] = res
    stats = {s: F._stats(r, f.comparison, f.metric) for s, r in by_setting.items()}
    name = F.METRIC_NAMES[f.metric]
    label = f"{f.comparison} {name}" + ("" if f.settings == (F.MAIN,) else f" at {f.setting}")
    matched = f.check(stats)
    if "-" not in f.comparison:
        return Verdict(ours=f"{label}: ends at {stats[f.settings[0]]['final_mean']:.3g}", matched=_yn(matched))
    run_stats = {s: {**v, "p_value": v["p_value_runs"]} for s, v in stats.items()}
    one = stats[f.settings[0]]
    if len(f.settings) > 1:
        gaps = " → ".join(f"{stats[s]['mean_difference']:+.3g}" for s in f.settings)
        return Verdict(ours=f"{label}: gap {gaps}", matched=_yn(matched),
                       curve=f"{label}: curve p " + " → ".join(_p(stats[s]["p_value"]) for s in f.settings),
                       run_level=f"{label}: run-level p " + " → ".join(_p(stats[s]["p_value_runs"]) for s in f.settings),
                       matched_run_level=_yn(f.check(run_stats)))
    sign = {"greater": 1, "less": -1}
    want = next((sign[c] for c in f.claims if c in sign), 0)
    right_way = bool(want) and not matched and one["mean_difference"] * want > 0
    return Verdict(ours=f"{label}: gap {one['mean_difference']:+.3g}", matched=_yn(matched),
                   curve=f"{label}: p {_p(one['p_value'])}", run_level=f"{label}: p {_p(one['p_value_runs'])}",
                   matched_run_level=_yn(f.check(run_stats)), right_way=right_way)


FINDINGS: tuple[F.Finding, ...] = (F.TABLE_4_3 + F.TABLE_4_4 + F.RELATIONAL + F.TABLE_5_1 + F.TABLE_6_2
                                   + F.TABLE_6_2_BY_TASKS)


def by_id(id: str) -> list[F.Finding]:
    return [f for f in FINDINGS if f.id == id]


def findings_of(*ids: str) -> Callable[[ResultsFolder, str], Verdict]:
    """The scorer of ids whose findings the per-table modules define (all must hold)."""
    fs = [f for i in ids for f in by_id(i)]
    if not fs:
        raise ValueError(f"no finding with id {ids}")
    return lambda rf, reading: combine([finding_verdict(f, rf, reading) for f in fs])


# ---- the worked example (Tables 4.1, 4.2): exact inference, computed here ----------------------------------

_NUM = re.compile(r"-?\d*\.\d+|-?\d+\.?")


def _numbers(text: str) -> list[float]:
    return [float(x) for x in _NUM.findall(text.replace("−", "-"))]


def _worked() -> tuple[pd.DataFrame, pd.DataFrame]:
    from itl.experiments.thesis import worked_example as we

    beliefs = we.build_beliefs()
    return we.table_4_1_frame(we.table_4_1(beliefs)), we.table_4_2_frame(we.table_4_2(beliefs, ))


_WORKED: list[tuple[pd.DataFrame, pd.DataFrame]] = []


def worked() -> tuple[pd.DataFrame, pd.DataFrame]:
    if not _WORKED:
        _WORKED.append(_worked())
    return _WORKED[0]


TOLERANCE = 0.01  # the thesis prints two decimals


def _cells(frame: pd.DataFrame, belief: str, predicate: str, column: str) -> list[float] | None:
    rows = frame[(frame["belief"] == belief) & frame["atom"].str.startswith(predicate + "(")]
    return None if rows.empty else [float(v) for v in rows.sort_values("atom")[column]]


def _close(ours: Sequence[float], printed: Sequence[float]) -> bool:
    return len(ours) == len(printed) and all(abs(a - b) <= TOLERANCE for a, b in zip(ours, printed, strict=True))


def cells_4_1(id: str, predicate: str, column: str) -> Callable[[ResultsFolder, str], Verdict]:
    """Table 4.1: the printed values per belief ("b1 .50 1 ...; b2 ..."), "—" (unaware) where not printed."""
    def score(rf: ResultsFolder, reading: str) -> Verdict:
        t41 = worked()[0]
        printed = {part.split()[0]: _numbers(" ".join(part.split()[1:4 + 1]))
                   for part in value(id).value.split(";") if part.strip()[:1] == "b"}
        ok, ours = True, []
        for belief in ("b1", "b2", "b23"):
            mine = _cells(t41, belief, predicate, column)
            ours.append(f"{belief} " + ("—" if mine is None else " ".join(f"{v:.2f}" for v in mine)))
            ok &= (mine is None) if belief not in printed else (mine is not None and _close(mine, printed[belief]))
        return Verdict(ours="; ".join(ours), matched=_yn(ok))
    return score


def weights_4_2(id: str, belief: str, predicates: Sequence[str]) -> Callable[[ResultsFolder, str], Verdict]:
    """Table 4.2's grounded weights of ``predicates`` in ``belief`` (printed ".36 1. .33 .47" per predicate)."""
    def score(rf: ResultsFolder, reading: str) -> Verdict:
        text = value(id).value
        parts = [p.strip() for p in text.split(";")] if ";" in text else [f"{predicates[0]} {text}"]
        ok, ours = True, []
        for part in parts:
            pred, printed = part.split()[0], _numbers(" ".join(part.split()[1:]))
            mine = _cells(worked()[1], belief, pred, "grounded") or []
            ours.append(f"{pred} " + " ".join(f"{v:.2f}" for v in mine))
            ok &= _close(mine, printed)
        return Verdict(ours=f"{belief}: " + "; ".join(ours), matched=_yn(ok))
    return score


def prototypes_4_2(id: str, belief: str, predicates: Sequence[str]) -> Callable[[ResultsFolder, str], Verdict]:
    """Table 4.2's prototypes z+ / z- (printed "[.10, .70]" pairs in predicate order)."""
    def score(rf: ResultsFolder, reading: str) -> Verdict:
        printed = _numbers(value(id).value.replace("z+", "").replace("z-", ""))
        t42 = worked()[1]
        mine: list[float] = []
        for pred in predicates:
            row = t42[(t42["belief"] == belief) & t42["atom"].str.startswith(pred + "(")].iloc[0]
            mine += [float(row[c]) for c in ("z_pos_1", "z_pos_2", "z_neg_1", "z_neg_2")]
        ours = "; ".join(f"{p} [{mine[4 * i]:.2f}, {mine[4 * i + 1]:.2f}]/[{mine[4 * i + 2]:.2f}, {mine[4 * i + 3]:.2f}]"
                         for i, p in enumerate(predicates))
        return Verdict(ours=f"{belief}: {ours}", matched=_yn(_close(mine, printed)))
    return score


def model_4_2(id: str, belief: str) -> Callable[[ResultsFolder, str], Verdict]:
    """Table 4.2's domain model (MAP_wg): the printed set, its "u" read as "o"."""
    def score(rf: ResultsFolder, reading: str) -> Verdict:
        printed = set(re.findall(r"\w+\(u\d\)", value(id).value))
        printed = {a.replace("(u", "(o") for a in printed}
        t42 = worked()[1]
        mine = set(t42[(t42["belief"] == belief) & (t42["map"].astype(int) == 1)]["atom"])
        return Verdict(ours=f"{belief}: {{{', '.join(sorted(mine))}}}", matched=_yn(mine == printed))
    return score


def blue_above_red(rf: ResultsFolder, reading: str) -> Verdict:
    """T4.2-13: in b23, blue(o1), blue(o3) above red(o1), red(o3) under the grounded weights."""
    t42 = worked()[1]
    g = {a: float(v) for a, v in zip(t42[t42["belief"] == "b23"]["atom"], t42[t42["belief"] == "b23"]["grounded"],
                                     strict=True)}
    ok = all(g[f"blue(o{i})"] > g[f"red(o{i})"] for i in (1, 3))
    return Verdict(ours=" ".join(f"blue(o{i}) {g[f'blue(o{i})']:.2f} vs red(o{i}) {g[f'red(o{i})']:.2f}" for i in (1, 3)),
                   matched=_yn(ok))


# ---- chapter 4 trends --------------------------------------------------------------------------------------

def _gap(res: pd.DataFrame, metric: str, a: str = "sem", b: str = "base") -> float:
    return paired_test(res, a, b, metric)[1]


def _sweep(rf: ResultsFolder, reading: str, settings: Sequence[str]) -> list[pd.DataFrame] | None:
    frames = [rf.chapter4(reading, s) for s in settings]
    return None if any(f is None for f in frames) else frames  # type: ignore[return-value]


def trend(settings: Sequence[str], rule: Callable[[list[float]], bool], words: str
          ) -> Callable[[ResultsFolder, str], Verdict]:
    """The sem − base curve gap along ``settings`` on cR and mF1, ``rule`` over the gaps (both metrics)."""
    def score(rf: ResultsFolder, reading: str) -> Verdict:
        frames = _sweep(rf, reading, settings)
        if frames is None:
            return Verdict(ours="not run", matched=NOT_RUN)
        parts, ok = [], True
        for metric in F.METRICS:
            gaps = [_gap(f, metric) for f in frames]
            ok &= rule(gaps)
            parts.append(f"{F.METRIC_NAMES[metric]} gap " + " → ".join(f"{g:+.3g}" for g in gaps))
        return Verdict(ours=f"{words}: " + "; ".join(parts), matched=_yn(ok))
    return score


def late_flatter(rf: ResultsFolder, reading: str) -> Verdict:
    """F4.3-03: over the last third of the tasks π_sem's cR falls less than π_base's (its mean reward higher)."""
    res = rf.chapter4(reading)
    if res is None:
        return Verdict(ours="not run", matched=NOT_RUN)
    last = res["task"].max() + 1
    late = res[res["task"] >= last - last // 3]
    p, d = paired_test(late, "sem", "base", "reward")
    return Verdict(ours=f"reward per task over tasks {last - last // 3}-{last - 1}: sem − base {d:+.3g}",
                   matched=_yn(d > 0), curve=f"p {_p(p)}", run_level=f"p {_p(run_paired_test(late, 'sem', 'base', 'reward'))}")


def quantifier_mix_alike(rf: ResultsFolder, reading: str) -> Verdict:
    """F4.6-02: each agent's final cR does not differ across the quantifier settings (one-way ANOVA over runs)."""
    frames = _sweep(rf, reading, F.QP)
    if frames is None:
        return Verdict(ours="not run", matched=NOT_RUN)
    parts, ok = [], True
    for agent in ("sem", "base"):
        groups = [curve_matrix(f, agent, "cum_reward")[:, -1] for f in frames]
        if min(len(g) for g in groups) < 2:  # no spread to test against
            return Verdict(ours="fewer than 2 runs per setting", matched=NA)
        p = float(sps.f_oneway(*groups).pvalue)
        ok &= not p < F.ALPHA
        parts.append(f"π_{agent} final cR " + " / ".join(f"{g.mean():.3g}" for g in groups) + f" (ANOVA p {_p(p)})")
    return Verdict(ours="; ".join(parts), matched=_yn(ok), run_level="; ".join(parts))


# ---- chapter 5 ---------------------------------------------------------------------------------------------

def _final(res: pd.DataFrame, agent: str) -> float:
    return float(curve_matrix(res, agent, "cum_reward")[:, -1].mean())


def ends_not_positive(rf: ResultsFolder, reading: str) -> Verdict:
    """F5.2-03: π_base and π_mix1 do not end with cR above 0."""
    res = rf.chapter5(reading)
    if res is None:
        return Verdict(ours="not run", matched=NOT_RUN)
    ends = {a: _final(res, a) for a in ("base", "mix1")}
    return Verdict(ours="; ".join(f"π_{a} ends at {v:.3g}" for a, v in ends.items()),
                   matched=_yn(all(v <= 0 for v in ends.values())))


CHAPTER_4_READING = "thesis"


def beyond_chapter_4(rf: ResultsFolder, reading: str) -> Verdict:
    """F5.2-04: chapter 4's agents (its thesis reading) end with cR ≤ 0, chapter 5's π_sem above 0."""
    ch4, ch5 = rf.chapter4(CHAPTER_4_READING), rf.chapter5(reading)
    if ch4 is None or ch5 is None:
        return Verdict(ours="not run", matched=NOT_RUN)
    e4 = {a: _final(ch4, a) for a in ("sem", "base")}
    e5 = _final(ch5, "sem")
    return Verdict(ours=f"chapter 4 ends at π_sem {e4['sem']:.3g}, π_base {e4['base']:.3g}; π_sem here {e5:.3g}",
                   matched=_yn(all(v <= 0 for v in e4.values()) and e5 > 0))


def learned_theta(rf: ResultsFolder, reading: str) -> Verdict:
    """F5.2-07: the learned θ weights expected reward more for π_sem than for π_base (θ2), the same θ1."""
    theta = rf.chapter5(reading, "theta.csv")
    if theta is None:
        return Verdict(ours="not run", matched=NOT_RUN)
    if set(theta["source"]) != {"train"}:
        return Verdict(ours="θ is the thesis's here (an input, not learned)", matched=NA)
    mean = theta.groupby("agent")[["theta_info", "theta_reward"]].mean()
    s, b = mean.loc["sem"], mean.loc["base"]
    return Verdict(ours=f"θ_sem [{s.theta_info:.2f}, {s.theta_reward:.2f}], θ_base [{b.theta_info:.2f}, "
                   f"{b.theta_reward:.2f}] (mean over runs)", matched=_yn(s.theta_reward > b.theta_reward))


FIG_5_3 = "table_5_2_fig_5_3"  # the Table 5.2 probe on the Fig. 5.3 scene (itl.experiments.thesis.table_5_2)


def dialogue_rewards(id: str, agent: str) -> Callable[[ResultsFolder, str], Verdict]:
    """Table 5.2: the agent's reward per turn in the thesis's dialogue (run 0), against the printed sequence;
    reading :data:`FIG_5_3` is the probe on the Fig. 5.3 scene, another a chapter-5 folder's seeded probe."""
    def score(rf: ResultsFolder, reading: str) -> Verdict:
        where = f"chapter5/{FIG_5_3}/" if reading == FIG_5_3 else f"chapter5/{reading}/"
        turns = rf.csv(where + "table_5_2_turns.csv")
        if turns is None:
            return Verdict(ours="not run", matched=NOT_RUN)
        mine = [float(r) for r in turns[(turns["run"] == 0) & (turns["agent"] == agent)]["reward"]]
        printed = _numbers(value(id).value.split("(")[0])
        ok = _close(mine, printed)
        return Verdict(ours=", ".join(f"{r:+.2g}" for r in mine) + f" (net {sum(mine):+.2g})", matched=_yn(ok),
                       cause="" if ok else "statistics (sample size): one dialogue on one scene (run 0); "
                       f"{where}table_5_2.txt")
    return score


# ---- chapter 6 ---------------------------------------------------------------------------------------------

def _rearr(rf: ResultsFolder, reading: str, priors: str) -> pd.DataFrame | None:
    return rf.rearrangement(reading, priors)


def default_negative(rf: ResultsFolder, reading: str) -> Verdict:
    """F6.2-01: under the default priors every agent's cR ends below 0."""
    res = _rearr(rf, reading, "default")
    if res is None:
        return Verdict(ours="not run", matched=NOT_RUN)
    ends = {a: _final(res, a) for a in sorted(set(res["agent"]))}
    return Verdict(ours="; ".join(f"π_{a} ends at {v:.3g}" for a, v in ends.items()),
                   matched=_yn(all(v < 0 for v in ends.values())))


def most_tasks(rf: ResultsFolder, reading: str) -> Verdict:
    """F6.2-03: π_sem's mean cR above π_base's at most task indices (default priors)."""
    res = _rearr(rf, reading, "default")
    if res is None:
        return Verdict(ours="not run", matched=NOT_RUN)
    ahead = (curve_matrix(res, "sem", "cum_reward").mean(0) > curve_matrix(res, "base", "cum_reward").mean(0)).mean()
    return Verdict(ours=f"π_sem ahead at {ahead:.0%} of the tasks", matched=_yn(ahead > 0.5))


def mf1_margins(rf: ResultsFolder, reading: str) -> Verdict:
    """F6.2-04: π_sem's mean mF1 above π_base's, and by more above π_corr's (read as percentage points)."""
    res = _rearr(rf, reading, "default")
    if res is None:
        return Verdict(ours="not run", matched=NOT_RUN)
    gb, gc = _gap(res, "mean_f1", "sem", "base") * 100, _gap(res, "mean_f1", "sem", "corr") * 100
    return Verdict(ours=f"sem − base {gb:+.1f} points, sem − corr {gc:+.1f} points", matched=_yn(0 < gb < gc))


def optimistic_grounding(rf: ResultsFolder, reading: str) -> Verdict:
    """F6.34-04: optimistic priors: π_base's mF1 not different from π_corr's (T6.2-12), and π_sem's mF1 as with
    the default priors (per-run curve means, Welch's t-test)."""
    opt, default = _rearr(rf, reading, "optimistic"), _rearr(rf, reading, "default")
    if opt is None or default is None:
        return Verdict(ours="not run", matched=NOT_RUN)
    base_corr = finding_verdict(by_id("T6.2-12")[0], rf, reading)
    a, b = curve_matrix(opt, "sem", "mean_f1").mean(1), curve_matrix(default, "sem", "mean_f1").mean(1)
    if np.allclose(a, a[0]) and np.allclose(b, b[0]):  # no spread in either (every run alike): t is undefined
        p = 1.0 if np.isclose(a[0], b[0]) else 0.0
    else:
        p = float(sps.ttest_ind(a, b, equal_var=False).pvalue)
    same = Verdict(ours=f"π_sem mF1 optimistic {a.mean():.3g} vs default {b.mean():.3g}", matched=_yn(not p < F.ALPHA),
                   run_level=f"π_sem optimistic vs default: p {_p(p)}", matched_run_level=_yn(not p < F.ALPHA))
    return combine([base_corr, same])


def _fruit_turns(rf: ResultsFolder, reading: str) -> pd.DataFrame | None:
    return rf.fruit(reading, "turns.csv")


PERCEPTION = ("perception: simulated detector scores in [0.4, 0.7] stand for grounding DINO on the real "
              "apples; chapter6/fruit/{reading}/traces.txt")


def fruit_trace(id: str, agent: str, task: int) -> Callable[[ResultsFolder, str], Verdict]:
    """Table 6.3: the agent's rewards in the fruit experiment's first ordering (run 0), environment ``task`` + 1."""
    def score(rf: ResultsFolder, reading: str) -> Verdict:
        turns = _fruit_turns(rf, reading)
        if turns is None:
            return Verdict(ours="not run", matched=NOT_RUN)
        sub = turns[(turns["run"] == 0) & (turns["agent"] == agent) & (turns["task"] == task)]
        mine = [float(r) for r in sub["reward"] if float(r) != 0.0]  # exact: the turns without a reward are 0
        asked = int(sub["utterance"].str.startswith("Before that").sum())
        printed = _numbers(value(id).value.split("(")[0])
        ok = _close(mine, printed)
        return Verdict(ours=" ".join(f"[{r:g}]" for r in mine) + f" (net {sum(mine):+g}), {asked} question(s)",
                       matched=_yn(ok), cause="" if ok else "statistics (sample size): one trace of one ordering, "
                       f"as the thesis prints one; chapter6/fruit/{reading}/table_6_3.txt")
    return score


def fruit_costs(rf: ResultsFolder, reading: str) -> Verdict:
    """T6.3-07: what "a granny smith" costs under Eq. 5.1 with the fruit's c_point, c_ref, and what "the two
    granny smiths" cost in the traces."""
    from itl.experiments.protocols.fruit import FRUIT_COSTS

    turns = _fruit_turns(rf, reading)
    if turns is None:
        return Verdict(ours="not run", matched=NOT_RUN)
    asked = turns.index[turns["utterance"] == "Before that, show me the two granny smiths."]
    two = sorted({float(turns.loc[i + 1, "reward"]) for i in asked})
    one = -(FRUIT_COSTS.point + FRUIT_COSTS.ref)
    printed = _numbers(value("T6.3-07").value)
    ok = len(two) == 1 and _close([one, two[0]], printed)
    return Verdict(ours=f"'a granny smith' {one:g} (Eq. 5.1); 'the two granny smiths' "
                   + ("/".join(f"{t:g}" for t in two) if two else "never asked"), matched=_yn(ok))


def _fruit_values(res: pd.DataFrame) -> dict[tuple[str, str], tuple[float, float]]:
    last = res[res["task"] == res["task"].max()]
    out = {}
    for agent in sorted(set(last["agent"])):
        for metric, name, scale in (("cum_reward", "cR", 1.0), ("mean_f1", "mF1", 100.0)):
            mean, half = mean_ci(last[last["agent"] == agent][metric].to_numpy(dtype=float) * scale)
            out[(agent, name)] = (float(mean), float(half))
    return out


def fruit_value(agent: str, metric: str) -> Callable[[ResultsFolder, str], Verdict]:
    """Table 6.4: our mean ± 95% CI against the thesis's: matched when the two intervals overlap."""
    def score(rf: ResultsFolder, reading: str) -> Verdict:
        res = rf.fruit(reading)
        if res is None:
            return Verdict(ours="not run", matched=NOT_RUN)
        mean, half = _fruit_values(res)[(agent, metric)]
        t_mean, t_ci, _ = TABLE_6_4_NUMBERS[(agent, metric)]
        ok = mean - half <= t_mean + t_ci and t_mean - t_ci <= mean + half
        return Verdict(ours=f"{mean:.2f} ± {half:.2f}", matched=_yn(ok),
                       cause="" if ok else PERCEPTION.format(reading=reading))
    return score


def fruit_ordering(rf: ResultsFolder, reading: str) -> Verdict:
    """T6.4-07: π_sem's cR interval above the others', and the mF1 intervals all overlapping."""
    res = rf.fruit(reading)
    if res is None:
        return Verdict(ours="not run", matched=NOT_RUN)
    v = _fruit_values(res)
    agents = sorted({a for a, _ in v})
    lo = {a: v[(a, "cR")][0] - v[(a, "cR")][1] for a in agents}
    hi = {a: v[(a, "cR")][0] + v[(a, "cR")][1] for a in agents}
    apart = all(lo["sem"] > hi[a] for a in agents if a != "sem")
    f = {a: (v[(a, "mF1")][0] - v[(a, "mF1")][1], v[(a, "mF1")][0] + v[(a, "mF1")][1]) for a in agents}
    overlap = all(f[a][0] <= f[b][1] and f[b][0] <= f[a][1] for a in agents for b in agents)
    return Verdict(ours=f"π_sem's cR interval {'above' if apart else 'not above'} the others'; mF1 intervals "
                   f"{'overlap' if overlap else 'do not all overlap'}", matched=_yn(apart and overlap),
                   cause="" if apart and overlap else PERCEPTION.format(reading=reading))


def corr_attempts(rf: ResultsFolder, reading: str) -> Verdict:
    """T6.4-10, first part: π_corr's attempts per task; --confusion was set to reach about 3, so calibrated."""
    from itl.experiments.protocols.fruit import ABOUT_THREE

    res = rf.fruit(reading)
    if res is None:
        return Verdict(ours="not run", matched=NOT_RUN)
    corr = res[res["agent"] == "corr"]
    attempts = float((corr["attempts"].astype(float) + 1).mean())
    inside = ABOUT_THREE[0] <= attempts <= ABOUT_THREE[1]
    return Verdict(ours=f"π_corr {attempts:.2f} attempts per task", matched=CALIBRATED if inside else NO)


def corr_above_base(rf: ResultsFolder, reading: str) -> Verdict:
    """T6.4-10, second part: π_corr's mean mF1 above π_base's."""
    res = rf.fruit(reading)
    if res is None:
        return Verdict(ours="not run", matched=NOT_RUN)
    v = _fruit_values(res)
    c, b = v[("corr", "mF1")][0], v[("base", "mF1")][0]
    return Verdict(ours=f"mF1 π_corr {c:.2f} vs π_base {b:.2f}", matched=_yn(c > b),
                   cause="" if c > b else PERCEPTION.format(reading=reading))


def _strictly_up(g: list[float]) -> bool:
    return all(b > a for a, b in zip(g, g[1:], strict=False))


@dataclass(frozen=True)
class Scorer:
    """How one scoreboard row is computed: the thesis id, the part of the id it covers ("" for all), the
    experiment whose readings it runs over, and the scoring function."""

    id: str
    experiment: str  # worked, chapter4, sweeps, relational, chapter5, table_5_2, rearrangement, fruit
    score: Callable[[ResultsFolder, str], Verdict]
    part: str = ""


def _s(id: str, experiment: str, score: Callable[[ResultsFolder, str], Verdict], part: str = "") -> Scorer:
    return Scorer(id, experiment, score, part)


SCORERS: tuple[Scorer, ...] = (
    _s("T4.1-01", "worked", cells_4_1("T4.1-01", "red", "con")),
    _s("T4.1-02", "worked", cells_4_1("T4.1-02", "red", "map")),
    _s("T4.1-03", "worked", cells_4_1("T4.1-03", "blue", "con")),
    _s("T4.1-04", "worked", cells_4_1("T4.1-04", "blue", "map")),
    _s("T4.1-06", "worked", cells_4_1("T4.1-06", "cube", "con")),
    _s("T4.1-07", "worked", cells_4_1("T4.1-07", "cube", "map")),
    _s("T4.2-02", "worked", prototypes_4_2("T4.2-02", "b1", ("red",))),
    _s("T4.2-03", "worked", weights_4_2("T4.2-03", "b1", ("red",))),
    _s("T4.2-04", "worked", model_4_2("T4.2-04", "b1")),
    _s("T4.2-06", "worked", prototypes_4_2("T4.2-06", "b2", ("red",))),
    _s("T4.2-07", "worked", weights_4_2("T4.2-07", "b2", ("red",))),
    _s("T4.2-08", "worked", model_4_2("T4.2-08", "b2")),
    _s("T4.2-10", "worked", prototypes_4_2("T4.2-10", "b23", ("red", "blue", "cube"))),
    _s("T4.2-11", "worked", weights_4_2("T4.2-11", "b23", ("red", "blue", "cube"))),
    _s("T4.2-12", "worked", model_4_2("T4.2-12", "b23")),
    _s("T4.2-13", "worked", blue_above_red),
    _s("T4.3-01", "chapter4", findings_of("T4.3-01")),
    _s("T4.3-02", "chapter4", findings_of("T4.3-02")),
    _s("F4.3-01", "chapter4", findings_of("F4.3-01")),
    _s("F4.3-02", "chapter4", findings_of("T4.3-01", "T4.3-02")),
    _s("F4.3-03", "chapter4", late_flatter),
    *[_s(f"T4.4-{i:02d}", "sweeps", findings_of(f"T4.4-{i:02d}")) for i in range(1, 19)],
    _s("F4.4-01", "sweeps", findings_of(*[f"T4.4-{i:02d}" for i in range(1, 7)])),
    _s("F4.4-02", "sweeps", trend(F.TPS, _strictly_up, "1 → 2 → 3 tasks per scene")),
    _s("F4.5-01", "sweeps", findings_of("T4.4-07", "T4.4-08", "T4.4-11", "T4.4-12")),
    _s("F4.5-02", "sweeps", trend(F.OBJ[:2], _strictly_up, "4-6 → 6-8 objects")),
    _s("F4.5-03", "sweeps", trend(F.OBJ, lambda g: g[2] - g[1] < g[1] - g[0], "4-6 → 6-8 → 8-10 objects")),
    _s("F4.6-01", "sweeps", findings_of(*[f"T4.4-{i:02d}" for i in range(13, 19)])),
    _s("F4.6-02", "sweeps", quantifier_mix_alike),
    _s("F4.6-03", "sweeps", findings_of("F4.6-03")),
    _s("S4.4-02", "relational", findings_of("S4.4-02")),
    *[_s(f"T5.1-{i:02d}", "chapter5", findings_of(f"T5.1-{i:02d}")) for i in range(1, 13)],
    _s("F5.2-01", "chapter5", findings_of(*[f"T5.1-{i:02d}" for i in range(1, 7)])),
    _s("F5.2-02", "chapter5", findings_of("F5.2-02")),
    _s("F5.2-03", "chapter5", ends_not_positive),
    _s("F5.2-04", "chapter5", beyond_chapter_4),
    _s("F5.2-05", "chapter5", findings_of("T5.1-02", "T5.1-04", "T5.1-06")),
    _s("F5.2-06", "chapter5", lambda rf, r: combine([
        finding_verdict(replace(f, claims=("not_significant",)), rf, r) for f in by_id("T5.1-07") + by_id("T5.1-08")])),
    _s("F5.2-07", "chapter5", learned_theta),
    _s("T5.2-02", "table_5_2", dialogue_rewards("T5.2-02", "sem")),
    _s("T5.2-04", "table_5_2", dialogue_rewards("T5.2-04", "base")),
    _s("T5.2-06", "table_5_2", dialogue_rewards("T5.2-06", "mix1")),
    _s("T5.2-08", "table_5_2", dialogue_rewards("T5.2-08", "mix2")),
    *[_s(f"T6.2-{i:02d}", "rearrangement", findings_of(f"T6.2-{i:02d}")) for i in range(1, 19)],
    _s("F6.2-01", "rearrangement", default_negative),
    _s("F6.2-02", "rearrangement", findings_of("T6.2-03", "T6.2-04", "T6.2-05", "T6.2-06")),
    _s("F6.2-03", "rearrangement", most_tasks),
    _s("F6.2-04", "rearrangement", mf1_margins),
    _s("F6.34-02", "rearrangement", findings_of("T6.2-09", "T6.2-11", "T6.2-15", "T6.2-17")),
    _s("F6.34-03", "rearrangement", findings_of("F6.34-03")),
    _s("F6.34-04", "rearrangement", optimistic_grounding),
    _s("F6.34-05", "rearrangement", lambda rf, r: combine([
        finding_verdict(replace(f, claims=("not_significant",)), rf, r) for f in by_id("T6.2-13") + by_id("T6.2-15")])),
    _s("T6.3-01", "fruit", fruit_trace("T6.3-01", "corr", 0)),
    _s("T6.3-02", "fruit", fruit_trace("T6.3-02", "corr", 1)),
    _s("T6.3-03", "fruit", fruit_trace("T6.3-03", "base", 0)),
    _s("T6.3-04", "fruit", fruit_trace("T6.3-04", "base", 1)),
    _s("T6.3-05", "fruit", fruit_trace("T6.3-05", "sem", 0)),
    _s("T6.3-06", "fruit", fruit_trace("T6.3-06", "sem", 1)),
    _s("T6.3-07", "fruit", fruit_costs),
    *[_s(id, "fruit", fruit_value(agent, metric)) for (agent, metric), id in TABLE_6_4_IDS.items()],
    _s("T6.4-07", "fruit", fruit_ordering),
    _s("T6.4-10", "fruit", corr_attempts, "attempts"),
    _s("T6.4-10", "fruit", corr_above_base, "mF1"),
)
