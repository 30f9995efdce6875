"""The thesis's values for chapters 4-6, in one table keyed by the finding ids of the thesis-findings list.

Every other module that needs a value the thesis prints (a p-value of Tables 4.3, 4.4, 5.1, 6.2, a mean of
Table 6.4) reads it from :data:`THESIS` through :func:`thesis_p` / :func:`value`, so that a value is typed in
once.  ``value`` is the thesis's text as printed (``*`` copied where the thesis prints it), ``p`` the number
when the value is one p-value, ``ambiguous`` a note when the thesis's text is garbled or inconsistent there
(the scoreboard shows it).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ThesisValue:
    """One finding of the thesis: where it is (``source``: table or figure, ``section``), what it says in a
    few words, and its value as printed."""

    id: str
    section: str
    source: str
    finding: str
    value: str
    p: float | None = None
    ambiguous: str = ""


def _v(id: str, section: str, source: str, finding: str, value: str, p: float | None = None,
       ambiguous: str = "") -> ThesisValue:
    return ThesisValue(id, section, source, finding, value, p, ambiguous)


_TABLE_4_4 = [  # (id, setting in words, metric, printed, p)
    ("T4.4-01", "1 task per scene", "cR", "2·10^-16", 2e-16), ("T4.4-02", "1 task per scene", "mF1", "2·10^-24", 2e-24),
    ("T4.4-03", "2 tasks per scene", "cR", "8·10^-13", 8e-13), ("T4.4-04", "2 tasks per scene", "mF1", "4·10^-13", 4e-13),
    ("T4.4-05", "3 tasks per scene", "cR", "7·10^-17", 7e-17), ("T4.4-06", "3 tasks per scene", "mF1", "3·10^-43", 3e-43),
    ("T4.4-07", "4-6 objects", "cR", "7·10^-2", 7e-2), ("T4.4-08", "4-6 objects", "mF1", "4·10^-1*", 4e-1),
    ("T4.4-09", "6-8 objects", "cR", "7.6·10^-13", 7.6e-13), ("T4.4-10", "6-8 objects", "mF1", "4·10^-13", 4e-13),
    ("T4.4-11", "8-10 objects", "cR", "7·10^-18", 7e-18), ("T4.4-12", "8-10 objects", "mF1", "1·10^-2", 1e-2),
    ("T4.4-13", "quantifier prob. 0.5", "cR", "2·10^-12", 2e-12), ("T4.4-14", "quantifier prob. 0.5", "mF1", "4·10^-19", 4e-19),
    ("T4.4-15", "quantifier prob. 0.7", "cR", "8·10^-13", 8e-13), ("T4.4-16", "quantifier prob. 0.7", "mF1", "4·10^-13", 4e-13),
    ("T4.4-17", "quantifier prob. 0.9", "cR", "7·10^-20", 7e-20), ("T4.4-18", "quantifier prob. 0.9", "mF1", "8·10^-9", 8e-9),
]
_TABLE_5_1 = [  # (id, comparison, metric, printed, p)
    ("T5.1-01", "sem-base", "cR", "3.7·10^-18", 3.7e-18), ("T5.1-02", "sem-base", "mF1", "4.2·10^-20", 4.2e-20),
    ("T5.1-03", "sem-mix1", "cR", "9.3·10^-21", 9.3e-21), ("T5.1-04", "sem-mix1", "mF1", "4.3·10^-28", 4.3e-28),
    ("T5.1-05", "sem-mix2", "cR", "1.1·10^-2", 1.1e-2), ("T5.1-06", "sem-mix2", "mF1", "2.3·10^-23", 2.3e-23),
    ("T5.1-07", "base-mix1", "cR", "1.2·10^-1*", 0.12), ("T5.1-08", "base-mix1", "mF1", "1.7·10^-5", 1.7e-5),
    ("T5.1-09", "base-mix2", "cR", "2.6·10^-21", 2.6e-21), ("T5.1-10", "base-mix2", "mF1", "8.8·10^-9", 8.8e-9),
    ("T5.1-11", "mix1-mix2", "cR", "1.1·10^-24", 1.1e-24), ("T5.1-12", "mix1-mix2", "mF1", "8.7·10^-1*", 0.87),
]
_TABLE_6_2 = [  # (id, priors, comparison, metric, printed, p)
    ("T6.2-01", "default", "sem-base", "cR", "1·10^-22", 1e-22), ("T6.2-02", "default", "sem-base", "mF1", "1·10^-30", 1e-30),
    ("T6.2-03", "default", "sem-corr", "cR", "4·10^-26", 4e-26), ("T6.2-04", "default", "sem-corr", "mF1", "3·10^-42", 3e-42),
    ("T6.2-05", "default", "base-corr", "cR", "1·10^-21", 1e-21), ("T6.2-06", "default", "base-corr", "mF1", "4·10^-8", 4e-8),
    ("T6.2-07", "optimistic", "sem-base", "cR", "7·10^-1*", 0.7), ("T6.2-08", "optimistic", "sem-base", "mF1", "5·10^-37", 5e-37),
    ("T6.2-09", "optimistic", "sem-corr", "cR", "4·10^-28", 4e-28), ("T6.2-10", "optimistic", "sem-corr", "mF1", "3·10^-32", 3e-32),
    ("T6.2-11", "optimistic", "base-corr", "cR", "1·10^-26", 1e-26), ("T6.2-12", "optimistic", "base-corr", "mF1", "9·10^-1*", 0.9),
    ("T6.2-13", "pessimistic", "sem-base", "cR", "7·10^-1*", 0.7), ("T6.2-14", "pessimistic", "sem-base", "mF1", "3·10^-17", 3e-17),
    ("T6.2-15", "pessimistic", "sem-corr", "cR", "3·10^-28", 3e-28), ("T6.2-16", "pessimistic", "sem-corr", "mF1", "2·10^-6", 2e-6),
    ("T6.2-17", "pessimistic", "base-corr", "cR", "7·10^-25", 7e-25), ("T6.2-18", "pessimistic", "base-corr", "mF1", "9·10^-14", 9e-14),
]

_ROWS: list[ThesisValue] = [
    # Table 4.1 (worked example, base weights)
    _v("T4.1-01", "§4.3.2", "Table 4.1", "CON_wb of red(o1..o4)", "b1 .50 1 .50 .50; b2 .33 1 .33 .33; b23 .40 1 .40 0"),
    _v("T4.1-02", "§4.3.2", "Table 4.1", "MAP_wb of red(o1..o4)", "b1 0 1 0 0; b2 0 1 0 0; b23 0 1 0 0"),
    _v("T4.1-03", "§4.3.2", "Table 4.1", "CON_wb of blue(o1..o4)", "b23 .40 0 .40 1 (unaware before)"),
    _v("T4.1-04", "§4.3.2", "Table 4.1", "MAP_wb of blue(o1..o4)", "b23 0 0 0 1"),
    _v("T4.1-06", "§4.3.2", "Table 4.1", "CON_wb of cube(o1..o4)", "b1 .50 1 .50 .50; b2 .33 1 .33 .33; b23 .20 1 .20 1"),
    _v("T4.1-07", "§4.3.2", "Table 4.1", "MAP_wb of cube(o1..o4)", "b1 0 1 0 0; b2 0 1 0 0; b23 0 1 0 1"),
    # Table 4.2 (worked example, grounded weights)
    _v("T4.2-02", "§4.3.2", "Table 4.2", "b1 prototypes of red", "z+ [.10, .70]; z- [.35, .10]"),
    _v("T4.2-03", "§4.3.2", "Table 4.2", "b1 grounded weights of red", ".36 1. .33 .47",
       ambiguous="reproduced as Δ-conditioned marginals, not Eq. 4.8 as printed"),
    _v("T4.2-04", "§4.3.2", "Table 4.2", "b1 domain model", "{red(u2), cube(u2)}", ambiguous="'u2' read as o2"),
    _v("T4.2-06", "§4.3.2", "Table 4.2", "b2 prototypes of red", "z+ [.10, .70]; z- [.49, .24]"),
    _v("T4.2-07", "§4.3.2", "Table 4.2", "b2 grounded weights of red", ".27 1. .26 .31",
       ambiguous="reproduced as Δ-conditioned marginals, not Eq. 4.8 as printed"),
    _v("T4.2-08", "§4.3.2", "Table 4.2", "b2 domain model", "{red(u2), cube(u2)}", ambiguous="'u2' read as o2"),
    _v("T4.2-10", "§4.3.2", "Table 4.2", "b23 prototypes of red, blue, cube",
       "red [.10,.70]/[.56,.33]; blue [.90,.80]/[.29,.29]; cube [.50,.75]/[.52,.12]"),
    _v("T4.2-11", "§4.3.2", "Table 4.2", "b23 grounded weights of red, blue, cube",
       "red .29 1. .28 0; blue .41 0. .42 1; cube .20 1. .19 1",
       ambiguous="reproduced as Δ-conditioned marginals, not Eq. 4.8 as printed"),
    _v("T4.2-12", "§4.3.2", "Table 4.2", "b23 domain model",
       "{red(u2), cube(u2), cube(u4), blue(u1), blue(u3), blue(u4)}", ambiguous="'u' read as o"),
    _v("T4.2-13", "§4.3.2", "Table 4.2 text", "b23: blue(o1), blue(o3) above red(o1), red(o3)",
       "direction: .41/.42 > .29/.28"),
    # Table 4.3 and Fig 4.3
    _v("T4.3-01", "§4.4.1/§4.4.2", "Table 4.3", "π_sem vs π_base, initial setup", "7.6·10^-13", 7.6e-13),
    _v("T4.3-02", "§4.4.1/§4.4.2", "Table 4.3", "π_sem vs π_base, initial setup", "4.3·10^-13", 4.3e-13),
    _v("F4.3-01", "§4.4.2", "Fig 4.3a", "both agents' cR falls", "direction: downward"),
    _v("F4.3-02", "§4.4.2", "Fig 4.3", "π_sem above π_base on cR and mF1", "direction: π_sem > π_base"),
    _v("F4.3-03", "§4.4.2", "Fig 4.3a", "π_sem's cR flattens more in the late tasks", "direction: π_sem flattens more"),
    # Table 4.4 and Figs 4.4-4.6
    *[_v(i, "§4.4.2", "Table 4.4", f"π_sem vs π_base, {s}", printed, p,
         ambiguous="printed without '*' though p ≥ 0.05" if i == "T4.4-07" else "")
      for i, s, _, printed, p in _TABLE_4_4],
    _v("F4.4-01", "§4.4.2", "Fig 4.4", "significant at 1, 2 and 3 tasks per scene", "sig. for all three"),
    _v("F4.4-02", "§4.4.2", "Fig 4.4", "the sem − base gap grows with tasks per scene", "direction: grows 1 → 3"),
    _v("F4.5-01", "§4.4.2", "Fig 4.5", "4-6 objects not significant, 8-10 significant", "4-6 not sig.; 8-10 sig."),
    _v("F4.5-02", "§4.4.2", "Fig 4.5", "both gaps smaller with 4-6 objects than 6-8", "direction: smaller"),
    _v("F4.5-03", "§4.4.2", "Fig 4.5", "no gain of similar size beyond 6-8 objects", "direction: non-linear"),
    _v("F4.6-01", "§4.4.2", "Fig 4.6", "significant at quantifier prob. 0.5, 0.7, 0.9", "sig. in all three"),
    _v("F4.6-02", "§4.4.2", "Fig 4.6a", "each agent's cR alike across quantifier mixes", "not significantly different"),
    _v("F4.6-03", "§4.4.2", "Fig 4.6b", "π_sem's mF1 below π_base's at frequent quantifiers",
       "direction: π_sem < π_base", ambiguous="'lower accuracy' may mean a narrower gap; setting unnamed (0.9 assumed)"),
    _v("S4.4-02", "§4.4.2", "§4.4 text", "full expression beats head only (π_sem vs π_head)",
       "direction: full > head, no values"),
    # Table 5.1 and Fig 5.2
    *[_v(i, "§5.4.2", "Table 5.1", f"π_{c.split('-')[0]} vs π_{c.split('-')[1]}", printed, p)
      for i, c, _, printed, p in _TABLE_5_1],
    _v("F5.2-01", "§5.4.2", "Fig 5.2", "π_sem above each other agent on cR and mF1", "direction: π_sem > all; sig."),
    _v("F5.2-02", "§5.4.2", "Fig 5.2a", "π_sem and π_mix2 end with cR above 0", "direction: > 0"),
    _v("F5.2-03", "§5.4.2", "Fig 5.2a", "π_base and π_mix1 do not end above 0", "direction: ≤ 0"),
    _v("F5.2-04", "§5.4.2", "Fig 5.2", "chapter 4's agents never reach cR above 0", "direction: ch. 4 ≤ 0 < ch. 5 π_sem"),
    _v("F5.2-05", "§5.4.2", "Fig 5.2b", "π_sem has the best mF1, significantly", "direction: π_sem > all; sig."),
    _v("F5.2-06", "§5.4.2", "Fig 5.2 text", "π_mix1 not different from π_base", "no significant difference",
       ambiguous="Table 5.1 marks only cR not significant (mF1 1.7·10^-5)"),
    _v("F5.2-07", "§5.4.1", "§5.4.1 text", "learned θ: equal θ1, larger θ2 for π_sem",
       "θ_sem = [0.2, 1.5], θ_base = [0.2, 1.0]"),
    # Table 5.2 (Fig 5.3 scene)
    _v("T5.2-02", "§5.4.2", "Table 5.2", "π_sem's dialogue rewards", "−0.5, 1 (net +0.5)"),
    _v("T5.2-04", "§5.4.2", "Table 5.2", "π_base's dialogue rewards", "−0.2, −0.2, −1 (net −1.4)"),
    _v("T5.2-06", "§5.4.2", "Table 5.2", "π_mix1's dialogue rewards", "−0.5, −0.2, −0.2, 1 (net +0.1)",
       ambiguous="the −0.5 is printed on the teacher's line"),
    _v("T5.2-08", "§5.4.2", "Table 5.2", "π_mix2's dialogue rewards", "−0.5, −0.2, −0.2, 1 (net +0.1)",
       ambiguous="−0.5 for 'a starry green cube' does not follow Eq. 5.1 (−0.4)"),
    # Table 6.2 and Figs 6.2-6.4
    *[_v(i, "§6.4.2", "Table 6.2", f"{s} priors, π_{c.split('-')[0]} vs π_{c.split('-')[1]}", printed, p)
      for i, s, c, _, printed, p in _TABLE_6_2],
    _v("F6.2-01", "§6.4.2", "Fig 6.2a", "default priors: cR negative", "direction: negative"),
    _v("F6.2-02", "§6.4.2", "Fig 6.2", "π_sem and π_base above π_corr (default)", "direction: > π_corr; sig."),
    _v("F6.2-03", "§6.4.2", "Fig 6.2", "π_sem above π_base for most tasks (default, cR)", "direction: most tasks"),
    _v("F6.2-04", "§6.4.2", "Fig 6.2b", "π_sem's mF1 about 5% above π_base, 10% above π_corr", "≈ 5% and ≈ 10%",
       ambiguous="percentage points or relative: not stated"),
    _v("F6.34-02", "§6.4.2", "Figs 6.3/6.4", "π_corr below both other agents under both biases (cR)",
       "direction: π_corr lowest; sig."),
    _v("F6.34-03", "§6.4.2", "Figs 6.3a/6.4a", "π_sem above π_base in the first 20 tasks, then inconclusive",
       "direction: first 20 tasks"),
    _v("F6.34-04", "§6.4.2", "Fig 6.4b", "optimistic: π_base's mF1 down to π_corr's, π_sem's as with default",
       "π_base ≈ π_corr; π_sem ≈ default"),
    _v("F6.34-05", "§6.4.2", "Fig 6.3", "pessimistic: no cR difference of π_sem with π_base and π_corr",
       "not significant", ambiguous="Table 6.2 prints sem-corr 3·10^-28 (only sem-base fits)"),
    # Table 6.3 (fruit traces, two consecutive environments)
    _v("T6.3-01", "§6.4.2", "Table 6.3", "π_corr, environment 1", "[-1] [-1] [-1] [1] (net −2), no question"),
    _v("T6.3-02", "§6.4.2", "Table 6.3", "π_corr, environment 2", "[-1] [-1] [1] (net −1), no question"),
    _v("T6.3-03", "§6.4.2", "Table 6.3", "π_base, environment 1", "[-0.8] [-1] [-1] [1] (net −1.8), asks for one"),
    _v("T6.3-04", "§6.4.2", "Table 6.3", "π_base, environment 2", "[-1] [1] (net 0), no question"),
    _v("T6.3-05", "§6.4.2", "Table 6.3", "π_sem, environment 1", "[-1] [1] (net 0), asks for the two"),
    _v("T6.3-06", "§6.4.2", "Table 6.3", "π_sem, environment 2", "[1] (net +1), no question"),
    _v("T6.3-07", "§6.4.2", "Table 6.3", "question costs on the robot", "−0.8 'a granny smith'; −1 'the two'"),
    # Table 6.4 (fruit, mean ± 95% CI)
    _v("T6.4-01", "§6.4.2", "Table 6.4", "π_corr's cR", "-3.70 ± 0.53"),
    _v("T6.4-02", "§6.4.2", "Table 6.4", "π_corr's mF1 (%)", "50.54 ± 3.72"),
    _v("T6.4-03", "§6.4.2", "Table 6.4", "π_base's cR", "-3.45 ± 0.72"),
    _v("T6.4-04", "§6.4.2", "Table 6.4", "π_base's mF1 (%)", "45.11 ± 3.08"),
    _v("T6.4-05", "§6.4.2", "Table 6.4", "π_sem's cR, the only positive, apart", "0.47 ± 0.44*"),
    _v("T6.4-06", "§6.4.2", "Table 6.4", "π_sem's mF1 (%), not different", "51.63 ± 3.99"),
    _v("T6.4-07", "§6.4.2", "Table 6.4 text", "π_sem highest cR (sig.); mF1 no difference", "direction"),
    _v("T6.4-10", "§6.4.2", "§6.4.2 text", "π_corr: about 3 attempts a task; mF1 above π_base's",
       "≈ 3 attempts; 50.54 > 45.11"),
]

THESIS: dict[str, ThesisValue] = {r.id: r for r in _ROWS}
if len(THESIS) != len(_ROWS):  # an id typed twice
    raise ValueError("thesis_values: duplicate finding id")

# Table 6.4's printed means and CIs as numbers: (agent, metric) -> (mean, ci, marked)
TABLE_6_4_NUMBERS: dict[tuple[str, str], tuple[float, float, bool]] = {
    ("corr", "cR"): (-3.70, 0.53, False), ("corr", "mF1"): (50.54, 3.72, False),
    ("base", "cR"): (-3.45, 0.72, False), ("base", "mF1"): (45.11, 3.08, False),
    ("sem", "cR"): (0.47, 0.44, True), ("sem", "mF1"): (51.63, 3.99, False)}
TABLE_6_4_IDS = {("corr", "cR"): "T6.4-01", ("corr", "mF1"): "T6.4-02", ("base", "cR"): "T6.4-03",
                 ("base", "mF1"): "T6.4-04", ("sem", "cR"): "T6.4-05", ("sem", "mF1"): "T6.4-06"}
# the ids of the p-value tables by their cells, for the per-table modules
TABLE_4_4_IDS = {(s, m): i for i, s, m, _, _ in _TABLE_4_4}
TABLE_5_1_IDS = {(c, m): i for i, c, m, _, _ in _TABLE_5_1}
TABLE_6_2_IDS = {(s, c, m): i for i, s, c, m, _, _ in _TABLE_6_2}


def value(id: str) -> ThesisValue:
    """The thesis's value of finding ``id`` (KeyError naming it if the table lacks it)."""
    try:
        return THESIS[id]
    except KeyError:
        raise KeyError(f"no thesis value for finding {id!r}") from None


def thesis_p(id: str) -> float:
    """The p-value the thesis prints for finding ``id``."""
    p = value(id).p
    if p is None:
        raise KeyError(f"finding {id!r} has no printed p-value")
    return p
