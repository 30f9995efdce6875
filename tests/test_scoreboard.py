"""The scoreboard (docs/results/scoreboard.csv): verdicts recomputed by hand from the committed result CSVs,
a significant gap the wrong way never matched, the file regenerated from the committed CSVs, bad input
refused in one line."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from itl.experiments.report.equivalence import compare_text_files
from itl.experiments.report.results_folder import ResultsFolder
from itl.experiments.report.thesis_values import TABLE_6_4_NUMBERS, THESIS
from itl.experiments.thesis import scoreboard as sb
from itl.experiments.thesis import verdicts

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs" / "results"
needs_results = pytest.mark.skipif(not (RESULTS / "scoreboard.csv").is_file(), reason="no committed results")


@pytest.fixture(scope="module")
def board() -> pd.DataFrame:
    return sb.scoreboard(RESULTS)


def curves(path: Path, agent: str, metric: str) -> np.ndarray:
    res = pd.read_csv(path)
    return res[res.agent == agent].pivot(index="run", columns="task", values=metric).sort_index().to_numpy(dtype=float)


def row(board: pd.DataFrame, id: str, part: str = "") -> pd.Series:
    return board[(board.id == id) & (board.part == part)].iloc[0]


def claimed(a: np.ndarray, b: np.ndarray, direction: int) -> tuple[str, str]:
    """The verdict by hand of "π_a above (1) / below (-1) π_b, p < 0.05": curve test, then run-level test."""
    d = (a - b).mean()
    p_curve = stats.ttest_rel(a.ravel(), b.ravel()).pvalue
    p_runs = stats.ttest_rel(a.mean(1), b.mean(1)).pvalue
    return tuple("yes" if p < 0.05 and d * direction > 0 else "no" for p in (p_curve, p_runs))  # type: ignore[return-value]


@needs_results
@pytest.mark.parametrize("id, path, a, b, metric, direction", [
    ("T4.3-01", "chapter4/readings/thesis/results.csv", "sem", "base", "cum_reward", 1),
    ("T4.3-02", "chapter4/readings/thesis/results.csv", "sem", "base", "mean_f1", 1),
    ("T4.4-11", "chapter4/sweeps/thesis/objects/objects_8-10/results.csv", "sem", "base", "cum_reward", 1),
    ("T5.1-04", "chapter5/code/theta_train/results.csv", "sem", "mix1", "mean_f1", 1),
    ("T5.1-09", "chapter5/code/theta_train/results.csv", "base", "mix2", "cum_reward", -1),
    ("T6.2-03", "chapter6/rearrangement/code/priors_default/results.csv", "sem", "corr", "cum_reward", 1),
])
def test_pairwise_verdicts_recomputed_by_hand(board, id, path, a, b, metric, direction) -> None:
    """A sample of comparison rows: scipy on the committed results.csv gives the same two verdicts and p-values."""
    ca, cb = curves(RESULTS / path, a, metric), curves(RESULTS / path, b, metric)
    r = row(board, id)
    assert (r.matched, r.matched_run_level) == claimed(ca, cb, direction)
    p_runs = stats.ttest_rel(ca.mean(1), cb.mean(1)).pvalue
    assert r.run_level_test.endswith(f"p {p_runs:.2g}") and r.curve_test.endswith(
        f"p {stats.ttest_rel(ca.ravel(), cb.ravel()).pvalue:.2g}")
    assert r.thesis_value == THESIS[id].value and r.section == THESIS[id].section


@needs_results
def test_table_4_3_run_level_test_is_not_significant(board) -> None:
    """The audit's numbers: the curve test says significant, the run-level test (5 pairs) does not."""
    r = row(board, "T4.3-01")
    ca, cb = (curves(RESULTS / "chapter4/readings/thesis/results.csv", a, "cum_reward") for a in ("sem", "base"))
    assert stats.ttest_rel(ca.mean(1), cb.mean(1)).pvalue == pytest.approx(0.199, abs=5e-4)
    assert (r.matched, r.matched_run_level) == ("yes", "no")


@needs_results
def test_fruit_verdicts_recomputed_by_hand(board) -> None:
    """Table 6.4's rows: our mean ± t-interval over the 24 orderings against the printed one; π_corr's attempts
    are calibrated, not a finding."""
    res = pd.read_csv(RESULTS / "chapter6/fruit/code/results.csv")
    last = res[res.task == res.task.max()]  # exact: task indices are integers
    for (agent, metric), id in (((a, m), i) for (a, m), i in verdicts.TABLE_6_4_IDS.items()):
        v = last[last.agent == agent]["cum_reward" if metric == "cR" else "mean_f1"].to_numpy() * (
            100.0 if metric == "mF1" else 1.0)
        half = stats.t.ppf(0.975, len(v) - 1) * v.std(ddof=1) / np.sqrt(len(v))
        mean, ci, _ = TABLE_6_4_NUMBERS[(agent, metric)]
        overlap = v.mean() - half <= mean + ci and mean - ci <= v.mean() + half
        assert row(board, id).matched == ("yes" if overlap else "no")
    corr = res[res.agent == "corr"]
    attempts = (corr.attempts + 1).mean()
    assert row(board, "T6.4-10", "attempts").matched == ("calibrated" if 2.5 <= attempts <= 3.5 else "no")
    assert row(board, "T6.4-10", "attempts").cause == "calibrated"


def planted(tmp_path: Path, gap: float) -> Path:
    """A results folder whose chapter-4 thesis reading has π_sem − π_base = ``gap`` per task on both metrics."""
    rng = np.random.default_rng(0)
    rows = []
    for run in range(5):
        for agent, shift in (("sem", gap), ("base", 0.0)):
            cr = np.cumsum(rng.normal(shift, 0.3, 30))
            for t in range(30):
                rows.append({"run": run, "agent": agent, "task": t, "reward": 0.0, "cum_reward": cr[t],
                             "mean_f1": 0.5 + shift / 10 + rng.normal(0, 0.01)})
    folder = tmp_path / "results" / "chapter4" / "readings" / "thesis"
    folder.mkdir(parents=True)
    pd.DataFrame(rows).to_csv(folder / "results.csv", index=False)
    return tmp_path / "results"


def test_a_significant_gap_the_wrong_way_is_not_matched(tmp_path) -> None:
    root = planted(tmp_path, gap=-1.0)  # π_sem far below π_base
    rf = ResultsFolder(root)
    for id in ("T4.3-01", "T4.3-02"):
        v = next(s for s in verdicts.SCORERS if s.id == id).score(rf, "thesis")
        p = float(v.curve.rsplit("p ", 1)[1])
        assert p < 1e-6 and "gap -" in v.ours  # significant, the wrong way
        assert (v.matched, v.matched_run_level) == ("no", "no")
    board = sb.scoreboard(root)
    t43 = board[board.id.isin(["T4.3-01", "T4.3-02", "F4.3-02"])]
    assert set(t43.matched) == {"no"} and (t43.cause == "not yet explained").all()
    # the same folder with the gap the thesis's way matches (so the test above can fail)
    shutil.rmtree(root)
    right = sb.scoreboard(planted(tmp_path, gap=1.0))
    assert set(right[right.id.isin(["T4.3-01", "T4.3-02"])].matched) == {"yes"}
    assert set(right[right.group == "Table 5.1 + Fig 5.2"].matched) == {"not run"}


def test_cause_of_a_gap_the_right_way_is_sample_size_and_another_reading_a_protocol_departure() -> None:
    miss = verdicts.Verdict(ours="x", matched="no", curve="p 0.2", right_way=True)
    assert sb.cause(miss, [], "chapter4", "thesis")[0] == "statistics (sample size)"
    assert sb.cause(miss, [("thesis+task-theory=hypothetical", verdicts.Verdict("y", "yes"))], "chapter4",
                    "thesis") == ("protocol departure (task-theory=hypothetical)",
                                  "matches under thesis+task-theory=hypothetical")
    test_only = verdicts.Verdict(ours="x", matched="no", run_level="p 0.01", matched_run_level="yes")
    assert sb.cause(test_only, [], "chapter4", "thesis")[0] == "statistics (test)"
    assert sb.cause(verdicts.Verdict("x", "yes"), [], "chapter4", "thesis") == ("", "")


@needs_results
@pytest.mark.slow
def test_scoreboard_regenerates_byte_identical_from_the_committed_csvs(tmp_path) -> None:
    """The committed scoreboard.csv is what the committed CSVs give (its numbers are text rounded to 2-3
    significant digits, and verdict words)."""
    out = tmp_path / "scoreboard.csv"
    done = subprocess.run([sys.executable, "-m", "itl", "reproduce", "scoreboard", "--results", str(RESULTS),
                           "--out", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    # the committed file was made on another machine: identical, or its floats within the contract's tolerance
    verdict = compare_text_files("scoreboard.csv", (RESULTS / "scoreboard.csv").read_text(), out.read_text())
    assert verdict.ok, verdict.line()
    assert f"wrote {out}" in done.stdout


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "itl", "reproduce", "scoreboard", *args], capture_output=True,
                          text=True, cwd=ROOT)


def test_bad_input_gets_one_line(tmp_path) -> None:
    missing = run_cli("--results", str(tmp_path / "nowhere"))
    assert missing.returncode == 2 and missing.stderr.count("\n") == 1 and "nowhere" in missing.stderr
    (tmp_path / "other").mkdir()
    other = run_cli("--results", str(tmp_path / "other"))  # a folder but not one `itl reproduce all` wrote
    assert other.returncode == 2 and other.stderr.count("\n") == 1 and "itl reproduce all" in other.stderr
    wrong = tmp_path / "wrong" / "chapter5" / "thesis-text" / "theta_train"
    wrong.mkdir(parents=True)
    (wrong / "results.csv").write_text("run,agent,task\n")
    reading = run_cli("--results", str(tmp_path / "wrong"))  # a folder of another reading only
    assert reading.returncode == 2 and reading.stderr.count("\n") == 1 and "code/theta_train" in reading.stderr
    assert not (tmp_path / "wrong" / "scoreboard.csv").exists()


@needs_results
def test_results_readme_leads_with_the_committed_scoreboard() -> None:
    """docs/results/README.md shows the committed scoreboard's per-table counts and its misses, before any
    chapter, and stays within 300 lines; the timing log lives in timings.md."""
    committed = pd.read_csv(RESULTS / "scoreboard.csv", keep_default_na=False)
    text = (RESULTS / "README.md").read_text(encoding="utf-8")
    assert sb.summary_markdown(committed).rstrip("\n") in text and sb.unmatched_markdown(committed).rstrip("\n") in text
    assert text.index("## Scoreboard") < text.index("## Chapter 4") and len(text.splitlines()) <= 300
    assert "itl reproduce check" in text and (RESULTS / "timings.md").is_file()


def test_cause_names_perception_only_when_another_perception_alone_matches() -> None:
    miss = verdicts.Verdict(ours="x", matched="no", curve="p 0.2")
    yes = verdicts.Verdict("y", "yes")
    learned = "code+featurizer=learned/theta_thesis"
    assert sb.cause(miss, [(learned, yes)], "chapter5", "code/theta_train") == (
        "perception (learned encoder)", f"matches under {learned}")
    # the thesis's θ alone (seen as the main reading sees) also matches: the θ, not the encoder, is the cause
    cls, evidence = sb.cause(miss, [("code/theta_thesis", yes), (learned, yes)], "chapter5", "code/theta_train")
    assert cls == "protocol departure (θ=thesis)" and learned in evidence
    noise = "thesis+feature-noise=0.1"
    assert sb.cause(miss, [(noise, yes), ("thesis+featurizer=learned", yes)], "chapter4", "thesis")[0] == \
        "perception (feature noise; learned encoder)"
