"""``itl bench infer --peers problog,aspmc``: every file answered by itl and each peer, timed two ways, compared.

For each file (:mod:`.peer_workloads`) and each engine (:mod:`.peers`): the whole process (``itl infer FILE``,
``problog FILE``, ``aspmc -m problog -c FILE``) and the engine's pipeline inside its own process (imports
excluded), each in a capped subprocess, the median of ``repeats`` runs (a run over the cap stops the repeats and
makes the time a lower bound).  Ratios are peer seconds / itl seconds of the same run.  A peer agrees when it
answers the same queries as itl and every marginal is within the precision it prints of itl's (ProbLog's
command: 8 significant digits; floats: 1e-8 absolute).
"""

from __future__ import annotations

import math
import statistics
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from itl.benchmarking import peers as P
from itl.benchmarking.sandbox import MEM_CAP_GIB

REPEATS = 3
FLOAT_TOL = 1e-8
LOWER_BOUND = ("cap", "oom")  # a run that did not finish within its seconds: a lower bound on the engine's time


@dataclass
class Timing:
    """One engine × one mode (whole process / in process) on one file."""

    status: str = "-"  # ok / cap / oom / error / absent / unsupported
    seconds: float | None = None  # median of the finished runs; the cap (or time to failure) otherwise
    runs: list[float] = field(default_factory=list)
    peak_mb: float | None = None  # largest peak RSS over the runs (whole process: the engine's own children too)
    note: str = ""  # why absent / unsupported / error

    @property
    def lower_bound(self) -> bool:
        return self.status in LOWER_BOUND


@dataclass
class EngineResult:
    engine: str
    whole: Timing
    in_process: Timing
    ratio: float | None = None  # whole seconds / itl's whole seconds
    in_ratio: float | None = None  # in-process seconds / itl's in-process seconds
    agree: str = "-"  # yes / NO / - (no answer to compare)
    max_abs_diff: float | None = None  # over every answer compared (the whole process's as printed)
    in_process_max_abs_diff: float | None = None  # over the in-process answer (full floats) alone
    detail: str = ""  # what disagreed


@dataclass
class PeerRow:
    file: str
    queries: int
    itl: EngineResult
    peers: dict[str, EngineResult]


def _time_runs(run: Callable[[], tuple[str, float, float, dict | None, str]], repeats: int, cap: float
               ) -> tuple[Timing, list[dict]]:
    """``run()`` -> (status, seconds, peak MB, marginals, note) up to ``repeats`` times (stops at a failure)."""
    t = Timing()
    answers: list[dict] = []
    peaks: list[float] = []
    for _ in range(repeats):
        status, seconds, mb, marg, note = run()
        peaks.append(mb)
        if status != "ok":
            t.status, t.note = status, note
            t.seconds = cap if status == "cap" else seconds
            break
        t.runs.append(seconds)
        if marg is not None:
            answers.append(marg)
    else:
        t.status, t.seconds = "ok", statistics.median(t.runs)
    t.peak_mb = max(peaks) if peaks else None
    return t, answers


def _note(stderr: str) -> str:
    lines = [ln for ln in stderr.strip().splitlines() if ln.strip()]
    return lines[-1][:200] if lines else ""


def _measure(name: str, path: Path, prepared: str, cap: float, mem_gib: float | None, repeats: int
             ) -> tuple[Timing, Timing, list[dict], list[dict]]:
    """(whole, in-process) timings and the answers of each (whole-process answers as printed)."""
    eng = P.engine(name)

    def whole():
        run, marg = P.run_whole(name, path, prepared, cap, mem_gib)
        return run.status, run.seconds, run.peak_mb, marg, "" if run.status == "ok" else _note(run.stderr)

    def inner():
        run, secs, marg = P.run_in_process(name, prepared, cap, mem_gib)
        return (run.status, secs if secs is not None else run.seconds, run.peak_mb, marg,
                "" if run.status == "ok" else _note(run.stderr))

    results = []
    for in_process, fn in ((False, whole), (True, inner)):
        why = eng.absent(in_process)
        if why:
            results.append((Timing("absent", note=why), []))
        else:
            results.append(_time_runs(fn, repeats, cap))
    (w, wa), (i, ia) = results
    return w, i, wa, ia


def printed_tolerance(v: float) -> float:
    """Half a unit in the 8th significant digit of ``v``: how far a value printed with ``%.8g`` may lie."""
    if v == 0 or not math.isfinite(v):
        return 0.0
    return 0.5 * 10 ** (math.floor(math.log10(abs(v))) - 7)


def compare(reference: dict[str, float], answers: list[tuple[dict[str, float], bool]], ref_printed: bool = False
            ) -> tuple[str, float | None, str]:
    """("yes" / "NO" / "-", max |diff|, what disagreed) of ``answers`` [(marginals, printed with 8 digits?)]
    against ``reference`` (itl's; ``ref_printed``: as ``itl infer`` printed them)."""
    if not answers or not reference:
        return "-", None, ""
    worst, bad = 0.0, ""
    for marg, printed in answers:
        if set(marg) != set(reference):
            missing, extra = sorted(set(reference) - set(marg)), sorted(set(marg) - set(reference))
            return "NO", None, f"queries differ: missing {missing[:3]}, extra {extra[:3]}"
        for atom, ref in reference.items():
            d = abs(marg[atom] - ref)
            tol = (printed_tolerance(marg[atom]) if printed else FLOAT_TOL) + 1e-15
            if ref_printed:
                tol += printed_tolerance(ref)
            worst = max(worst, d)
            if not d <= tol and not bad:
                bad = f"{atom}: {marg[atom]!r} vs itl {ref!r}"
    return ("NO" if bad else "yes"), worst, bad


def _ratio(peer: Timing, itl: Timing) -> float | None:
    if itl.status != "ok" or not itl.seconds or peer.seconds is None:
        return None
    return peer.seconds / itl.seconds if peer.status == "ok" or peer.lower_bound else None


def bench_file(label: str, path: Path, peer_names: list[str], cap: float = 60.0,
               mem_gib: float | None = MEM_CAP_GIB, repeats: int = REPEATS) -> PeerRow:
    """One row: itl and every peer on ``path`` (each peer's input written beside it)."""
    text = path.read_text(encoding="utf-8")
    iw, ii, iwa, iia = _measure("itl", path, text, cap, mem_gib, repeats)
    itl = EngineResult("itl", iw, ii)
    if iia:
        reference, ref_printed = iia[0], False
    else:
        reference, ref_printed = (iwa[0] if iwa else {}), True
    out: dict[str, EngineResult] = {}
    for name in peer_names:
        eng = P.engine(name)
        try:
            prepared = eng.prepare(text)
        except P.PeerInputError as exc:
            out[name] = EngineResult(name, Timing("unsupported", note=str(exc)), Timing("unsupported", note=str(exc)))
            continue
        ppath = path if prepared == text else path.with_name(f"{path.stem}.{name}{path.suffix}")
        if ppath != path:
            ppath.write_text(prepared, encoding="utf-8")
        w, i, wa, ia = _measure(name, ppath, prepared, cap, mem_gib, repeats)
        printed_whole = name == "problog"  # the problog command prints %.8g; aspmc's log full floats
        agree, diff, detail = compare(reference, [*((m, printed_whole) for m in wa[:1]), *((m, False) for m in ia[:1])],
                                      ref_printed)
        in_diff = compare(reference, [(m, False) for m in ia[:1]], ref_printed)[1]
        out[name] = EngineResult(name, w, i, _ratio(w, iw), _ratio(i, ii), agree, diff, in_diff, detail)
    return PeerRow(label, len(reference), itl, out)


def _warm_up(peer_names: list[str], directory: Path, cap: float, mem_gib: float | None) -> None:
    """One untimed run of each command and each in-process pipeline (disk caches, compiled bytecode)."""
    warm = directory / "warm.pl"
    text = "0.5::a.\n0.5::b :- a.\nevidence(b, false).\nquery(a).\n"
    warm.write_text(text, encoding="utf-8")
    for name in ["itl", *peer_names]:
        eng = P.engine(name)
        try:
            prepared = eng.prepare(text)
        except P.PeerInputError:
            continue
        ppath = directory / f"warm.{name}.pl"
        ppath.write_text(prepared, encoding="utf-8")
        if not eng.absent(False):
            P.run_whole(name, ppath, prepared, cap, mem_gib)
        if not eng.absent(True):
            P.run_in_process(name, prepared, cap, mem_gib)


def bench_peers(peer_names: list[str], cap: float = 60.0, mem_gib: float | None = MEM_CAP_GIB,
                progress: Callable[[PeerRow], None] | None = None, repeats: int = REPEATS,
                extra_files: Callable[[Path], list[tuple[str, Path]]] | None = None,
                sizes: tuple[int, ...] | None = None, seed: int = 0) -> list[PeerRow]:
    """Rows for the chapter-4 beliefs (``sizes`` objects × 13 symbols) and the classic programs, then
    ``extra_files(directory)`` if given; ``progress(row)`` after each row."""
    from itl.benchmarking import peer_workloads as W

    rows: list[PeerRow] = []
    with tempfile.TemporaryDirectory(prefix="itl-bench-peers-") as d:
        directory = Path(d)
        files = W.write_files(directory, W.BELIEF_SIZES if sizes is None else sizes, seed)
        if extra_files:
            files += extra_files(directory)
        _warm_up(peer_names, directory, cap, mem_gib)
        for label, path in files:
            rows.append(bench_file(label, path, peer_names, cap, mem_gib, repeats))
            if progress:
                progress(rows[-1])
    return rows


# ---- text ----------------------------------------------------------------------------------------------

def time_text(t: Timing, cap: float) -> str:
    if t.status == "ok" and t.seconds is not None:
        return f"{t.seconds:.3f}" if t.seconds < 0.1 else f"{t.seconds:.2f}"
    return {"cap": f">{cap:g}", "oom": "OOM", "error": "err", "absent": "absent", "unsupported": "unsup"}.get(
        t.status, "-")


def ratio_text(x: float | None, lower: bool) -> str:
    if x is None:
        return "-"
    s = f"{x:.0f}x" if x >= 10 else f"{x:.2g}x"
    return (">" if lower else "") + s


_ITL, _PEER = " | {:>6} {:>6}", " | {:>6} {:>6} {:>6} {:>6} {:>5} {:>6}"


def format_peer_table(rows: list[PeerRow], peer_names: list[str], cap: float, header: bool = True,
                      file_width: int = 10) -> str:
    """Fixed-width rows (``file_width``: of the file column; 10 keeps two peers within 120 columns)."""
    lead = "{:<" + str(file_width) + "} {:>5}"
    lines = []
    if header:
        lines.append(" " * (file_width + 6) + f" | {'itl s':^13}"
                     + "".join(f" | {name + ' s, ratio to itl, agreement':^40}" for name in peer_names))
        lines.append(lead.format("file", "atoms") + _ITL.format("whole", "in")
                     + "".join(_PEER.format("whole", "in", "ratio", "in", "agree", "max|d|") for _ in peer_names))
    for r in rows:
        line = lead.format(r.file, r.queries) + _ITL.format(time_text(r.itl.whole, cap),
                                                             time_text(r.itl.in_process, cap))
        for name in peer_names:
            e = r.peers[name]
            if e.whole.status == e.in_process.status == "absent":
                line += _PEER.format(*["absent"] * 4, "absnt", "absent")
                continue
            diff = "-" if e.max_abs_diff is None else f"{e.max_abs_diff:.0e}"
            line += _PEER.format(time_text(e.whole, cap), time_text(e.in_process, cap),
                                 ratio_text(e.ratio, e.whole.lower_bound),
                                 ratio_text(e.in_ratio, e.in_process.lower_bound), e.agree, diff)
        lines.append(line)
    return "\n".join(lines)


def peer_summary(rows: list[PeerRow], peer_names: list[str]) -> dict:
    """Per peer: median ratios (whole, in process), whether any is a lower bound, whether every file agreed."""
    out: dict = {}
    for name in peer_names:
        es = [r.peers[name] for r in rows]
        whole = [e.ratio for e in es if e.ratio is not None]
        inner = [e.in_ratio for e in es if e.in_ratio is not None]
        out[name] = {
            "median_ratio": statistics.median(whole) if whole else None,
            "median_in_ratio": statistics.median(inner) if inner else None,
            "ratio_is_lower_bound": any(e.whole.lower_bound or e.in_process.lower_bound for e in es),
            "absent": all(e.whole.status == e.in_process.status == "absent" for e in es) and bool(es),
            "all_agree": bool(es) and all(e.agree == "yes" for e in es),
            "disagreements": {r.file: r.peers[name].detail for r in rows if r.peers[name].agree == "NO"},
        }
    return out


def format_peer_summary(s: dict) -> str:
    parts = []
    for name, v in s.items():
        if v["absent"]:
            parts.append(f"{name}: absent")
            continue
        lb = v["ratio_is_lower_bound"]
        med, imed = ratio_text(v["median_ratio"], lb), ratio_text(v["median_in_ratio"], lb)
        parts.append(f"{name}: median ratio {med} whole, {imed} in process; agrees with itl on every file: "
                     f"{'yes' if v['all_agree'] else 'NO'}")
    return "\n".join(parts)


FOOTNOTE = (
    "(whole: wall time of `itl infer FILE` / `problog FILE` / `aspmc -m problog -c FILE`; in: the engine's own\n"
    " pipeline inside its process, imports excluded; each the median of {repeats} capped runs; ratio = peer s / itl s"
    " of this run;\n '>': a lower bound (over the cap or out of memory); agree: same queries, every marginal within "
    "the precision\n the engine prints (problog: 8 significant digits; floats: 1e-8); absent: the engine is not "
    "installed)"
)
