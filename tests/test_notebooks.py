"""Execute the notebooks (their cells assert the numbers they show); an error or a warning in any output fails."""

from __future__ import annotations

import copy
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"


# figures each notebook must show as image outputs (inline backend; works headless)
FIGURES = {"01_exploring_inferences.ipynb": 2, "02_writing_rules.ipynb": 0, "03_reference_resolution.ipynb": 1,
           "04_dialogue_strategies.ipynb": 2, "05_rearrangement.ipynb": 2,
           "06_scoreboard.ipynb": 1}


def outputs_module():  # noqa: ANN201 - notebooks/stored_outputs.py (notebooks/ is not a package)
    import importlib.util

    spec = importlib.util.spec_from_file_location("stored_outputs", NOTEBOOKS / "stored_outputs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def output_text(output: nbformat.NotebookNode) -> str:
    """The text an output shows: a stream's text, or a result's plain-text and HTML forms."""
    if output.get("output_type") == "stream":
        return output.get("text", "")
    data = output.get("data", {})
    return "\n".join(str(data.get(kind, "")) for kind in ("text/plain", "text/html"))


def noisy_outputs(nb: nbformat.NotebookNode) -> list[str]:
    """One line per output that a reader would take for trouble: an error, anything on stderr, a "Warning"."""
    found = []
    for i, cell in enumerate(nb.cells):
        for output in cell.get("outputs", []) if cell.cell_type == "code" else []:
            kind = output.get("output_type")
            if kind == "error":
                found.append(f"cell {i}: {output.get('ename')}: {output.get('evalue')}")
            elif kind == "stream" and output.get("name") == "stderr":
                found.append(f"cell {i}: stderr: {output.get('text', '')[:300]}")
            elif "Warning" in output_text(output):
                found.append(f"cell {i}: {output_text(output)[:300]}")
    return found


def test_noisy_outputs_finds_errors_stderr_and_warnings() -> None:
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("x")]
    nb.cells[0].outputs = [
        nbformat.v4.new_output("stream", name="stderr", text="progress 10%"),
        nbformat.v4.new_output("stream", name="stdout", text="/x.py:3: TqdmWarning: IProgress not found"),
        nbformat.v4.new_output("execute_result", data={"text/plain": "UserWarning: careful"}),
        nbformat.v4.new_output("error", ename="ValueError", evalue="bad", traceback=[]),
        nbformat.v4.new_output("stream", name="stdout", text="all fine"),
        nbformat.v4.new_output("display_data", data={"text/plain": "<Figure>", "image/png": "iVBOR"}),
    ]
    found = noisy_outputs(nb)
    assert len(found) == 4 and found[0].startswith("cell 0: stderr") and "ValueError: bad" in found[3]


@pytest.mark.slow
@pytest.mark.parametrize("name", list(FIGURES))
def test_notebook_executes(name: str, tmp_path, monkeypatch) -> None:
    # executed as `make_notebooks.py --execute` does (the kernel imports this checkout's itl, whatever an installed
    # copy points at); the one execution also checks that the stored outputs are current (stored_outputs.py)
    stored = nbformat.read(NOTEBOOKS / name, as_version=4)
    nb = copy.deepcopy(stored)
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs = []
    outputs_module().execute(nb, tmp_path, ROOT)
    stale = outputs_module().stale_figures(stored, nb)
    assert not stale, f"{name}: the stored outputs are not current (python notebooks/make_notebooks.py --execute):\n" \
        + "\n".join(stale[:20])
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert outputs
    noisy = noisy_outputs(nb)
    assert not noisy, f"{name}:\n" + "\n".join(noisy)
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) >= FIGURES[name], f"{name}: {len(images)} figures shown, expected {FIGURES[name]}"
    source = "\n".join(c.source for c in nb.cells)
    assert "DESIGN" not in source and 'matplotlib.use("Agg")' not in source


def test_notebooks_are_generated_from_make_notebooks(tmp_path, monkeypatch) -> None:
    """The committed notebooks are what make_notebooks.py writes (edit the script, not the .ipynb)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_notebooks", NOTEBOOKS / "make_notebooks.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setattr(module, "HERE", tmp_path)
    module.main()
    for name in FIGURES:  # the cells (code and text); their stored outputs are checked by test_notebook_executes
        fresh, committed = nbformat.read(tmp_path / name, as_version=4), nbformat.read(NOTEBOOKS / name, as_version=4)
        assert outputs_module().same_cells(fresh, committed), f"{name}: rerun make_notebooks.py"
