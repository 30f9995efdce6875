"""Wall and CPU time per result folder, from each folder's ``timing.json`` (written by the runner when it
computed runs; a folder whose runs were all resumed keeps the figures of the invocation that computed them)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from itl.errors import ItlError

COLUMNS = ("folder", "runs_done", "workers", "wall_s", "cpu_s")


def timings(root: str | Path) -> pd.DataFrame:
    """One row per folder under ``root`` holding a ``timing.json`` (folder relative to root, in path order);
    ``cpu_s`` is empty for a folder computed before the CPU time was recorded."""
    root = Path(root)
    if not root.is_dir():
        raise ItlError(f"{root}: {'not a folder' if root.exists() else 'no such folder'}")
    rows = []
    for path in sorted(root.rglob("timing.json")):
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
            wall = float(data["seconds"])
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise ItlError(f"{path}: not a timing file ({type(exc).__name__}: {exc})") from None
        cpu = data.get("cpu_seconds")
        rows.append({"folder": path.parent.relative_to(root).as_posix() or ".", "runs_done": data.get("runs_done"),
                     "workers": data.get("workers"), "wall_s": round(wall, 1),
                     "cpu_s": None if cpu is None else round(float(cpu), 1)})
    if not rows:
        raise ItlError(f"{root}: no timing.json under it (run a chapter command with --out {root} first)")
    return pd.DataFrame(rows, columns=list(COLUMNS))


def timings_markdown(table: pd.DataFrame) -> str:
    """The table as Markdown rows, with a total line (the folders run one after another)."""
    from itl.experiments.report.clock import duration

    lines = ["| folder | runs | wall | CPU |", "|---|---|---|---|"]
    for r in table.itertuples(index=False):
        cpu = "-" if pd.isna(r.cpu_s) else duration(r.cpu_s)
        lines.append(f"| `{r.folder}` | {r.runs_done} | {duration(r.wall_s)} | {cpu} |")
    total_cpu = "-" if table["cpu_s"].isna().any() else duration(table["cpu_s"].sum())
    lines.append(f"| all {len(table)} folders | | {duration(table['wall_s'].sum())} | {total_cpu} |")
    return "\n".join(lines) + "\n"
