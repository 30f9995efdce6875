"""Execute the notebooks (their cells assert the numbers they show)."""

from __future__ import annotations

from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"


# figures each notebook must show as image outputs (inline backend; works headless)
FIGURES = {"01_exploring_inferences.ipynb": 2, "02_writing_rules.ipynb": 0, "03_reference_resolution.ipynb": 1,
           "04_dialogue_strategies.ipynb": 2, "05_rearrangement.ipynb": 2}


@pytest.mark.slow
@pytest.mark.parametrize("name", list(FIGURES))
def test_notebook_executes(name: str, tmp_path) -> None:
    nb = nbformat.read(NOTEBOOKS / name, as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert outputs and not [o for o in outputs if o.get("output_type") == "error"]
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) >= FIGURES[name], f"{name}: {len(images)} figures shown, expected {FIGURES[name]}"
    source = "\n".join(c.source for c in nb.cells)
    assert "DESIGN" not in source and 'matplotlib.use("Agg")' not in source
