"""Which runs of an experiment folder are finished, so that a resume redoes everything else.

A run counts as finished only if both its files are whole: the CSV parses, has the result columns and
one row per agent × task of this run, and the trace is non-empty UTF-8 text ending in a newline (as
written).  A damaged ``config.json`` leaves nothing trustworthy: it is rewritten from the current
settings and every run is redone.  Different settings in a readable ``config.json`` are still refused.

Each finished run also leaves ``run_NNN.sha256`` (``sha256sum`` format) over its files; a run whose
file no longer matches (a value edited by hand, a disk fault) is redone, with a warning naming the
file, rather than merged into ``results.csv``.  A run without that file (a folder written before it
existed, or a stop between the CSV and its checksum) is judged by the checks above alone.
"""

from __future__ import annotations

import hashlib
import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import pandas as pd

from itl.errors import ItlError


def check_config(out: Path, config: object, write_json) -> bool:
    """Compare ``out/config.json`` with ``config``; write it if absent or damaged.

    Returns whether the folder's finished runs can be trusted (False after a damaged config).
    """
    path = out / "config.json"
    if not path.exists():
        write_json(path, config.to_dict())
        return True
    try:  # through the dataclass, so that settings added since keep their defaults
        old = type(config).from_dict(json.loads(path.read_text(encoding="utf-8"))).to_dict()
    except (OSError, ValueError, TypeError, KeyError, AttributeError, ItlError) as exc:
        why = f"missing setting {exc}" if isinstance(exc, KeyError) else str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        print(f"itl experiment: warning: {path} is damaged ({why}); rewriting it and redoing every run",
              file=sys.stderr)
        write_json(path, config.to_dict())
        return False
    new = config.to_dict()
    if old != new:
        changed = sorted(k for k in set(old) | set(new) if old.get(k) != new.get(k))
        raise ItlError(f"{out} holds an experiment with other settings ({', '.join(changed)}); "
                       "use a new --out to start afresh")
    return True


def run_finished(csv: Path, txt: Path, run: int, rows: int, columns: list[str]) -> bool:
    """Whether run ``run``'s files are whole (see the module docstring)."""
    if not csv.is_file() or not txt.is_file():
        return False
    try:
        frame = pd.read_csv(csv, keep_default_na=False)
        trace = txt.read_bytes().decode("utf-8")
    except (OSError, ValueError, pd.errors.ParserError, pd.errors.EmptyDataError):
        return False
    if not set(columns) <= set(frame.columns) or len(frame) != rows:
        return False
    if not (frame["run"].astype(str) == str(run)).all():
        return False
    return bool(trace.strip()) and trace.endswith("\n")


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def write_checksums(files: Sequence[Path], dest: Path, write_text: Callable[[Path, str], object]) -> None:
    """Record the SHA-256 of each of ``files`` (same folder as ``dest``) in ``dest``, one ``HEX  NAME`` line each."""
    write_text(dest, "".join(f"{_digest(f)}  {f.name}\n" for f in files))


def changed_file(dest: Path) -> Path | None:
    """The first file listed in checksum file ``dest`` whose bytes differ (or ``dest`` itself if it is
    unreadable); None when every file matches or there is no checksum file."""
    if not dest.is_file():
        return None
    try:
        lines = dest.read_bytes().decode("utf-8").splitlines()
    except (OSError, UnicodeDecodeError):
        return dest
    for line in lines:
        digest, sep, name = line.partition("  ")
        path = dest.parent / name
        if not sep or "/" in name or not path.is_file() or _digest(path) != digest:
            return path if sep else dest
    return None if lines else dest
