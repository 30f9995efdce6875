"""Benchmark plumbing (itl bench engine|infer): row logic, capped subprocesses, output comparison, committed files.

No timing is asserted: only statuses, agreement of answers and the shape of the reports.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from itl.benchmarking import engine as bench
from itl.benchmarking import infer, sandbox, tables, workloads
from itl.cli.bench_cmd import _seeds

PROGRAMS = Path(__file__).resolve().parents[1] / "benchmarks" / "programs"


@pytest.mark.parametrize("name", sorted(workloads.PROGRAM_FILES))
def test_committed_programs_reproduce_byte_for_byte(name):
    assert workloads.program_file_text(name) == (PROGRAMS / name).read_text(encoding="utf-8")


def test_engine_row_problog_both_modes_agree():
    row = bench.bench_one(4, cap=60)
    assert row.problog_gc_status == row.problog_default_status == "ok"
    assert row.problog_best in bench.MODES and not row.speedup_lower_bound
    assert row.problog_s == min(row.problog_gc_s, row.problog_default_s)  # exact: min picks one of the two timings
    assert row.problog_peak_mb == (row.problog_gc_mb if row.problog_best == "auto-gc" else row.problog_default_mb)
    assert row.max_abs_diff is not None and row.max_abs_diff <= 1e-9
    assert row.speedup == pytest.approx(row.problog_s / row.itl_s)
    assert row.circuit_size > 0 and row.itl_compile_ms > 0 and row.problog_gc_mb > 0
    table = bench.format_table([row], 60)
    assert len(table.splitlines()) == 3 and max(map(len, table.splitlines())) <= 120
    assert '"problog_default_s"' in tables.to_json([row])


def test_engine_row_over_cap_is_a_lower_bound():
    row = bench.bench_one(4, cap=1e-4)  # ProbLog's evaluation alone takes far longer than 0.1 ms
    assert row.problog_gc_status == row.problog_default_status == "cap"
    assert row.problog_s is None and row.max_abs_diff is None and row.speedup_lower_bound
    cells = bench.format_table([row], 1e-4).splitlines()[-1].split()
    assert cells[-2].startswith(">") and cells[-2].endswith("x") and ">0.0001" in cells


def test_run_capped_statuses():
    ok = sandbox.run_capped([sys.executable, "-c", "print(input())"], 30, stdin_text="hi\n")
    assert (ok.status, ok.stdout, ok.returncode) == ("ok", "hi\n", 0) and ok.peak_mb > 0
    oom = sandbox.run_capped([sys.executable, "-c", "b = bytearray(3 * 2**30)"], 30, mem_gib=1.0)
    assert oom.status == "oom"
    slow = sandbox.run_capped([sys.executable, "-c", "import time; time.sleep(60)"], 0.5)
    assert slow.status == "cap"
    err = sandbox.run_capped([sys.executable, "-c", "raise SystemExit(3)"], 30)
    assert (err.status, err.returncode) == ("error", 3)


def test_parse_and_compare_outputs():
    a = "a:\t0.14634146\nb:\t0.51219512\n"
    assert infer.parse_marginals(a) == {"a": 0.14634146, "b": 0.51219512}  # exact: numbers parsed from fixed text
    assert infer.parse_marginals("count(x,1):\t0.5\n") == {"count(x,1)": 0.5}  # exact: a number parsed from fixed text
    assert infer.compare_outputs(a, a) == ("bytes", 0.0)  # exact: identical text gives the literal 0
    assert infer.compare_outputs(a, "  a:\t0.14634146 \nb:\t0.51219512\n")[0] == "tol"
    status, d = infer.compare_outputs(a, "a:\t0.14634146\nb:\t0.51219513\n")
    assert status == "no" and d == pytest.approx(1e-8)
    assert infer.compare_outputs(a, "a:\t0.14634146\n") == ("no", None)
    assert infer.compare_outputs(a, "Traceback ...") == ("no", None)


def test_infer_row_on_a_tiny_file(tmp_path):
    prog = tmp_path / "tiny.pl"
    prog.write_text("0.3::a. 0.6::b.\nc :- a, b.\nevidence(c, false).\nquery(a). query(b).\n")
    row = infer.infer_row("tiny", prog, cap=60)
    assert row.problog_status == row.itl_status == "ok"
    assert row.identical == "bytes" and row.ratio is not None and not row.ratio_lower_bound
    s = infer.infer_summary([row])
    assert s["all_identical"] and s["median_ratio"] == row.ratio
    lines = infer.format_infer_table([row], 60).splitlines()
    assert len(lines) == 2 and lines[1].split()[-1] == "bytes"
    assert "identical: yes" in infer.format_infer_summary(s)


def test_infer_summary_slow_files_and_lower_bounds():
    rows = [
        infer.InferRow("f1", 0.3, 80, "ok", 0.25, 30, "ok", 1.2, False, "bytes", 0.0),
        infer.InferRow("f2", 6.0, 900, "ok", 0.25, 30, "ok", 24.0, False, "bytes", 0.0),
        infer.InferRow("f3", 120.0, 3000, "cap", 0.25, 30, "ok", 480.0, True, "-", None),
    ]
    s = infer.infer_summary(rows)
    assert s["median_ratio"] == 24.0 and s["ratio_is_lower_bound"]  # exact: the median of three ratios is the middle one
    assert s["slow_files"] == {"f2": 24.0, "f3": 480.0} and not s["all_identical"]  # exact: the ratios the test gave, passed through
    assert ">120" in infer.format_infer_table(rows, 120) and ">480x" in infer.format_infer_table(rows, 120)


def test_seed_ranges():
    assert _seeds("0-7") == list(range(8))
    assert _seeds("0,3, 5") == [0, 3, 5]
    assert _seeds("0-2,7") == [0, 1, 2, 7]


def test_relational_workload_marginals_equal_the_enumerator():
    from itl.logic.enumeration import marginals_by_enumeration
    from itl.logic.formula import Count, Quantified, conj
    from itl.reasoning import Theory

    def counts(f):
        return isinstance(f, Count) or any(counts(c) for c in f.children())

    counting = 0
    for seed in range(4):
        w = workloads.make_relational(4, 3, seed=seed, n_utterances=3, symbols=("cube", "cylinder", "rectangle"))
        assert len(w.base) == 2 and 1 <= len(w.utterances) <= 3 and len(w.weights) == 12
        assert not any(isinstance(f, Quantified) for f in [*w.base, *w.utterances])
        counting += any(counts(f) for f in [*w.base, *w.utterances])
        th = Theory.from_problog(w.program)
        for f in w.base:
            th = th.conjoin(f)
        for u in w.utterances:
            got = th.conjoin(u).marginals()
            want = marginals_by_enumeration(conj(*w.base, u), list(w.weights), w.weights)
            assert max(abs(got[a] - want[a]) for a in w.weights) <= 1e-12
    assert counting >= 2  # nested quantifiers became counting constraints


def test_engine_row_relational_agrees_with_problog():
    row = bench.bench_one(5, cap=60, workload="relational")
    assert row.workload == "relational" and row.predicates == 13
    assert row.problog_gc_status == row.problog_default_status == "ok"
    assert row.max_abs_diff is not None and row.max_abs_diff <= 1e-9
    with pytest.raises(ValueError, match="workload"):
        bench.bench_one(4, workload="spiral", problog=False)


def _skeleton(w: workloads.Workload) -> list[tuple]:
    """Each formula's counted predicate pairs, counts and literals (what make_nested keeps across sizes)."""
    from itl.logic.formula import Count

    out = []
    for f in [*w.base, *w.utterances]:
        parts = f.children()
        count = next(g for g in parts if isinstance(g, Count))
        out.append((sorted({a.pred for a in count.atoms()}), count.op, count.k,
                    [str(g) for g in parts if not isinstance(g, Count)]))
    return out


def test_nested_workload_is_the_same_constraints_over_more_objects():
    for seed in range(3):
        w6, w9, w20 = (workloads.make_nested(n, 6, 13, seed=seed) for n in (6, 9, 20))
        assert len(w6.base) == 5 and len(w6.utterances) == 8
        assert _skeleton(w6) == _skeleton(w9) == _skeleton(w20)
        assert all(w20.weights[a] == v for a, v in w6.weights.items())  # the shared atoms keep their weights
        assert len(w20.weights) == 20 * 13
    # make() draws anew per size: its 24- and 32-object Δ hold different constraints
    assert _skeleton(workloads.make(24, 6, 13)) != _skeleton(workloads.make(32, 6, 13))


def test_nested_circuits_grow_with_the_object_count_in_every_order():
    from itl.reasoning import Theory
    from itl.reasoning.vtree import VTREE_ORDERS, order_key

    for order in VTREE_ORDERS:
        sizes = []
        for n in (6, 8, 10):
            w = workloads.make_nested(n, 6, 13, seed=0)
            th = Theory.from_problog(w.program, order_key=order_key(order, [*w.base, w.utterances[0]]))
            for f in [*w.base, w.utterances[0]]:
                th = th.conjoin(f)
            sizes.append(th.size)
        assert sizes == sorted(sizes) and sizes[0] < sizes[-1], (order, sizes)


def test_nested_workload_marginals_equal_the_enumerator():
    from itl.logic.enumeration import marginals_by_enumeration
    from itl.logic.formula import conj
    from itl.reasoning import Theory
    from itl.reasoning.vtree import order_key

    for seed in range(4):
        w = workloads.make_nested(4, 3, 3, seed=seed, n_utterances=2)
        for order in ("alphabetical", "components"):
            for u in w.utterances:
                th = Theory.from_problog(w.program, order_key=order_key(order, [*w.base, u]))
                got = th.conjoin(conj(*w.base, u)).marginals()
                want = marginals_by_enumeration(conj(*w.base, u), list(w.weights), w.weights)
                assert max(abs(got[a] - want[a]) for a in w.weights) <= 1e-12


def test_engine_row_nested_components_agrees_with_problog():
    row = bench.bench_one(5, n_constraints=4, cap=60, workload="nested", vtree_order="components")
    assert row.workload == "nested" and row.vtree_order == "components"
    assert row.problog_gc_status == row.problog_default_status == "ok"
    assert row.max_abs_diff is not None and row.max_abs_diff <= 1e-9


def test_engine_command_runs_each_workload_and_order(capsys):
    from itl.cli import main

    argv = ["bench", "engine", "--no-problog", "--objects", "6", "--constraints", "3"]
    assert main([*argv, "--workload", "exactly,nested", "--vtree-order", "alphabetical,components"]) == 0
    rows = [ln.split()[:3] for ln in capsys.readouterr().out.splitlines()[2:6]]
    assert rows == [["exactly", "alphabetical", "6"], ["exactly", "components", "6"],
                    ["nested", "alphabetical", "6"], ["nested", "components", "6"]]
    assert main([*argv, "--workload", "exactly,spiral"]) == 1
    assert "--workload: expected comma-separated names out of exactly, nested, relational" in capsys.readouterr().err
    assert main(["bench", "engine", "--no-problog", "--objects", "3", "--workload", "nested"]) == 1
    assert "the nested workload needs at least 4 objects" in capsys.readouterr().err
