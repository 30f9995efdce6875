"""Engine benchmarks: itl's fast path vs ProbLog's pipeline on the same belief programs.

``bench_one`` (``itl bench engine``): itl in this process vs ProbLog's SDD route run both ways, each
in its own capped subprocess -- ``get_evaluatable("sdd")`` with ``sdd_auto_gc=True``, and
``get_evaluatable()`` (what the ``problog`` command does: SDD without auto-gc).  Neither is always
faster, so the speedup is taken against the faster of the two (subprocesses: :mod:`.sandbox`).
Three workloads (:mod:`.workloads`): ``exactly`` ("exactly c" constraints over random conjunctions,
drawn anew for each size), ``nested`` (the same constraints at every size, over more objects: a sweep
over the object count) and ``relational`` (analyses of instructions whose PP has its own quantifier:
nested quantifiers in Δ).
``bench_memory`` (``itl bench memory``): RSS over many hypothetical updates; ``bench_map`` (``itl
bench map``): MAP with the tie rule.  Whole-process comparisons are :mod:`.infer`.
"""

from __future__ import annotations

import json
import random
import resource
import statistics
import sys
import time
from dataclasses import dataclass

from itl.benchmarking.sandbox import MEM_CAP_GIB, Capped, run_capped
from itl.benchmarking.tables import pl_cell, speedup_cell

MODES = ("auto-gc", "default")  # ProbLog SDD with sdd_auto_gc=True / get_evaluatable() (the problog command)

_PROBLOG_SCRIPT = r"""
import json, signal, sys, time
from problog import get_evaluatable
from problog.program import PrologString
mode, cap = sys.argv[1], float(sys.argv[2])
text = sys.stdin.read()
signal.setitimer(signal.ITIMER_REAL, cap)  # SIGALRM's default action ends the process at the cap
t = time.perf_counter()
if mode == "auto-gc":
    res = get_evaluatable("sdd").create_from(PrologString(text), sdd_auto_gc=True).evaluate()
else:
    res = get_evaluatable().create_from(PrologString(text)).evaluate()
dt = time.perf_counter() - t
print(json.dumps({"seconds": dt, "marginals": {str(k): v for k, v in res.items()}}))
"""

def run_problog(text: str, mode: str, cap: float, mem_gib: float | None = MEM_CAP_GIB) -> tuple[Capped, dict | None]:
    """ProbLog's SDD evaluation of ``text`` (``mode`` in :data:`MODES`) in a capped subprocess.

    Returns the run and, if it finished, ``{"seconds": create_from + evaluate time, "marginals": ...}``.
    """
    run = run_capped([sys.executable, "-c", _PROBLOG_SCRIPT, mode, str(cap)], cap, mem_gib, text, alarm_is_cap=True)
    return run, (json.loads(run.stdout) if run.status == "ok" else None)


@dataclass
class Row:
    objects: int
    predicates: int
    constraints: int
    itl_compile_ms: float
    itl_update_ms: float  # conjoin a new utterance + all marginals (median)
    itl_reweight_ms: float  # all marginals with new weights (median)
    itl_mpe_ms: float
    circuit_size: int
    itl_peak_mb: float
    problog_s: float | None  # ProbLog's fastest finished path (None: neither finished)
    problog_peak_mb: float | None
    speedup: float | None  # fastest ProbLog time / itl (compile + first update); a lower bound if flagged
    max_abs_diff: float | None  # over all atoms and all finished ProbLog runs
    problog_gc_s: float | None = None  # sdd_auto_gc=True
    problog_gc_mb: float | None = None
    problog_gc_status: str = "-"  # ok / cap / oom / error / - (not run)
    problog_default_s: float | None = None  # get_evaluatable() = the problog command's path
    problog_default_mb: float | None = None
    problog_default_status: str = "-"
    problog_best: str | None = None  # "auto-gc" / "default"
    speedup_lower_bound: bool = False
    itl_s: float | None = None  # compile + first update, the figure the speedup divides by
    workload: str = "exactly"  # see WORKLOADS
    vtree_order: str = "fitted"  # predicate order within an object (itl.reasoning.vtree.VTREE_ORDERS)
    refits: int | None = None  # fitted: the utterances that joined groups (their update includes a refit)
    itl_refit_ms: float | None = None  # fitted: the median refit among them (Theory.reordered)


WORKLOADS = ("exactly", "nested", "relational")


def _ms(xs: list[float]) -> float:
    return 1000 * statistics.median(xs)


def bench_one(
    n_objects: int,
    n_constraints: int = 4,
    n_predicates: int = 13,
    cap: float = 60.0,
    seed: int = 0,
    problog: bool = True,
    mem_gib: float | None = MEM_CAP_GIB,
    workload: str = "exactly",
    vtree_order: str = "fitted",
) -> Row:
    """One table row: itl timings on ``workloads.make(...)`` (``workload="nested"``:
    ``workloads.make_nested``; ``"relational"``: ``workloads.make_relational``, whose 13 symbols are the
    blocks vocabulary); ProbLog both ways on base + first utterance.

    ``fitted`` is a belief's path: the order is fitted to the base Δ, and an utterance that joins two of its
    groups refits it within the timed update (:meth:`Theory.reordered`, once per utterance).  The other orders
    that read Δ (``first-use``, ``components``) are fitted to the base Δ and the utterance measured, as a
    belief would be compiled for the Δ it holds after the update: each alternative utterance is then timed on
    its own compilation of the base (compile time: the first's)."""
    from itl.benchmarking import workloads
    from itl.reasoning import Theory
    from itl.reasoning.vtree import order_key

    if workload not in WORKLOADS:
        raise ValueError(f"unknown workload {workload!r}; expected one of {', '.join(WORKLOADS)}")
    if workload == "relational":
        w = workloads.make_relational(n_objects, n_constraints, seed=seed)
        n_predicates = len(w.predicates)
    elif workload == "nested":
        w = workloads.make_nested(n_objects, n_constraints, n_predicates, seed=seed)
    else:
        w = workloads.make(n_objects, n_constraints, n_predicates, seed=seed)
    refit = vtree_order == "fitted"
    fitted = not refit and order_key(vtree_order) is not None  # the order depends on the formulas it is given

    def compiled(u) -> tuple[Theory, float]:
        t0 = time.perf_counter()
        th = Theory.from_problog(w.program, order_key=order_key(vtree_order, w.base if refit else [*w.base, u]))
        for f in w.base:
            th = th.conjoin(f)
        return th, time.perf_counter() - t0

    th, compile_s = compiled(w.utterances[0])
    updates, hyps, first_marg, refits = [], [], None, []
    for i, u in enumerate(w.utterances):
        if fitted and i:
            th, _ = compiled(u)
        t = time.perf_counter()
        on = th
        if refit and not th.order_key.fits([*w.base, u]):
            t_refit = time.perf_counter()
            on = th.reordered(order_key("fitted", [*w.base, u]))
            refits.append(time.perf_counter() - t_refit)
        hyp = on.conjoin(u)
        marg = hyp.marginals()
        updates.append(time.perf_counter() - t)
        hyps.append(hyp)
        first_marg = first_marg or marg
    first = hyps[0]
    rng = random.Random(seed)
    rew = []
    for _ in range(20):
        ws = w.reweights(rng)
        t = time.perf_counter()
        first.marginals(ws)
        rew.append(time.perf_counter() - t)
    t = time.perf_counter()
    first.mpe()
    mpe_s = time.perf_counter() - t
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    itl_s = compile_s + updates[0]
    row = Row(
        n_objects,
        n_predicates,
        n_constraints,
        1000 * compile_s,
        _ms(updates),
        _ms(rew),
        1000 * mpe_s,
        first.size,
        peak,
        None,
        None,
        None,
        None,
        itl_s=itl_s,
        workload=workload,
        vtree_order=vtree_order,
        refits=len(refits) if refit else None,
        itl_refit_ms=_ms(refits) if refits else None,
    )
    if problog:
        _add_problog(row, workloads.query_text(first), first_marg, cap, mem_gib)
    return row


def _add_problog(row: Row, text: str, marg: dict[str, float], cap: float, mem_gib: float | None) -> None:
    finished: dict[str, float] = {}
    failed: list[float] = []
    diffs: list[float] = []
    for mode in MODES:
        run, res = run_problog(text, mode, cap, mem_gib)
        key = "gc" if mode == "auto-gc" else "default"
        setattr(row, f"problog_{key}_status", run.status)
        setattr(row, f"problog_{key}_mb", run.peak_mb)
        if res is None:
            failed.append(cap if run.status == "cap" else run.seconds)
            continue
        setattr(row, f"problog_{key}_s", res["seconds"])
        finished[mode] = res["seconds"]
        diffs.append(max(abs(res["marginals"][a] - p) for a, p in marg.items()))
    if finished:
        row.problog_best = min(finished, key=finished.__getitem__)
        row.problog_s = finished[row.problog_best]
        row.problog_peak_mb = row.problog_gc_mb if row.problog_best == "auto-gc" else row.problog_default_mb
        row.speedup = row.problog_s / row.itl_s
        row.max_abs_diff = max(diffs)
    elif failed:  # no answer from ProbLog within max(failed) seconds: a lower bound
        row.speedup, row.speedup_lower_bound = max(failed) / row.itl_s, True


def format_table(rows: list[Row], cap: float, header: bool = True, show_order: bool = False,
                 show_workload: bool = False) -> str:
    """Fixed-width table (< 120 columns without the lead columns); PL = ProbLog (gc: sdd_auto_gc=True,
    default: the problog command).  ``show_order`` / ``show_workload``: first columns naming each row's
    vtree order / workload (rows of several side by side)."""
    fmt = "{:>3} {:>4} {:>4} {:>8} {:>8} {:>8} {:>7} {:>7} {:>8} {:>6} {:>9} {:>6} {:>8} {:>7}"
    if show_order:
        fmt = "{:<12} " + fmt
    if show_workload:
        fmt = "{:<10} " + fmt
    lines = []

    def lead_of(r: Row | None) -> tuple[str, ...]:
        if r is None:
            return (*(("workload",) if show_workload else ()), *(("vtree",) if show_order else ()))
        return (*((r.workload,) if show_workload else ()), *((r.vtree_order,) if show_order else ()))

    if header:
        lead = lead_of(None)
        lines.append(
            fmt.format(
                *lead,
                "obj",
                "pred",
                "cons",
                "compile",
                "update",
                "reweight",
                "mpe",
                "size",
                "PL gc s",
                "MB",
                "PL dflt s",
                "MB",
                "speedup",
                "max|d|",
            )
        )
        lines.append(fmt.format(*(("",) if show_workload else ()), *(("order",) if show_order else ()),
                                "", "", "", "ms", "ms", "ms", "ms", "", "", "",
                                "", "", "vs best", ""))
    for r in rows:
        mb_gc = "-" if r.problog_gc_mb is None else f"{r.problog_gc_mb:.0f}"
        mb_d = "-" if r.problog_default_mb is None else f"{r.problog_default_mb:.0f}"
        df = "-" if r.max_abs_diff is None else f"{r.max_abs_diff:.0e}"
        lines.append(
            fmt.format(
                *lead_of(r),
                r.objects,
                r.predicates,
                r.constraints,
                f"{r.itl_compile_ms:.1f}",
                f"{r.itl_update_ms:.2f}",
                f"{r.itl_reweight_ms:.2f}",
                f"{r.itl_mpe_ms:.1f}",
                r.circuit_size,
                pl_cell(r.problog_gc_status, r.problog_gc_s, cap),
                mb_gc,
                pl_cell(r.problog_default_status, r.problog_default_s, cap),
                mb_d,
                speedup_cell(r.speedup, r.speedup_lower_bound),
                df,
            )
        )
    return "\n".join(lines)


def bench_memory(updates: int = 10_000, n_objects: int = 8, seed: int = 0) -> dict:
    """Peak RSS before/after many hypothetical updates (conjoin + marginals, then dropped)."""
    import psutil

    from itl.benchmarking import workloads
    from itl.reasoning import Theory

    w = workloads.make(n_objects, 4, seed=seed)
    th = Theory.from_problog(w.program)
    for f in w.base:
        th = th.conjoin(f)
    proc = psutil.Process()
    warm = max(1, updates // 10)
    samples = []
    t = time.perf_counter()
    for i in range(updates):
        hyp = th.conjoin(w.utterances[i % len(w.utterances)])
        hyp.entropy()
        del hyp
        if i + 1 == warm:
            samples.append(proc.memory_info().rss)
    samples.append(proc.memory_info().rss)
    return {
        "updates": updates,
        "seconds": time.perf_counter() - t,
        "rss_after_warmup_mb": samples[0] / 2**20,
        "rss_end_mb": samples[-1] / 2**20,
        "growth_mb": (samples[-1] - samples[0]) / 2**20,
        "live_sdd_nodes": th._comp.mgr.live_count(),
    }


def bench_map(n_objects: int = 8, n_predicates: int = 13, n_constraints: int = 4, seed: int = 0,
              repeats: int = 20) -> dict:
    """Median / min ms of ``Belief.map_assignment`` (MAP with the tie rule) on a fresh theory value,
    i.e. including reading the circuit, for grounded weights and for base weights (all 0.5: every
    model of Δ ties)."""
    from itl.belief.mpe import canonical_mpe
    from itl.benchmarking import workloads

    b = workloads.belief(n_objects, n_constraints, n_predicates, seed)
    out: dict = {"objects": n_objects, "symbols": n_predicates, "constraints": n_constraints,
                 "circuit_size": b.theory.size}
    for kind in ("grounded", "base"):
        weights, times = b.weights(kind), []
        for _ in range(repeats):
            th = b.theory.with_weights({})  # same Δ, no cached circuit reading
            t = time.perf_counter()
            canonical_mpe(th, weights, b.atoms())
            times.append(time.perf_counter() - t)
        out[f"{kind}_median_ms"] = 1000 * statistics.median(times)
        out[f"{kind}_min_ms"] = 1000 * min(times)
    return out
