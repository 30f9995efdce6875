"""The scoreboard: one row per quantitative finding of the thesis's chapters 4-6, ours beside it.

``itl reproduce scoreboard [--results docs/results] [--out FILE]`` (and ``itl reproduce all``) writes
``scoreboard.csv``: per finding its id, section, table or figure, the finding in a few words, the thesis's
value as printed (:mod:`itl.experiments.report.thesis_values`), ours under the chapter's main reading with
the curve test and the run-level test, ``matched`` (:mod:`itl.experiments.thesis.verdicts`), the verdict
and ours under every other reading run (``other_readings``), and for a finding not matched a cause class with a pointer to its evidence:

- ``protocol departure (<option>)``: another reading (one option set another way) matches;
- ``perception``: the verdict turns on what the agents see (simulated detector scores, feature noise, the
  learned encoder);
- ``statistics (test)``: the run-level test matches where the curve test does not;
- ``statistics (sample size)``: our gap points the thesis's way without reaching p < 0.05, or the finding is
  one dialogue or trace;
- ``not yet explained``.

Everything is computed from the result CSVs of the folder; the same folder gives the same bytes.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from itl.errors import ItlError
from itl.experiments.report.io import atomic_write_csv
from itl.experiments.report.results_folder import ResultsFolder
from itl.experiments.report.thesis_values import value
from itl.experiments.thesis.verdicts import CALIBRATED, FIG_5_3, NA, NO, NOT_RUN, SCORERS, YES, Scorer, Verdict

# the reading each experiment's "matched" is judged under; the other readings are listed beside it
PRIMARY = {"worked": "exact", "chapter4": "thesis", "sweeps": "thesis", "relational": "thesis",
           "chapter5": "code/theta_train", "table_5_2": FIG_5_3, "rearrangement": "code", "fruit": "code"}
_BASE = {"chapter4": "chapter4/readings", "sweeps": "chapter4/sweeps", "relational": "relational",
         "chapter5": "chapter5", "rearrangement": "chapter6/rearrangement", "fruit": "chapter6/fruit"}
_EVIDENCE = {"worked": "itl reproduce table-4.1 / table-4.2", "chapter4": "chapter4/readings/{r}/",
             "sweeps": "chapter4/sweeps/{r}/", "relational": "relational/", "chapter5": "chapter5/{r}/",
             "table_5_2": "chapter5/{r}/", "rearrangement": "chapter6/rearrangement/{r}/",
             "fruit": "chapter6/fruit/{r}/"}
GROUPS = (("T4.1", "Table 4.1"), ("T4.2", "Table 4.2"), ("T4.3", "Table 4.3 + Fig 4.3"), ("F4.3", "Table 4.3 + Fig 4.3"),
          ("T4.4", "Table 4.4 + Figs 4.4-4.6"), ("F4.4", "Table 4.4 + Figs 4.4-4.6"),
          ("F4.5", "Table 4.4 + Figs 4.4-4.6"), ("F4.6", "Table 4.4 + Figs 4.4-4.6"), ("S4.4", "relational (§4.4)"),
          ("T5.1", "Table 5.1 + Fig 5.2"), ("F5.2", "Table 5.1 + Fig 5.2"), ("T5.2", "Table 5.2"),
          ("T6.2", "Table 6.2 + Figs 6.2-6.4"), ("F6.2", "Table 6.2 + Figs 6.2-6.4"),
          ("F6.34", "Table 6.2 + Figs 6.2-6.4"), ("T6.3", "Table 6.3"), ("T6.4", "Table 6.4"))
COLUMNS = ["id", "part", "section", "table", "group", "finding", "thesis_value", "ambiguous", "reading", "ours",
           "curve_test", "run_level_test", "matched", "matched_run_level", "cause", "evidence", "other_readings"]
CALIBRATION = "calibrated: --confusion is set so that π_corr needs about 3 attempts (docs/method.md, Readings)"


def group_of(id: str) -> str:
    return next(g for prefix, g in GROUPS if id.startswith(prefix + "-"))


def readings_of(rf: ResultsFolder, experiment: str) -> list[str]:
    """The readings run for ``experiment`` in the folder, the main one first."""
    if experiment == "worked":
        return ["exact"]
    if experiment == "relational":
        found = ["thesis"] if rf.relational() is not None else []
    elif experiment == "chapter5":
        found = rf.chapter5_readings()
    elif experiment == "table_5_2":
        found = ([FIG_5_3] if rf.csv(f"chapter5/{FIG_5_3}/table_5_2_turns.csv") is not None else []) + [
            r for r in rf.chapter5_readings() if rf.chapter5(r, "table_5_2_turns.csv") is not None]
    elif experiment == "rearrangement":
        found = rf.rearrangement_readings()
    elif experiment == "sweeps":
        found = rf.readings(_BASE["sweeps"], "")
    else:
        found = rf.readings(_BASE[experiment])
    primary = PRIMARY[experiment]
    return ([primary] if primary in found else []) + [r for r in found if r != primary]


def check_folder(rf: ResultsFolder) -> None:
    """Refuse a folder holding an experiment without its main reading (a folder of another reading)."""
    for experiment, base in _BASE.items():
        if (rf.root / base).is_dir():
            found = readings_of(rf, experiment)
            if found and found[0] != PRIMARY[experiment] or not found and experiment != "relational":
                raise ItlError(f"{rf.root / base} holds no '{PRIMARY[experiment]}' results (the scoreboard's main "
                               f"reading; it has {', '.join(found) or 'none'}): point --results at a folder "
                               "`itl reproduce all` wrote")


def _option(reading: str, primary: str) -> str:
    """What a reading sets otherwise than the main one: ``f1=final``, ``θ=thesis``, ``thesis-text``."""
    name, _, theta = reading.partition("/theta_")
    main_name, _, main_theta = primary.partition("/theta_")
    parts = [name.split("+", 1)[1] if "+" in name else name] if name != main_name else []
    if theta and theta != main_theta:
        parts.append(f"θ={theta}")
    return ", ".join(parts) or reading


def cause(v: Verdict, others: list[tuple[str, Verdict]], experiment: str, reading: str) -> tuple[str, str]:
    """The cause class and its evidence of a verdict not matched ("", "" otherwise)."""
    if v.matched == CALIBRATED:
        return CALIBRATION.split(": ")[0], CALIBRATION.split(": ", 1)[1]
    if v.matched != NO:
        return "", ""
    matching = [r for r, o in others if o.matched == YES]
    if v.cause and not matching:
        cls, _, where = v.cause.partition(": ")
        return cls, where
    if matching:
        noise = [r for r in matching if "feature-noise" in r]
        learned = [r for r in matching if "featurizer=learned" in r]
        departures = [r for r in matching if r not in noise and r not in learned]
        # noise that alone changes the verdict is named first; the learned encoder only when no reading that
        # sees as the main one does also matches (chapter 5 runs it under the thesis's θ alone)
        if noise or (learned and not departures):
            kinds = "; ".join(k for k, rs in (("feature noise", noise), ("learned encoder", learned)) if rs)
            return f"perception ({kinds})", f"matches under {', '.join(noise + learned)}"
        return (f"protocol departure ({'; '.join(_option(r, reading) for r in departures)})",
                f"matches under {', '.join(matching)}")
    where = _EVIDENCE[experiment].format(r=reading)
    if v.matched_run_level == YES:
        return "statistics (test)", f"the run-level test matches ({v.run_level}); {where}"
    if v.right_way:
        return "statistics (sample size)", f"the gap points the thesis's way, not significant ({v.curve}); {where}"
    return "not yet explained", where


def _row(scorer: Scorer, rf: ResultsFolder) -> dict[str, str]:
    readings = readings_of(rf, scorer.experiment)
    primary = PRIMARY[scorer.experiment]
    main = scorer.score(rf, primary) if readings and readings[0] == primary else Verdict("not run", NOT_RUN)
    others = [(r, scorer.score(rf, r)) for r in readings if r != primary]
    cls, evidence = cause(main, others, scorer.experiment, primary)
    t = value(scorer.id)
    return {"id": t.id, "part": scorer.part, "section": t.section, "table": t.source, "group": group_of(t.id),
            "finding": t.finding + (f" ({scorer.part})" if scorer.part else ""), "thesis_value": t.value,
            "ambiguous": t.ambiguous, "reading": primary, "ours": main.ours, "curve_test": main.curve,
            "run_level_test": main.run_level, "matched": main.matched, "matched_run_level": main.matched_run_level,
            "cause": cls, "evidence": evidence,
            "other_readings": " | ".join(f"{r}: {o.matched} ({o.ours})" for r, o in others)}


def scoreboard(results: str | Path) -> pd.DataFrame:
    """The scoreboard of the results folder ``results`` (one row per finding and part)."""
    rf = ResultsFolder(results)
    check_folder(rf)
    return pd.DataFrame([_row(s, rf) for s in SCORERS], columns=COLUMNS)


def summary(board: pd.DataFrame) -> pd.DataFrame:
    """Per table: findings matched / scored (yes + no), and the calibrated, not applicable and not run rows."""
    rows = []
    for group, sub in board.groupby("group", sort=False):
        m = sub["matched"]
        rows.append({"table": group, "matched": int((m == YES).sum()), "scored": int(m.isin([YES, NO]).sum()),
                     "calibrated": int((m == CALIBRATED).sum()), "n/a": int((m == NA).sum()),
                     "not run": int((m == NOT_RUN).sum())})
    return pd.DataFrame(rows)


def write(results: str | Path, out: str | Path | None = None) -> tuple[Path, pd.DataFrame]:
    """Write the scoreboard (default ``<results>/scoreboard.csv``); returns its path and the table."""
    board = scoreboard(results)
    path = Path(out) if out else Path(results) / "scoreboard.csv"
    atomic_write_csv(path, board)
    return path, board


def summary_markdown(board: pd.DataFrame) -> str:
    """The summary and the unmatched findings with their causes, as Markdown (the README's head)."""
    s = summary(board)
    lines = ["| table | matched / scored | calibrated | not run |", "|---|---|---|---|"]
    lines += [f"| {r['table']} | {r['matched']}/{r['scored']} | {r['calibrated'] or ''} | {r['not run'] or ''} |"
              for r in s.to_dict("records")]
    total, scored = int(s["matched"].sum()), int(s["scored"].sum())
    lines += [f"| **all** | **{total}/{scored}** | {int(s['calibrated'].sum()) or ''} | {int(s['not run'].sum()) or ''} |"]
    return "\n".join(lines) + "\n"


def unmatched_markdown(board: pd.DataFrame) -> str:
    """One line per finding not matched under the main reading: id, finding, ours, cause and its evidence."""
    lines = []
    for group, sub in board[board["matched"] == NO].groupby("group", sort=False):
        lines.append(f"- **{group}**")
        for r in sub.to_dict("records"):
            part = f" ({r['part']})" if r["part"] else ""
            lines.append(f"  - {r['id']}{part} {r['finding']} (thesis: {r['thesis_value']}): ours {r['ours']} — "
                         f"*{r['cause']}*; {r['evidence']}")
    return "\n".join(lines) + "\n"

