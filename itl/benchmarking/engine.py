"""Engine benchmarks: itl's fast path vs ProbLog's pipeline on the same belief programs.

``bench_one`` (``itl bench engine``): itl in this process vs ProbLog's SDD route run both ways, each
in its own capped subprocess -- ``get_evaluatable("sdd")`` with ``sdd_auto_gc=True``, and
``get_evaluatable()`` (what the ``problog`` command does: SDD without auto-gc).  Neither is always
faster, so the speedup is taken against the faster of the two.  ``bench_infer`` (``itl bench
infer``): whole processes, ``problog FILE`` vs ``itl infer FILE``, outputs compared.

Every subprocess runs with an address-space limit (``RLIMIT_AS``), so a blow-up is reported as "OOM"
instead of swapping the machine.  Its peak RSS is the kernel's ``ru_maxrss`` for that child, read
with ``os.wait4`` (exact per child, no polling, no ``/usr/bin/time``).
"""

from __future__ import annotations

import json
import os
import random
import resource
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path

MEM_CAP_GIB = 6.0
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

_OOM_MARKERS = ("MemoryError", "bad_alloc", "alloc failed", "Cannot allocate memory", "out of memory")


@dataclass
class Capped:
    """Outcome of one capped subprocess."""

    status: str  # "ok", "cap" (over the time cap), "oom" (address-space limit hit), "error"
    seconds: float  # wall time from start to exit (or to the kill)
    peak_mb: float  # ru_maxrss of the child
    stdout: str
    stderr: str
    returncode: int


def _limit_as(mem_bytes: int | None):
    def set_limit() -> None:
        if mem_bytes:
            resource.setrlimit(resource.RLIMIT_AS, (mem_bytes, mem_bytes))

    return set_limit


def run_capped(
    cmd: list[str], cap: float, mem_gib: float | None = MEM_CAP_GIB, stdin_text: str = "", alarm_is_cap: bool = False
) -> Capped:
    """Run ``cmd`` in its own session with a wall-clock ``cap`` (s) and an address-space limit.

    Output goes through temp files (no pipe deadlocks); the process group is killed at the cap.
    ``alarm_is_cap``: the child arms its own SIGALRM at the cap (dying of it means "cap"); the
    parent then waits 60 s longer before killing it.
    """
    mem = int(mem_gib * 2**30) if mem_gib else None
    with (
        tempfile.TemporaryFile("w+") as fin,
        tempfile.TemporaryFile("w+") as fout,
        tempfile.TemporaryFile("w+") as ferr,
    ):
        fin.write(stdin_text)
        fin.seek(0)
        done: dict = {}
        t0 = time.perf_counter()
        proc = subprocess.Popen(
            cmd, stdin=fin, stdout=fout, stderr=ferr, text=True, start_new_session=True, preexec_fn=_limit_as(mem)
        )

        def reap() -> None:
            _, status, ru = os.wait4(proc.pid, 0)
            done.update(t=time.perf_counter(), status=status, ru=ru)

        waiter = threading.Thread(target=reap, daemon=True)
        waiter.start()
        waiter.join(cap + 60 if alarm_is_cap else cap)
        killed = waiter.is_alive()
        if killed:
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            waiter.join()
        rc = os.waitstatus_to_exitcode(done["status"])
        proc.returncode = rc
        fout.seek(0)
        ferr.seek(0)
        out, err = fout.read(), ferr.read()
    seconds = done["t"] - t0
    if killed or (alarm_is_cap and rc == -signal.SIGALRM):
        status = "cap"
    elif rc == 0:
        status = "ok"
    elif any(m in out or m in err for m in _OOM_MARKERS) or rc in (-signal.SIGSEGV, -signal.SIGABRT, -signal.SIGBUS):
        status = "oom"  # under RLIMIT_AS a failed allocation surfaces as one of these
    else:
        status = "error"
    return Capped(status, seconds, done["ru"].ru_maxrss / 1024, out, err, rc)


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
) -> Row:
    """One table row: itl timings on ``workloads.make(...)``; ProbLog both ways on base + first utterance."""
    from itl.benchmarking import workloads
    from itl.reasoning import Theory

    w = workloads.make(n_objects, n_constraints, n_predicates, seed=seed)
    t0 = time.perf_counter()
    th = Theory.from_problog(w.program)
    for f in w.base:
        th = th.conjoin(f)
    compile_s = time.perf_counter() - t0
    updates, hyps, first_marg = [], [], None
    for u in w.utterances:
        t = time.perf_counter()
        hyp = th.conjoin(u)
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


def _pl_cell(status: str, s: float | None, cap: float) -> str:
    if status == "ok" and s is not None:
        return f"{s:.2f}"
    return {"cap": f">{cap:g}", "oom": "OOM", "error": "err"}.get(status, "-")


def _speedup_cell(x: float | None, lower: bool) -> str:
    if x is None:
        return "-"
    return f"{'>' if lower else ''}{x:.0f}x" if x >= 10 else f"{'>' if lower else ''}{x:.1f}x"


def format_table(rows: list[Row], cap: float, header: bool = True) -> str:
    """Fixed-width table (< 120 columns); PL = ProbLog (gc: sdd_auto_gc=True, default: the problog command)."""
    fmt = "{:>3} {:>4} {:>4} {:>8} {:>8} {:>8} {:>7} {:>6} {:>8} {:>6} {:>9} {:>6} {:>8} {:>8}"
    lines = []
    if header:
        lines.append(
            fmt.format(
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
        lines.append(fmt.format("", "", "", "ms", "ms", "ms", "ms", "", "", "", "", "", "vs best", ""))
    for r in rows:
        mb_gc = "-" if r.problog_gc_mb is None else f"{r.problog_gc_mb:.0f}"
        mb_d = "-" if r.problog_default_mb is None else f"{r.problog_default_mb:.0f}"
        df = "-" if r.max_abs_diff is None else f"{r.max_abs_diff:.0e}"
        lines.append(
            fmt.format(
                r.objects,
                r.predicates,
                r.constraints,
                f"{r.itl_compile_ms:.1f}",
                f"{r.itl_update_ms:.2f}",
                f"{r.itl_reweight_ms:.2f}",
                f"{r.itl_mpe_ms:.1f}",
                r.circuit_size,
                _pl_cell(r.problog_gc_status, r.problog_gc_s, cap),
                mb_gc,
                _pl_cell(r.problog_default_status, r.problog_default_s, cap),
                mb_d,
                _speedup_cell(r.speedup, r.speedup_lower_bound),
                df,
            )
        )
    return "\n".join(lines)


def to_json(rows: list) -> str:
    return json.dumps([asdict(r) for r in rows], indent=2)


# --- itl bench infer: whole processes -------------------------------------------------------------


def _script(name: str, fallback: list[str]) -> list[str]:
    exe = Path(sys.executable).with_name(name)
    return [str(exe)] if exe.exists() else fallback


def problog_cmd() -> list[str]:
    return _script("problog", [sys.executable, "-c", "import sys; from problog.tasks import main; sys.exit(main())"])


def itl_cmd() -> list[str]:
    return _script("itl", [sys.executable, "-c", "import sys; from itl.cli import main; sys.exit(main())"])


def parse_marginals(text: str) -> dict[str, float]:
    """``atom:<TAB>prob`` lines (``problog`` / ``itl infer`` text output) as a dict."""
    out = {}
    for line in text.splitlines():
        if not line.strip():
            continue
        atom, _, p = line.rpartition(":")
        out[atom.strip()] = float(p)
    return out


def compare_outputs(a: str, b: str, tol: float = 1e-9) -> tuple[str, float | None]:
    """("bytes", 0) if identical; ("tol", d) if the same atoms with max |diff| d <= tol; else ("no", d or None)."""
    if a == b:
        return "bytes", 0.0
    try:
        pa, pb = parse_marginals(a), parse_marginals(b)
    except ValueError:
        return "no", None
    if not pa or set(pa) != set(pb):
        return "no", None
    d = max(abs(pa[k] - pb[k]) for k in pa)
    return ("tol" if d <= tol else "no"), d


@dataclass
class InferRow:
    file: str
    problog_s: float
    problog_mb: float
    problog_status: str
    itl_s: float
    itl_mb: float
    itl_status: str
    ratio: float | None  # problog_s / itl_s (a lower bound when problog did not finish)
    ratio_lower_bound: bool
    identical: str  # bytes / tol / no / -
    max_abs_diff: float | None


def infer_files(seeds: list[int], directory: str | Path) -> list[tuple[str, Path]]:
    """Write the 8×6×3 file of each seed and belief_8x13x4.pl into ``directory``."""
    from itl.benchmarking import workloads

    out = []
    for s in seeds:
        p = Path(directory) / f"belief_8x6x3_seed{s}.pl"
        p.write_text(workloads.belief_program_text(8, 3, 6, seed=s), encoding="utf-8")
        out.append((f"8x6x3 seed {s}", p))
    p = Path(directory) / "belief_8x13x4.pl"
    p.write_text(workloads.program_file_text("belief_8x13x4.pl"), encoding="utf-8")
    out.append(("belief_8x13x4.pl", p))
    return out


def infer_row(label: str, path: Path, cap: float, mem_gib: float | None = MEM_CAP_GIB) -> InferRow:
    """``problog FILE`` then ``itl infer FILE``, each a capped subprocess; outputs compared."""
    pl = run_capped([*problog_cmd(), str(path)], cap, mem_gib)
    it = run_capped([*itl_cmd(), "infer", str(path)], cap, mem_gib)
    ident, diff = compare_outputs(pl.stdout, it.stdout) if pl.status == it.status == "ok" else ("-", None)
    ratio = pl.seconds / it.seconds if it.status == "ok" and pl.status in ("ok", "cap", "oom") else None
    return InferRow(
        label,
        pl.seconds,
        pl.peak_mb,
        pl.status,
        it.seconds,
        it.peak_mb,
        it.status,
        ratio,
        pl.status != "ok",
        ident,
        diff,
    )


def bench_infer(
    seeds: list[int], cap: float = 60.0, mem_gib: float | None = MEM_CAP_GIB, progress=None
) -> list[InferRow]:
    """Rows for every seed's 8×6×3 file and belief_8x13x4.pl (one untimed warm-up of each command first)."""
    rows = []
    with tempfile.TemporaryDirectory(prefix="itl-bench-infer-") as d:
        files = infer_files(seeds, d)
        warm = Path(d) / "warm.pl"
        warm.write_text("0.5::a.\nquery(a).\n", encoding="utf-8")
        run_capped([*problog_cmd(), str(warm)], cap, mem_gib)
        run_capped([*itl_cmd(), "infer", str(warm)], cap, mem_gib)
        for label, path in files:
            rows.append(infer_row(label, path, cap, mem_gib))
            if progress:
                progress(rows[-1])
    return rows


def _time_cell(status: str, s: float, cap: float) -> str:
    return {"ok": f"{s:.2f}", "cap": f">{cap:g}", "oom": "OOM"}.get(status, "err")


def format_infer_table(rows: list[InferRow], cap: float, header: bool = True) -> str:
    fmt = "{:<18} {:>10} {:>10} {:>8} {:>8} {:>8} {:>10}"
    lines = [fmt.format("file", "problog s", "problog MB", "itl s", "itl MB", "ratio", "identical")] if header else []
    for r in rows:
        ratio = _speedup_cell(r.ratio, r.ratio_lower_bound)
        ident = r.identical if r.identical != "tol" else f"{r.max_abs_diff:.0e}"
        lines.append(
            fmt.format(
                r.file,
                _time_cell(r.problog_status, r.problog_s, cap),
                f"{r.problog_mb:.0f}",
                _time_cell(r.itl_status, r.itl_s, cap),
                f"{r.itl_mb:.0f}",
                ratio,
                ident,
            )
        )
    return "\n".join(lines)


def infer_summary(rows: list[InferRow], slow_s: float = 5.0) -> dict:
    """Median ratio over all rows, and the ratios on files where problog took ≥ ``slow_s`` seconds."""
    ratios = [r.ratio for r in rows if r.ratio is not None]
    slow = [r for r in rows if r.ratio is not None and (r.problog_s >= slow_s or r.problog_status != "ok")]
    return {
        "median_ratio": statistics.median(ratios) if ratios else None,
        "ratio_is_lower_bound": any(r.ratio_lower_bound for r in rows),
        "slow_threshold_s": slow_s,
        "slow_files": {r.file: r.ratio for r in slow},
        "slow_median_ratio": statistics.median([r.ratio for r in slow]) if slow else None,
        "all_identical": all(r.identical in ("bytes", "tol") for r in rows),
    }


def format_infer_summary(s: dict) -> str:
    lb = ">=" if s["ratio_is_lower_bound"] else ""
    slow = ", ".join(f"{k}: {v:.0f}x" for k, v in s["slow_files"].items()) or "none"
    med = "-" if s["median_ratio"] is None else f"{lb}{s['median_ratio']:.1f}x"
    smed = "" if s["slow_median_ratio"] is None else f" (median {s['slow_median_ratio']:.0f}x)"
    return (
        f"median ratio {med}; files where problog took >= {s['slow_threshold_s']:g} s: {slow}{smed}; "
        f"outputs identical: {'yes' if s['all_identical'] else 'NO'}"
    )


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
