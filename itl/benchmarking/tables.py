"""Cells of the benchmark tables: times against a cap, speedups that may be lower bounds."""

from __future__ import annotations

import json
from dataclasses import asdict


def pl_cell(status: str, s: float | None, cap: float) -> str:
    if status == "ok" and s is not None:
        return f"{s:.2f}"
    return {"cap": f">{cap:g}", "oom": "OOM", "error": "err"}.get(status, "-")


def speedup_cell(x: float | None, lower: bool) -> str:
    if x is None:
        return "-"
    return f"{'>' if lower else ''}{x:.0f}x" if x >= 10 else f"{'>' if lower else ''}{x:.1f}x"


def time_cell(status: str, s: float, cap: float) -> str:
    return {"ok": f"{s:.2f}", "cap": f">{cap:g}", "oom": "OOM"}.get(status, "err")


def to_json(rows: list) -> str:
    """Rows (dataclasses) as an indented JSON list."""
    return json.dumps([asdict(r) for r in rows], indent=2)
