"""The notebooks' stored outputs: executing a notebook headless, what is kept of its outputs, and the
figures' plotted data by which a fresh execution is compared with what is stored.

The committed notebooks carry their outputs, so that their figures show on the repository's web page.
``python notebooks/make_notebooks.py --execute`` regenerates them; tests/test_notebooks.py executes every
notebook once and checks that the stored outputs are current: the cells are the generator's and each
figure plots the same numbers (within rel 1e-9, abs 1e-12) as the fresh execution, whatever the bytes of
its PNG (fonts, library versions and the CPU's last bits move pixels, not data).

A figure's data is stored in its output's metadata under :data:`KEY`: for a picture the library saved
(``itl.figure_data.save_figure`` writes the data into the PNG) it is read from the PNG; for a figure
drawn inline the kernel records it as the figure is shown (:data:`KERNEL_SETUP`, run before the first
cell and not kept in the notebook).
"""

from __future__ import annotations

import base64
import io
import json
import math
import os
import re
import tempfile
from pathlib import Path
from typing import Any

import nbformat

KEY = "itl/plotted"
REL, ABS = 1e-9, 1e-12  # the tolerance of the project's float comparisons (docs/method.md, "Reproducibility")

# run in the kernel before the first cell: the inline backend's figures carry their plotted data (and the
# points of their scatters, which itl.figure_data's bands do not list) in the output's metadata
KERNEL_SETUP = '''
def _itl_record_figures():
    import matplotlib_inline.backend_inline as inline
    from itl.figure_data import figure_data

    fetch = inline._fetch_figure_metadata

    def with_data(fig):
        data = figure_data(fig)
        for ax, record in zip(fig.get_axes(), data["axes"]):
            record["points"] = [c.get_offsets().tolist() for c in ax.collections if hasattr(c, "get_offsets")]
        return {**(fetch(fig) or {}), "itl/plotted": data}

    inline._fetch_figure_metadata = with_data

_itl_record_figures()
del _itl_record_figures
'''

ADDRESS = re.compile(r" at 0x[0-9a-f]+>")  # an object's repr, e.g. a pandas Styler's plain-text form
TEMP = re.compile(re.escape(tempfile.gettempdir().rstrip(os.sep)) + r"/[^\s'\"<>)]+")


def execute(nb: nbformat.NotebookNode, workdir: Path, root: Path, timeout: int = 600) -> nbformat.NotebookNode:
    """Execute ``nb`` headless (in ``workdir``, importing the checkout at ``root``); errors are kept as outputs."""
    from nbclient import NotebookClient

    os.environ.setdefault("MUJOCO_GL", "egl")
    path = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (str(root), path) if p)
    setup = nbformat.v4.new_code_cell(KERNEL_SETUP)
    setup.id = "itl-setup"
    nb.cells.insert(0, setup)
    try:
        NotebookClient(nb, timeout=timeout, kernel_name="python3", allow_errors=True, record_timing=False,
                       resources={"metadata": {"path": str(workdir)}}).execute()
    finally:
        nb.cells.pop(0)
        if path is None:
            os.environ.pop("PYTHONPATH", None)
        else:
            os.environ["PYTHONPATH"] = path
    return clean(nb)


def clean(nb: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """Strip what changes from one execution to the next: execution counts, timings, the kernel's version,
    temporary paths; put each figure's plotted data in its output's metadata."""
    nb.metadata.pop("language_info", None)
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        cell.execution_count = None
        cell.metadata.pop("execution", None)
        for output in cell.outputs:
            if "execution_count" in output:
                output.execution_count = None
            if output.get("output_type") == "stream":
                output.text = TEMP.sub("<temporary folder>", output.text)
            data = output.get("data", {})
            for kind in ("text/plain", "text/html"):
                if kind in data:
                    data[kind] = ADDRESS.sub(">", TEMP.sub("<temporary folder>", data[kind]))
            if "image/png" in data:
                metadata = output.setdefault("metadata", {})
                plotted = metadata.get(KEY, png_data(data["image/png"]))
                if plotted is not None:  # one line of JSON: the notebook's diff shows one changed line per figure
                    metadata[KEY] = plotted if isinstance(plotted, str) else json.dumps(plotted, separators=(",", ":"),
                                                                                       ensure_ascii=False)
    return nb


def png_data(encoded: str) -> dict[str, Any] | None:
    """The plotted data ``itl.figure_data.save_figure`` wrote into a PNG (base64 as in a notebook)."""
    from PIL import Image

    with Image.open(io.BytesIO(base64.b64decode(encoded))) as image:
        raw = (getattr(image, "text", {}) or {}).get("itl:plotted")
    return None if raw is None else json.loads(raw)


def figures(nb: nbformat.NotebookNode) -> list[tuple[str, Any]]:
    """(cell id, plotted data or None) of every image output, in order."""
    found = [(cell.get("id", str(i)), output.get("metadata", {}).get(KEY))
             for i, cell in enumerate(nb.cells) if cell.cell_type == "code"
             for output in cell.get("outputs", []) if "image/png" in output.get("data", {})]
    return [(cell, json.loads(data) if isinstance(data, str) else data) for cell, data in found]


def differences(stored: Any, fresh: Any, where: str = "") -> list[str]:
    """Where two plotted-data records differ: numbers beyond rel 1e-9 / abs 1e-12, any other value at all."""
    if isinstance(stored, dict) and isinstance(fresh, dict):
        if set(stored) != set(fresh):
            return [f"{where}: keys {sorted(set(stored) ^ set(fresh))} in one only"]
        return [d for k in stored for d in differences(stored[k], fresh[k], f"{where}.{k}")]
    if isinstance(stored, list) and isinstance(fresh, list):
        if len(stored) != len(fresh):
            return [f"{where}: {len(stored)} items stored, {len(fresh)} now"]
        return [d for i, (a, b) in enumerate(zip(stored, fresh, strict=True)) for d in differences(a, b, f"{where}[{i}]")]
    numbers = (int, float)
    if isinstance(stored, numbers) and isinstance(fresh, numbers) and not isinstance(stored, bool):
        same = math.isclose(stored, fresh, rel_tol=REL, abs_tol=ABS) or (math.isnan(stored) and math.isnan(fresh))
        return [] if same else [f"{where}: {stored!r} stored, {fresh!r} now"]
    return [] if stored == fresh else [f"{where}: {stored!r} stored, {fresh!r} now"]


def stale_figures(stored: nbformat.NotebookNode, fresh: nbformat.NotebookNode) -> list[str]:
    """Why the stored figures are not those of a fresh execution (empty: they are current)."""
    old, new = figures(stored), figures(fresh)
    if len(old) != len(new):
        return [f"{len(old)} figures stored, {len(new)} now: regenerate with python notebooks/make_notebooks.py --execute"]
    found = []
    for (cell, a), (_, b) in zip(old, new, strict=True):
        if b is None:
            found.append(f"cell {cell}: a figure without plotted data (save it with itl.figure_data.save_figure)")
        elif a is None:
            found.append(f"cell {cell}: the stored figure has no plotted data")
        else:
            found += [f"cell {cell}{d}" for d in differences(a, b)]
    return found


def same_cells(a: nbformat.NotebookNode, b: nbformat.NotebookNode) -> bool:
    return [(c.cell_type, c.get("id"), c.source) for c in a.cells] == [(c.cell_type, c.get("id"), c.source) for c in b.cells]


def keep_outputs(new: nbformat.NotebookNode, old_path: Path) -> nbformat.NotebookNode:
    """``new`` with the stored outputs of ``old_path``'s cells whose id and code are unchanged."""
    if not old_path.is_file():
        return new
    old = {c.get("id"): c for c in nbformat.read(old_path, as_version=4).cells if c.cell_type == "code"}
    for cell in new.cells:
        kept = old.get(cell.get("id"))
        if cell.cell_type == "code" and kept is not None and kept.source == cell.source:
            cell.outputs = kept.outputs
    return new
