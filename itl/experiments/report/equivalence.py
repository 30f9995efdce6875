"""Results judged under the reproducibility contract (docs/method.md, "Reproducibility").

Bytes of floats are not portable: BLAS kernels, torch's vectorised loops, libm and compiler contractions
round differently from one CPU to another.  Two results are *equivalent* when everything but the floats is
identical (every decision, answer, referent, question, move, text line, count and integer) and every float
agrees to the tie rule's tolerance (:data:`itl.ties.RTOL` relative, :data:`itl.ties.ATOL` absolute near 0).

The comparison works on text, so it treats every file alike: the numbers of a CSV cell, a trace line or a
table are tokenised, the text around them must be identical, an integer must be identical, and a float must
agree within the tolerance.  A picture is compared through the data it plots (embedded in the PNG by
:func:`itl.figure_data.save_figure`), or pixel for pixel when either lacks that data.
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

from itl.ties import ATOL, RTOL

IDENTICAL, EQUIVALENT, DIFFERS, MISSING = "identical", "equivalent", "differs", "missing"
# files that record the machine's clock, a run's own log or the checksums of other files' bytes, not a result
NOT_RESULTS = ("timing.json",)
NOT_RESULT_SUFFIXES = (".log", ".sha256")

# a number as the project prints it: an optional sign, digits with an optional fraction, or a fraction alone,
# an optional exponent; or inf/nan.  A sign belongs to the number only where no word character precedes it
# ("o1-o2" keeps its hyphen as text; both sides' text must be identical anyway).
_NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?!\w)|(?<!\w)[-+]?(?:inf|nan)(?!\w)",
                     re.IGNORECASE)


@dataclass(frozen=True)
class Difference:
    """Where two texts first part: ``where`` (a line, or a CSV row and column) and both values."""

    where: str
    reference: str
    run: str

    def text(self) -> str:
        return f"{self.where}: {self.reference!r} (reference) vs {self.run!r} (run)"


@dataclass
class Verdict:
    """One file (or folder) of a comparison: its status and what supports it."""

    path: str
    status: str
    max_relative: float = 0.0  # the largest relative difference among the floats that agree (relative_difference)
    difference: Difference | None = None
    note: str = ""

    @property
    def ok(self) -> bool:
        return self.status in (IDENTICAL, EQUIVALENT)

    def line(self) -> str:
        if self.status == IDENTICAL:
            detail = ""
        elif self.status == EQUIVALENT:
            detail = f"max relative difference {self.max_relative:.2g}"
        elif self.difference is not None:
            detail = self.difference.text()
        else:
            detail = ""
        parts = [p for p in (detail, self.note) if p]
        return f"{self.status:<10} {self.path}" + (f" ({'; '.join(parts)})" if parts else "")


@dataclass
class _Tally:
    """The running result of comparing many numbers: the largest relative difference, the first mismatch."""

    max_relative: float = 0.0
    difference: Difference | None = None
    floats_differ: bool = False

    def verdict(self, path: str, note: str = "") -> Verdict:
        if self.difference is not None:
            return Verdict(path, DIFFERS, difference=self.difference, note=note)
        return Verdict(path, EQUIVALENT if self.floats_differ else IDENTICAL, self.max_relative, note=note)


def floats_agree(a: float, b: float) -> bool:
    """The contract's float equality: the tie rule's tolerance (NaN agrees with NaN, inf only with itself)."""
    if a == b or (math.isnan(a) and math.isnan(b)):
        return True
    if math.isinf(a) or math.isinf(b) or math.isnan(a) or math.isnan(b):
        return False
    return abs(a - b) <= max(RTOL * max(abs(a), abs(b)), ATOL)


def relative_difference(a: float, b: float) -> float:
    """|a − b| relative to the larger magnitude, or to ATOL / RTOL where both are smaller (there the absolute
    floor applies): two floats agree iff this is at most RTOL."""
    return abs(a - b) / max(abs(a), abs(b), ATOL / RTOL)


def _is_integer(token: str) -> bool:
    return token.lstrip("+-").isdigit()


def _tokens(text: str) -> tuple[list[str], list[str]]:
    """(the text between numbers, the numbers) of ``text``."""
    return _NUMBER.split(text), _NUMBER.findall(text)


def _compare_tokens(reference: str, run: str, where: str, tally: _Tally) -> bool:
    """Compare two texts with their numbers tokenised; record the first mismatch in ``tally``."""
    if reference == run:
        return True
    ref_text, ref_numbers = _tokens(reference)
    run_text, run_numbers = _tokens(run)
    if ref_text != run_text or len(ref_numbers) != len(run_numbers):
        tally.difference = tally.difference or Difference(where, reference, run)
        return False
    for a, b in zip(ref_numbers, run_numbers, strict=True):
        if a == b:
            continue
        if _is_integer(a) and _is_integer(b):  # counts, ids and integers are identical or they differ
            if int(a) != int(b):
                tally.difference = tally.difference or Difference(where, a, b)
                return False
            continue
        x, y = float(a), float(b)
        if not floats_agree(x, y):
            tally.difference = tally.difference or Difference(where, a, b)
            return False
        tally.floats_differ = True
        if x != y and math.isfinite(x):
            tally.max_relative = max(tally.max_relative, relative_difference(x, y))
    return True


def compare_texts(path: str, reference: str, run: str) -> Verdict:
    """Two text files (traces, tables, transcripts) line by line, numbers tokenised."""
    if reference == run:
        return Verdict(path, IDENTICAL)
    tally = _Tally()
    ref_lines, run_lines = reference.splitlines(), run.splitlines()
    for i, (a, b) in enumerate(zip(ref_lines, run_lines, strict=False), start=1):
        if not _compare_tokens(a, b, f"line {i}", tally):
            return tally.verdict(path)
    if len(ref_lines) != len(run_lines):
        n = min(len(ref_lines), len(run_lines)) + 1
        longer = ref_lines if len(ref_lines) > len(run_lines) else run_lines
        extra = longer[n - 1]
        tally.difference = Difference(f"line {n}", extra if longer is ref_lines else "(end of file)",
                                      extra if longer is run_lines else "(end of file)")
    elif reference.endswith("\n") != run.endswith("\n"):
        tally.difference = Difference("end of file", repr(reference[-1:]), repr(run[-1:]))
    return tally.verdict(path)


def compare_csv(path: str, reference: str, run: str) -> Verdict:
    """Two CSV tables cell by cell: the header and every text identical, numbers within the tolerance."""
    if reference == run:
        return Verdict(path, IDENTICAL)
    ref_rows, run_rows = list(csv.reader(io.StringIO(reference))), list(csv.reader(io.StringIO(run)))
    tally = _Tally()
    if not ref_rows or not run_rows or ref_rows[0] != run_rows[0]:
        tally.difference = Difference("header", ",".join(ref_rows[0]) if ref_rows else "(empty)",
                                      ",".join(run_rows[0]) if run_rows else "(empty)")
        return tally.verdict(path)
    header = ref_rows[0]
    for i, (a, b) in enumerate(zip(ref_rows[1:], run_rows[1:], strict=False), start=1):
        if len(a) != len(b):
            tally.difference = Difference(f"row {i}", ",".join(a), ",".join(b))
            return tally.verdict(path)
        for j, (x, y) in enumerate(zip(a, b, strict=True)):
            column = header[j] if j < len(header) else str(j)
            if not _compare_tokens(x, y, f"row {i}, column {column}", tally):
                return tally.verdict(path)
    if len(ref_rows) != len(run_rows):
        tally.difference = Difference("rows", f"{len(ref_rows) - 1} rows", f"{len(run_rows) - 1} rows")
    return tally.verdict(path)


def _compare_values(a: object, b: object, where: str, tally: _Tally) -> bool:
    """Two parsed JSON values: structure and text identical, numbers within the tolerance."""
    if isinstance(a, bool) or isinstance(b, bool) or a is None or b is None or isinstance(a, str):
        if a != b or type(a) is not type(b):
            tally.difference = tally.difference or Difference(where or "value", json.dumps(a), json.dumps(b))
            return False
        return True
    if isinstance(a, int | float) and isinstance(b, int | float):
        return _compare_tokens(repr(a), repr(b), where or "value", tally)
    if isinstance(a, dict) and isinstance(b, dict):
        if list(a) != list(b):
            tally.difference = tally.difference or Difference(f"{where or 'keys'}", ", ".join(map(str, a)),
                                                              ", ".join(map(str, b)))
            return False
        return all(_compare_values(a[k], b[k], f"{where}.{k}" if where else str(k), tally) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            tally.difference = tally.difference or Difference(where or "list", f"{len(a)} items", f"{len(b)} items")
            return False
        return all(_compare_values(x, y, f"{where}[{i}]", tally) for i, (x, y) in enumerate(zip(a, b, strict=True)))
    tally.difference = tally.difference or Difference(where or "value", json.dumps(a), json.dumps(b))
    return False


def compare_json(path: str, reference: str, run: str) -> Verdict:
    if reference == run:
        return Verdict(path, IDENTICAL)
    tally = _Tally()
    _compare_values(json.loads(reference), json.loads(run), "", tally)
    return tally.verdict(path)


def compare_config(path: str, reference: str, run: str) -> Verdict:
    """Two runs' config.json: the settings (readings) must be the same; one line names the first that is not."""
    verdict = compare_json(path, reference, run)
    if not verdict.ok:
        verdict.note = "the runs were made under different settings"
    return verdict


def compare_pictures(path: str, reference: Path, run: Path) -> Verdict:
    """Two PNG pictures through the data they plot; pixel for pixel where either lacks it."""
    from itl.figure_data import plotted_data

    a, b = reference.read_bytes(), run.read_bytes()
    if a == b:
        return Verdict(path, IDENTICAL)
    ref_data, run_data = plotted_data(reference), plotted_data(run)
    if ref_data is not None and run_data is not None:
        tally = _Tally()
        _compare_values(ref_data, run_data, "", tally)
        return tally.verdict(path, note="through the data it plots")
    import numpy as np
    from PIL import Image

    with Image.open(reference) as x, Image.open(run) as y:
        pa, pb = np.asarray(x.convert("RGBA")), np.asarray(y.convert("RGBA"))
    if pa.shape != pb.shape:
        return Verdict(path, DIFFERS, difference=Difference("size", f"{pa.shape[1]}x{pa.shape[0]} px",
                                                            f"{pb.shape[1]}x{pb.shape[0]} px"))
    changed = int((pa != pb).any(axis=2).sum())
    if changed:
        return Verdict(path, DIFFERS, difference=Difference("pixels", "", f"{changed} of {pa.shape[0] * pa.shape[1]}"
                                                            " pixels differ"), note="no plotted data to compare")
    return Verdict(path, IDENTICAL, note="pixel for pixel; no plotted data embedded")


def compare_files(path: str, reference: Path, run: Path) -> Verdict:
    """One file of each folder, by its kind."""
    suffix = reference.suffix.lower()
    if suffix == ".png":
        return compare_pictures(path, reference, run)
    try:
        a, b = reference.read_text(), run.read_text()
    except UnicodeDecodeError:
        same = reference.read_bytes() == run.read_bytes()
        return Verdict(path, IDENTICAL if same else DIFFERS,
                       difference=None if same else Difference("bytes", "", "binary files differ"))
    return compare_text_files(path, a, b)


def compare_text_files(path: str, reference: str, run: str) -> Verdict:
    """Two text files' contents, by the kind the name ``path`` says: CSV, JSON (config.json: the settings),
    or lines of text."""
    name = Path(path).name
    if name == "config.json":
        return compare_config(path, reference, run)
    if name.endswith(".csv"):
        return compare_csv(path, reference, run)
    if name.endswith(".json"):
        try:
            return compare_json(path, reference, run)
        except json.JSONDecodeError:
            return compare_texts(path, reference, run)
    return compare_texts(path, reference, run)


@dataclass
class Comparison:
    """A whole comparison: one verdict per file or missing folder, and the files only the run has."""

    verdicts: list[Verdict] = field(default_factory=list)
    only_in_run: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return all(v.ok for v in self.verdicts)

    def lines(self) -> Iterator[str]:
        yield from (v.line() for v in self.verdicts)
        if self.only_in_run:
            yield f"{'note':<10} {len(self.only_in_run)} files only in the run (not in the reference): " \
                  + ", ".join(self.only_in_run[:3]) + (", …" if len(self.only_in_run) > 3 else "")
        counts = {s: sum(v.status == s for v in self.verdicts) for s in (IDENTICAL, EQUIVALENT, DIFFERS, MISSING)}
        yield (f"{len(self.verdicts)} compared: {counts[IDENTICAL]} identical, {counts[EQUIVALENT]} equivalent, "
               f"{counts[DIFFERS]} differing, {counts[MISSING]} missing — "
               + ("equivalent under the contract" if self.ok else "NOT equivalent under the contract"))


def _result_files(folder: Path) -> list[Path]:
    return sorted(p for p in folder.rglob("*") if p.is_file() and p.name not in NOT_RESULTS
                  and not p.name.startswith(".") and p.suffix not in NOT_RESULT_SUFFIXES)


def compare_folders(run: Path, reference: Path) -> Comparison:
    """Every result file of ``reference`` against the same file of ``run``.  A folder the run lacks is one
    line; a folder whose config.json differs is one line (its other files are not compared)."""
    result = Comparison()
    ref_files = _result_files(reference)
    skipped: list[Path] = []  # folders already reported whole
    for ref in ref_files:
        rel = ref.relative_to(reference)
        if any(folder in ref.parents for folder in skipped):
            continue
        other = run / rel
        if not other.exists():
            folder = _missing_folder(run, rel)
            if folder is not None:
                skipped.append(reference / folder)
                result.verdicts.append(Verdict(f"{folder.as_posix()}/", MISSING, note="folder not in the run"))
            else:
                result.verdicts.append(Verdict(rel.as_posix(), MISSING, note="not in the run"))
            continue
        verdict = compare_files(rel.as_posix(), ref, other)
        result.verdicts.append(verdict)
        if ref.name == "config.json" and not verdict.ok:
            skipped.append(ref.parent)
    published = {p.relative_to(reference) for p in ref_files}
    result.only_in_run = [p.relative_to(run).as_posix() for p in _result_files(run)
                          if p.relative_to(run) not in published]
    return result


def _missing_folder(run: Path, rel: Path) -> Path | None:
    """The outermost folder of ``rel`` that the run does not have (None: only the file is missing)."""
    for depth in range(1, len(rel.parts)):
        folder = Path(*rel.parts[:depth])
        if not (run / folder).is_dir():
            return folder
    return None
