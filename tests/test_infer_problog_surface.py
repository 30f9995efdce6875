"""``itl infer`` speaks the ``problog`` command's language: task word ``mpe``, ``--format prolog``, ``-o FILE``,
``--propagate-evidence`` / ``--dont-propagate-evidence``; its output is compared byte for byte with the
``problog`` command's (ProbLog 2.3.0, run as a subprocess) where the numbers print exactly, and within 1e-9
elsewhere.  Also what ``itl infer`` computes now (the relevant ground program only) against ProbLog on
random programs, and that loading never scans the text per atom."""

from __future__ import annotations

import subprocess

import pytest
from hypothesis import HealthCheck, given, settings

from itl.benchmarking.infer import problog_cmd
from itl.cli import main
from itl.cli.infer_cmd import query_marginals
from itl.errors import ItlError
from tests.problog_programs import program
from tests.test_reasoning_differential import PRELUDE, problog_answer

ALARM = """0.7::burglary.
0.2::earthquake.
0.9::p_alarm1.
0.8::p_alarm2.
0.1::p_alarm3.
alarm :- burglary, earthquake, p_alarm1.
alarm :- burglary, \\+earthquake, p_alarm2.
alarm :- \\+burglary, earthquake, p_alarm3.
evidence(alarm,true).
query(burglary).
query(earthquake).
"""
# programs whose `problog` and `problog mpe` outputs itl must reproduce byte for byte
PROGRAMS = {
    "alarm": ALARM,
    "order": "0.3::a. 0.6::b. 0.2::z.\nc :- a, b.\nquery(z). query(c). query(a).\nevidence(b).\n",
    "no_queries": "0.3::a. 0.6::b.\nc :- a, b.\nevidence(b).\n",
    "prob_rule": "0.3::a.\n0.6::b :- a.\nquery(b).\n",
    "args": "0.4::p(k1). 0.7::p(k2).\n0.5::q(X) :- p(X).\nquery(q(k1)). query(p(k2)).\n",
    # weights summing to 1 as decimals, not as floats: `none` is 0 (before: 1.110223e-16)
    "ad_sums_to_one": "0.57::d(1); 0.31::d(2); 0.12::d(3).\nnone :- \\+ d(1), \\+ d(2), \\+ d(3).\n"
                      "query(none). query(d(1)).\n",
}


def problog(*argv: str) -> str:
    """stdout of the ``problog`` command."""
    done = subprocess.run([*problog_cmd(), *argv], capture_output=True, text=True, check=True)
    return done.stdout


def itl(capsys, *argv: str) -> str:
    assert main(["infer", *argv]) == 0, capsys.readouterr().err
    return capsys.readouterr().out


@pytest.mark.parametrize("name", sorted(PROGRAMS))
def test_task_word_mpe_and_marginals_print_what_problog_prints(tmp_path, capsys, name: str) -> None:
    """Fails before: `itl infer mpe FILE` was `unrecognized arguments`, and `--mpe` printed another format."""
    path = tmp_path / f"{name}.pl"
    path.write_text(PROGRAMS[name])
    assert itl(capsys, "mpe", str(path)) == problog("mpe", str(path))
    assert itl(capsys, str(path)) == problog(str(path))


def test_alarm_mpe_is_the_joint_probability(tmp_path, capsys) -> None:
    path = tmp_path / "alarm.pl"
    path.write_text(ALARM)
    assert itl(capsys, "mpe", str(path)).splitlines() == ["burglary", "\\+earthquake", "% Probability: 0.36288"]


def test_format_prolog_and_output_file(tmp_path, capsys) -> None:
    """Fails before: --format prolog and -o were refused."""
    path = tmp_path / "order.pl"
    path.write_text(PROGRAMS["order"])
    # these numbers print exactly: byte for byte
    assert itl(capsys, "--format", "prolog", str(path)) == problog("--format", "prolog", str(path))
    out, ref = tmp_path / "itl.txt", tmp_path / "problog.txt"
    assert itl(capsys, "-o", str(out), str(path)) == ""
    problog("-o", str(ref), str(path))
    assert out.read_text() == ref.read_text()
    # an option between the task word and the file, as problog's users write it
    assert itl(capsys, "mpe", "-o", str(out), str(path)) == ""
    assert out.read_text() == problog("mpe", str(path))
    # full floats: same atoms in the same order, values within 1e-9
    alarm = tmp_path / "alarm.pl"
    alarm.write_text(ALARM)
    got = [line.split(", ") for line in itl(capsys, "--format", "prolog", str(alarm)).splitlines()]
    want = [line.split(", ") for line in problog("--format", "prolog", str(alarm)).splitlines()]
    assert [g[0] for g in got] == [w[0] for w in want]
    for g, w in zip(got, want, strict=True):
        assert float(g[1].rstrip(").")) == pytest.approx(float(w[1].rstrip(").")), rel=1e-9, abs=1e-12)


def test_propagate_evidence_flags(tmp_path, capsys) -> None:
    """Without propagation `problog` lists the instance the evidence rules out, at 0; with it (the default),
    not.  Fails before: the flags were refused."""
    path = tmp_path / "p.pl"
    path.write_text("0.3::a(1). 0.4::a(2).\nevidence(a(1),false).\nquery(a(_)).\n")
    off = itl(capsys, "--dont-propagate-evidence", str(path))
    assert off == problog("--dont-propagate-evidence", str(path)) and off.startswith("a(1):\t0 ")
    on = itl(capsys, "--propagate-evidence", str(path))
    assert on == problog("--propagate-evidence", str(path)) == itl(capsys, str(path)) and "a(1)" not in on


def test_other_tasks_are_one_line_refusals_naming_problog(tmp_path, capsys) -> None:
    path = tmp_path / "p.pl"
    path.write_text("0.5::a.\nquery(a).\n")
    assert main(["infer", "sample", str(path)]) == 1
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and f"problog sample {path}" in err and f"itl infer {path}" in err
    assert main(["infer", "mpe", "--format", "prolog", str(path)]) == 1
    assert "no --format prolog" in capsys.readouterr().err
    assert main(["infer", "mpe", "--dont-propagate-evidence", str(path)]) == 1
    assert main(["infer", "nosuch", str(path)]) == 1
    assert "unknown task 'nosuch'" in capsys.readouterr().err


def test_a_failed_answer_leaves_no_output_file(tmp_path, capsys) -> None:
    path = tmp_path / "inc.pl"
    path.write_text("0.5::a.\nb :- fail.\nevidence(b).\nquery(a).\n")
    out = tmp_path / "out.txt"
    assert main(["infer", "-o", str(out), str(path)]) == 1
    assert "inconsistent" in capsys.readouterr().err and not out.exists()


@settings(max_examples=200, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(program())
def test_relevant_marginals_are_problogs(text: str) -> None:
    """What `itl infer` computes (only the relevant ground program) against ProbLog's pipeline."""
    text = PRELUDE + text
    ref = problog_answer(text)
    try:
        got = query_marginals(text)
    except ItlError:
        assert not isinstance(ref, dict), f"itl refuses, ProbLog answers {ref}\n{text}"
        return
    assert isinstance(ref, dict), f"ProbLog refuses ({ref}), itl answers {got}\n{text}"
    assert list(got) == list(ref), text  # the same queries in the same order (--format prolog prints it)
    for q, p in ref.items():
        assert got[q] == pytest.approx(p, rel=1e-9, abs=1e-9), f"{q}\n{text}"


def test_loading_never_locates_atoms(monkeypatch) -> None:
    """Line and column are for error messages only: loading a program of many facts never computes one
    (each took a scan of the text: quadratic loading).  Fails before: every atom's probability was located."""
    from itl.reasoning import ground_program

    def refuse(*_: object) -> None:
        raise AssertionError("a location computed while loading")

    monkeypatch.setattr(ground_program, "_location", refuse)
    text = "".join(f"0.{i % 9 + 1}::f(c{i}).\n" for i in range(500)) + "0.3::d(1); 0.7::d(2).\nquery(f(c1)).\n"
    assert query_marginals(text) == {"f(c1)": pytest.approx(0.2, rel=1e-9)}
    from itl.reasoning import Theory

    assert len(Theory.from_problog(text).atoms) == 502
    monkeypatch.undo()
    with pytest.raises(ItlError, match=r"line 2, column 1"):  # an error still names where
        Theory.from_problog("0.5::a.\n2::b.\nquery(b).\n")


def test_bench_infer_fact_rows(tmp_path, capsys) -> None:
    """The large-fact-file rows of `itl bench infer` (a small count here: the row, not its time, is tested)."""
    from itl.benchmarking.infer import fact_files, infer_row
    from itl.cli.bench_cmd import _fact_counts

    assert _fact_counts("10000,0,40_000") == [10000, 40000]
    with pytest.raises(ItlError, match="--facts"):
        _fact_counts("ten")
    (label, path), = fact_files([300], tmp_path)
    assert label == "300 facts" and path.read_text().count("::f(c") == 300
    row = infer_row(label, path, cap=120.0)
    assert row.problog_status == row.itl_status == "ok" and row.identical == "bytes"


def _problog_mpe_text(text: str) -> str | None:
    """What ``problog mpe`` prints for the program (its own printer, in process); None when it fails."""
    import contextlib
    import io

    from problog.tasks.mpe import print_result

    from tests.test_mpe_relevant import problog_mpe_answer

    answer = problog_mpe_answer(text)
    if answer is None:
        return None
    out = io.StringIO()
    with contextlib.redirect_stdout(out):  # (it prints the probability line to stdout whatever its output)
        print_result((True, answer), out)
    return out.getvalue()


def test_seeded_random_programs_mpe_text_is_problogs_byte_for_byte() -> None:
    """Where ``problog mpe`` answers, its answer is the unique maximum (brute force) and its probability the
    right one, ``itl infer mpe`` prints the same bytes: the literals in query order, the probability to 10
    digits."""
    from itl.cli.infer_cmd import mpe_report, mpe_text
    from tests.test_mpe_relevant import decided_cases

    def reference(text: str) -> tuple[str, float] | None:
        out = _problog_mpe_text(text)
        return None if out is None else (out, float(out.rsplit("% Probability: ", 1)[1]))

    compared = 0
    for text, _, (ref, _) in decided_cases(11, 120, reference):
        assert mpe_text(*mpe_report(text)[:2]) == ref, text
        compared += 1
    assert compared >= 30
