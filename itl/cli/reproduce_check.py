"""``itl reproduce check RUN [--against REFERENCE]``: a results folder judged against another under the
reproducibility contract (docs/method.md, "Reproducibility"); the reference defaults to the matching folder
of the published results (docs/results).

Exit status: 0 equivalent, 1 not equivalent, 2 bad input (one line on stderr)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from itl.errors import ItlError


def published_results() -> Path | None:
    """docs/results of the checkout itl runs from (None for an installed copy without it)."""
    folder = Path(__file__).resolve().parents[2] / "docs" / "results"
    return folder if folder.is_dir() else None


def matching_reference(run: Path, published: Path) -> Path:
    """The folder of ``published`` that ``run`` reproduces: the whole of it when ``run`` holds its chapters,
    else the folder whose path ends in the most of the same folder names as ``run``'s."""
    chapters = {p.name for p in published.iterdir() if p.is_dir()}
    if chapters and any((run / name).is_dir() for name in chapters):
        return published
    tail = run.resolve().parts
    best: list[Path] = []
    best_length = 0
    for folder in (p for p in published.rglob("*") if p.is_dir() and p.name != "runs"):
        length = _common_tail(folder.relative_to(published).parts, tail)
        if length > best_length:
            best, best_length = [folder], length
        elif length and length == best_length:
            best.append(folder)
    if not best:
        raise ItlError(f"no folder of {published} matches {run.name!r}: name the reference with --against")
    if len(best) > 1:
        names = ", ".join(str(p.relative_to(published)) for p in best[:4])
        raise ItlError(f"{run.name!r} matches several folders of {published} ({names}): name one with --against")
    return best[0]


def _common_tail(a: tuple[str, ...], b: tuple[str, ...]) -> int:
    n = 0
    while n < min(len(a), len(b)) and a[-1 - n] == b[-1 - n]:
        n += 1
    return n


def _folder(text: str, what: str) -> Path:
    path = Path(text)
    if not path.exists():
        raise ItlError(f"{what} {text}: no such folder")
    if not path.is_dir():
        raise ItlError(f"{what} {text}: not a folder (give a results folder)")
    return path


def check(args: argparse.Namespace) -> int:
    from itl.experiments.report.equivalence import compare_folders
    from itl.ties import ATOL, RTOL

    try:
        if not args.folder:
            raise ItlError("check needs the results folder to judge: itl reproduce check RUN [--against REFERENCE]")
        run = _folder(args.folder, "run")
        if args.against:
            reference = _folder(args.against, "reference")
        else:
            published = published_results()
            if published is None:
                raise ItlError("no published results next to this copy of itl: name the reference with --against")
            reference = matching_reference(run, published)
        if reference.resolve() == run.resolve():
            raise ItlError(f"run and reference are the same folder ({run})")
    except ItlError as exc:
        print(f"itl reproduce: error: {exc}", file=sys.stderr)
        return 2
    comparison = compare_folders(run, reference)
    print(f"checking {run} against {reference} (floats within relative {RTOL:g}, absolute {ATOL:g})")
    for line in comparison.lines():
        print(line)
    return 0 if comparison.ok else 1
