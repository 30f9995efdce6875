"""``itl reproduce check``: two results folders judged under the reproducibility contract (docs/method.md,
"Reproducibility") — text, decisions and integers identical, floats within the tie rule's tolerance."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from itl.cli import main  # noqa: E402
from itl.cli.reproduce_check import matching_reference, published_results  # noqa: E402
from itl.experiments.report.equivalence import (  # noqa: E402
    DIFFERS,
    EQUIVALENT,
    IDENTICAL,
    compare_csv,
    compare_folders,
    compare_pictures,
    compare_texts,
    floats_agree,
    relative_difference,
)
from itl.figure_data import plotted_data, save_figure  # noqa: E402
from itl.ties import ATOL, RTOL  # noqa: E402

CSV = "run,agent,task,f1,q,text\n0,sem,1,0.5,0.14541446099088584,Show me the two red cubes.\n" \
      "0,base,1,1.0,-1.5e-14,Q=0.25 for o3\n"


def test_identical_csv_is_identical() -> None:
    assert compare_csv("r.csv", CSV, CSV).status == IDENTICAL


def test_floats_in_their_last_bits_are_equivalent_with_the_largest_difference() -> None:
    run = CSV.replace("0.14541446099088584", "0.14541446099088713")
    v = compare_csv("r.csv", CSV, run)
    assert v.status == EQUIVALENT and v.ok
    assert v.max_relative == pytest.approx((0.14541446099088713 - 0.14541446099088584) / 0.14541446099088713,
                                           rel=1e-6)
    assert "max relative difference 8.8e-15" in v.line()
    near_zero = compare_csv("r.csv", CSV, run.replace("-1.5e-14", "-1.4e-14"))  # under the absolute floor
    assert near_zero.status == EQUIVALENT and near_zero.max_relative == pytest.approx(1e-15 / (ATOL / RTOL))


def test_a_float_past_the_tolerance_differs_naming_row_column_and_both_values() -> None:
    run = CSV.replace("0.14541446099088584", "0.14541447")
    v = compare_csv("r.csv", CSV, run)
    assert v.status == DIFFERS and not v.ok
    assert v.difference.where == "row 1, column q"
    assert (v.difference.reference, v.difference.run) == ("0.14541446099088584", "0.14541447")


@pytest.mark.parametrize("old, new, column", [
    ("0,sem,1", "0,sem,2", "task"),  # an integer: identical or different
    ("Show me the two red cubes.", "Show me the one red cube.", "text"),  # a text line
    ("Q=0.25 for o3", "Q=0.25 for o4", "text"),  # an object id inside text
    ("0,base", "0,mix1", "agent"),
])
def test_integers_ids_and_text_must_be_identical(old: str, new: str, column: str) -> None:
    v = compare_csv("r.csv", CSV, CSV.replace(old, new))
    assert v.status == DIFFERS and v.difference.where.endswith(f"column {column}")


def test_numbers_inside_text_are_tokenised() -> None:
    a = "task 3: Q = 0.3 (act), H[b] = 2.0794415416798357 nats\n"
    b = "task 3: Q = 0.30000000000000004 (act), H[b] = 2.079441541679836 nats\n"
    assert compare_texts("t.txt", a, b).status == EQUIVALENT
    assert compare_texts("t.txt", a, b.replace("task 3", "task 4")).status == DIFFERS
    assert compare_texts("t.txt", a, b.replace("(act)", "(ask)")).difference.where == "line 1"
    assert compare_texts("t.txt", a, a + "one more line\n").difference.where == "line 2"


def test_the_absolute_floor_near_zero() -> None:
    assert relative_difference(1e-13, -5e-13) == pytest.approx(6e-13 / (ATOL / RTOL), rel=1e-12)
    assert floats_agree(1e-13, -5e-13) and floats_agree(0.0, ATOL)
    assert not floats_agree(0.0, 3 * ATOL)
    assert floats_agree(1.0, 1.0 + RTOL / 2) and not floats_agree(1.0, 1.0 + 2 * RTOL)
    assert floats_agree(float("nan"), float("nan")) and not floats_agree(float("inf"), 1e308)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-1e6, 1e6, allow_nan=False), min_size=1, max_size=8),
       st.floats(-RTOL / 4, RTOL / 4), st.integers(0, 7))
def test_any_float_moved_within_the_tolerance_stays_equivalent(values: list[float], u: float, k: int) -> None:
    rows = "x\n" + "".join(f"{v!r}\n" for v in values)
    moved = list(values)
    moved[k % len(values)] *= 1 + u
    other = "x\n" + "".join(f"{v!r}\n" for v in moved)
    assert compare_csv("x.csv", rows, other).ok


@settings(max_examples=60, deadline=None)
@given(st.floats(0.01, 100.0), st.floats(10 * RTOL, 1e-3))
def test_any_float_moved_past_the_tolerance_differs(value: float, u: float) -> None:
    assert compare_csv("x.csv", f"x\n{value!r}\n", f"x\n{value * (1 + u)!r}\n").status == DIFFERS


def _figure(path: Path, ys: list[float], title: str = "cR") -> Path:
    fig, ax = plt.subplots()
    ax.plot([1, 2, 3], ys, label="π_sem")
    ax.fill_between([1, 2, 3], [y - 0.1 for y in ys], [y + 0.1 for y in ys], alpha=0.2)
    ax.set_title(title)
    ax.legend()
    save_figure(fig, path, dpi=40)
    plt.close(fig)
    return path


def test_pictures_are_compared_through_the_data_they_plot(tmp_path: Path) -> None:
    a = _figure(tmp_path / "a.png", [0.1, 0.2, 0.3])
    assert plotted_data(a)["axes"][0]["lines"][0]["y"] == [0.1, 0.2, 0.3]  # exact: the floats the test drew
    b = _figure(tmp_path / "b.png", [0.1, 0.2, 0.30000000000000004])
    assert compare_pictures("p.png", a, b).status in (IDENTICAL, EQUIVALENT)
    c = _figure(tmp_path / "c.png", [0.1, 0.2, 0.31])
    assert compare_pictures("p.png", a, c).status == DIFFERS
    d = _figure(tmp_path / "d.png", [0.1, 0.2, 0.3], title="mF1")
    assert compare_pictures("p.png", a, d).difference.where == "axes[0].title"


def test_pictures_without_plotted_data_are_compared_pixel_for_pixel(tmp_path: Path) -> None:
    for name, colour in (("a", "red"), ("b", "red"), ("c", "blue")):
        fig, ax = plt.subplots(figsize=(1, 1))
        ax.plot([0, 1], [0, 1], color=colour)
        fig.savefig(tmp_path / f"{name}.png", dpi=30, metadata={"Software": name})  # other bytes, same pixels
        plt.close(fig)
    assert plotted_data(tmp_path / "a.png") is None
    assert compare_pictures("p.png", tmp_path / "a.png", tmp_path / "b.png").status == IDENTICAL
    assert compare_pictures("p.png", tmp_path / "a.png", tmp_path / "c.png").status == DIFFERS


def _results(folder: Path, q: str = "0.14541446099088584", seed: int = 0) -> Path:
    (folder / "reading" / "runs").mkdir(parents=True)
    (folder / "reading" / "config.json").write_text(json.dumps({"seed": seed, "tasks": 3}))
    (folder / "reading" / "results.csv").write_text(CSV.replace("0.14541446099088584", q))
    (folder / "reading" / "traces.txt").write_text(f"learner: I think you are asking for this. (Q = {q})\n")
    (folder / "reading" / "timing.json").write_text(json.dumps({"wall": 1.0 + seed}))
    (folder / "other").mkdir()
    (folder / "other" / "stats.csv").write_text("p_value\n1e-13\n")
    _figure(folder / "reading" / "curves.png", [0.1, 0.2, float(q)])
    return folder


def test_folders_equivalent_under_the_contract(tmp_path: Path) -> None:
    ref = _results(tmp_path / "ref")
    run = _results(tmp_path / "run", q="0.14541446099088713")
    (run / "reading" / "runs" / "run_000.csv").write_text("x\n1\n")
    (run / "reading" / "timing.json").write_text(json.dumps({"wall": 7.0}))  # the clock is no result
    result = compare_folders(run, ref)
    assert result.ok
    statuses = {v.path: v.status for v in result.verdicts}
    assert statuses == {"other/stats.csv": IDENTICAL, "reading/config.json": IDENTICAL,
                        "reading/curves.png": EQUIVALENT, "reading/results.csv": EQUIVALENT,
                        "reading/traces.txt": EQUIVALENT}
    assert result.only_in_run == ["reading/runs/run_000.csv"]


def test_a_missing_folder_and_other_settings_are_one_line_each(tmp_path: Path) -> None:
    ref = _results(tmp_path / "ref")
    run = _results(tmp_path / "run", seed=1)
    shutil.rmtree(run / "other")
    result = compare_folders(run, ref)
    lines = [v.line() for v in result.verdicts]
    assert not result.ok and len(lines) == 2
    assert lines[0].startswith("missing    other/ (folder not in the run)")
    assert lines[1].startswith("differs    reading/config.json (seed: '0' (reference) vs '1' (run)")
    assert "different settings" in lines[1]


def test_the_command_prints_a_line_per_file_and_exits_0_or_1(tmp_path: Path, capsys) -> None:
    ref = _results(tmp_path / "ref")
    run = _results(tmp_path / "run", q="0.14541446099088713")
    assert main(["reproduce", "check", str(run), "--against", str(ref)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith(f"checking {run} against {ref}")
    assert "equivalent reading/results.csv (max relative difference 8.8e-15)" in out
    assert out[-1].startswith("5 compared: 2 identical, 3 equivalent, 0 differing, 0 missing")
    (run / "reading" / "traces.txt").write_text("learner: I think you are asking for this. (Q = 0.9)\n")
    assert main(["reproduce", "check", str(run), "--against", str(ref)]) == 1
    out = capsys.readouterr().out
    assert "differs    reading/traces.txt (line 1: '0.14541446099088584' (reference) vs '0.9' (run))" in out
    assert "NOT equivalent" in out


@pytest.mark.parametrize("argv, message", [
    (["reproduce", "check"], "check needs the results folder to judge"),
    (["reproduce", "check", "NOPE"], "run NOPE: no such folder"),
    (["reproduce", "check", "FILE"], "not a folder"),
    (["reproduce", "check", "RUN", "--against", "NOPE"], "reference NOPE: no such folder"),
    (["reproduce", "check", "RUN", "--against", "RUN"], "run and reference are the same folder"),
])
def test_bad_input_is_one_line_and_exit_2(argv: list[str], message: str, tmp_path: Path, capsys,
                                          monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "RUN").mkdir()
    (tmp_path / "FILE").write_text("x")
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and len(captured.err.splitlines()) == 1 and message in captured.err


def test_the_reference_defaults_to_the_matching_published_folder(tmp_path: Path) -> None:
    published = published_results()
    assert published is not None and (published / "chapter5" / "code").is_dir()
    assert matching_reference(tmp_path / "x" / "chapter5" / "code", published) == published / "chapter5" / "code"
    (tmp_path / "all" / "chapter4").mkdir(parents=True)
    assert matching_reference(tmp_path / "all", published) == published
    with pytest.raises(Exception, match="matches several folders"):
        matching_reference(tmp_path / "code", published)
    with pytest.raises(Exception, match="no folder of"):
        matching_reference(tmp_path / "nothing-like-it", published)


def test_a_published_folder_checks_equivalent_to_itself_copied(tmp_path: Path, capsys) -> None:
    published = published_results()
    copy = tmp_path / "chapter5" / "code"
    shutil.copytree(published / "chapter5" / "code", copy)
    assert main(["reproduce", "check", str(copy)]) == 0
    assert "equivalent under the contract" in capsys.readouterr().out.splitlines()[-1]
