"""``itl bench infer``: whole processes, ``problog FILE`` vs ``itl infer FILE``, outputs compared."""

from __future__ import annotations

import statistics
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from itl.benchmarking.sandbox import MEM_CAP_GIB, run_capped
from itl.benchmarking.tables import speedup_cell, time_cell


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


#: fact counts of the large fact files of ``itl bench infer`` (``--facts``): loading must be linear in them
FACT_COUNTS = (10_000, 40_000)


def facts_program_text(n: int) -> str:
    """A ProbLog file of ``n`` probabilistic facts ``0.k::f(cI).``, a rule, evidence on one fact and queries
    on three: the time is loading (parsing, grounding), which must grow linearly with ``n``."""
    lines = [f"0.{i * 7 % 9 + 1}::f(c{i})." for i in range(n)]
    lines += ["g(X) :- f(X).", "evidence(f(c2)).", "query(f(c0)).", "query(g(c1)).", f"query(f(c{n - 1}))."]
    return "\n".join(lines) + "\n"


def fact_files(counts: list[int], directory: str | Path) -> list[tuple[str, Path]]:
    """Write a :func:`facts_program_text` file per count into ``directory``."""
    out = []
    for n in counts:
        p = Path(directory) / f"facts_{n}.pl"
        p.write_text(facts_program_text(n), encoding="utf-8")
        out.append((f"{n} facts", p))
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
    seeds: list[int], cap: float = 60.0, mem_gib: float | None = MEM_CAP_GIB, progress=None,
    facts: list[int] | tuple[int, ...] = FACT_COUNTS,
) -> list[InferRow]:
    """Rows for every seed's 8×6×3 file, belief_8x13x4.pl and a file of each count of ``facts`` (one untimed
    warm-up of each command first)."""
    rows = []
    with tempfile.TemporaryDirectory(prefix="itl-bench-infer-") as d:
        files = infer_files(seeds, d) + fact_files(list(facts), d)
        warm = Path(d) / "warm.pl"
        warm.write_text("0.5::a.\nquery(a).\n", encoding="utf-8")
        run_capped([*problog_cmd(), str(warm)], cap, mem_gib)
        run_capped([*itl_cmd(), "infer", str(warm)], cap, mem_gib)
        for label, path in files:
            rows.append(infer_row(label, path, cap, mem_gib))
            if progress:
                progress(rows[-1])
    return rows


def format_infer_table(rows: list[InferRow], cap: float, header: bool = True) -> str:
    fmt = "{:<18} {:>10} {:>10} {:>8} {:>8} {:>8} {:>10}"
    lines = [fmt.format("file", "problog s", "problog MB", "itl s", "itl MB", "ratio", "identical")] if header else []
    for r in rows:
        ratio = speedup_cell(r.ratio, r.ratio_lower_bound)
        ident = r.identical if r.identical != "tol" else f"{r.max_abs_diff:.0e}"
        lines.append(
            fmt.format(
                r.file,
                time_cell(r.problog_status, r.problog_s, cap),
                f"{r.problog_mb:.0f}",
                time_cell(r.itl_status, r.itl_s, cap),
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
