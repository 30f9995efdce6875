"""Experiment output files, written atomically: a reader never sees half a CSV (see :mod:`itl.files`)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pandas as pd

from itl.files import atomic_write_text

__all__ = ["atomic_write_csv", "atomic_write_json", "atomic_write_text"]


def atomic_write_csv(path: str | Path, frame: pd.DataFrame) -> Path:
    return atomic_write_text(path, frame.to_csv(index=False, lineterminator="\n"))


def atomic_write_json(path: str | Path, data: Any) -> Path:
    return atomic_write_text(path, json.dumps(data, indent=2, sort_keys=True) + "\n")
