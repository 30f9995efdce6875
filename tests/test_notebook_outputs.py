"""The committed notebooks carry their outputs (figures visible on the repository's web page), stripped of what
changes between runs, each figure with its plotted data; the data comparison that tests/test_notebooks.py runs
against a fresh execution; and what the outputs show (whole formulas, pictures, readable tables)."""

from __future__ import annotations

import base64
import copy
import importlib.util
import json
import re
import tomllib
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"


def module(name: str):  # noqa: ANN201 - a script of notebooks/ (not a package)
    spec = importlib.util.spec_from_file_location(name, NOTEBOOKS / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


outputs = module("stored_outputs")


def generated() -> list[str]:
    """Every notebook the generator writes."""
    return sorted(re.findall(r'"(\d\d_\w+\.ipynb)"', (NOTEBOOKS / "make_notebooks.py").read_text()))


def stored(name: str) -> nbformat.NotebookNode:
    return nbformat.read(NOTEBOOKS / name, as_version=4)


def shows_something(source: str) -> bool:
    """A cell that prints, displays, shows a figure, or ends in an expression (its value is shown)."""
    import ast

    tree = ast.parse("\n".join(ln for ln in source.splitlines() if not ln.startswith("%")))
    calls = {n.func.id if isinstance(n.func, ast.Name) else getattr(n.func, "attr", "")
             for n in ast.walk(tree) if isinstance(n, ast.Call)}
    last = tree.body[-1] if tree.body else None
    return bool(calls & {"print", "display", "show"}) or isinstance(last, ast.Expr)


def html_of(nb: nbformat.NotebookNode, needle: str) -> list[str]:
    """The HTML outputs of the code cells whose source contains ``needle``."""
    return [o["data"]["text/html"] for c in nb.cells if c.cell_type == "code" and needle in c.source
            for o in c.outputs if "text/html" in o.get("data", {})]


# ---- the comparison and the cleaning ---------------------------------------------------------------------------

def test_differences_compare_numbers_within_the_tolerance_and_everything_else_exactly() -> None:
    a = {"axes": [{"lines": [{"x": [1.0, 2.0], "y": [0.1, 0.30000000000000004]}], "title": "cR"}]}
    near = {"axes": [{"lines": [{"x": [1.0, 2.0], "y": [0.1 * (1 + 1e-12), 0.3]}], "title": "cR"}]}
    assert outputs.differences(a, near) == []
    far = {"axes": [{"lines": [{"x": [1.0, 2.0], "y": [0.1 * (1 + 1e-6), 0.3]}], "title": "cR"}]}
    assert outputs.differences(a, far) == [".axes[0].lines[0].y[0]: 0.1 stored, 0.1000001 now"]
    retitled = {"axes": [{"lines": a["axes"][0]["lines"], "title": "mF1"}]}
    assert len(outputs.differences(a, retitled)) == 1
    shorter = {"axes": [{"lines": [{"x": [1.0], "y": [0.1]}], "title": "cR"}]}
    assert len(outputs.differences(a, shorter)) == 2
    assert outputs.differences({"n": 0.0}, {"n": 1e-13}) == []  # within abs 1e-12


def test_clean_strips_what_changes_and_reads_a_figures_data_from_its_png(tmp_path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from itl.figure_data import save_figure

    fig, ax = plt.subplots()
    ax.plot([1, 2, 3], [0.5, 0.25, 0.125], label="π_sem")
    png = save_figure(fig, tmp_path / "f.png", dpi=40)
    plt.close(fig)
    nb = nbformat.v4.new_notebook()
    cell = nbformat.v4.new_code_cell("x")
    cell.execution_count = 7
    cell.metadata["execution"] = {"iopub.execute_input": "2026-01-01T00:00:00Z"}
    cell.outputs = [nbformat.v4.new_output("stream", name="stdout", text=f"wrote {outputs.tempfile.gettempdir()}/itl-x1/a.csv"),
                    nbformat.v4.new_output("execute_result", execution_count=7,
                                           data={"text/plain": "<pandas.io.formats.style.Styler at 0x7f3a2b>"}),
                    nbformat.v4.new_output("display_data", data={"image/png": base64.b64encode(png.read_bytes()).decode()})]
    nb.cells = [cell]
    nb.metadata["language_info"] = {"version": "3.11.7"}
    outputs.clean(nb)
    assert cell.execution_count is None and "execution" not in cell.metadata and "language_info" not in nb.metadata
    assert cell.outputs[0].text == "wrote <temporary folder>"
    assert cell.outputs[1].data["text/plain"] == "<pandas.io.formats.style.Styler>" and cell.outputs[1].execution_count is None
    data = json.loads(cell.outputs[2].metadata[outputs.KEY])  # one line of JSON
    assert data["axes"][0]["lines"][0]["y"] == [0.5, 0.25, 0.125] and data["axes"][0]["lines"][0]["label"] == "π_sem"  # exact: the plotted literals, passed through
    assert outputs.stale_figures(nb, nb) == []
    moved = copy.deepcopy(nb)
    changed = json.loads(moved.cells[0].outputs[2].metadata[outputs.KEY])
    changed["axes"][0]["lines"][0]["y"][2] = 0.126
    moved.cells[0].outputs[2].metadata[outputs.KEY] = json.dumps(changed)
    assert outputs.stale_figures(nb, moved) == ["cell x.axes[0].lines[0].y[2]: 0.125 stored, 0.126 now".replace(
        "cell x", f"cell {nb.cells[0].id}")]


def test_keep_outputs_keeps_only_the_outputs_of_unchanged_cells(tmp_path) -> None:
    old = nbformat.v4.new_notebook()
    old.cells = [nbformat.v4.new_code_cell("a = 1"), nbformat.v4.new_code_cell("b = 2")]
    for i, c in enumerate(old.cells):
        c.id = f"cell-{i:02d}"
        c.outputs = [nbformat.v4.new_output("stream", name="stdout", text=str(i))]
    nbformat.write(old, tmp_path / "n.ipynb")
    new = nbformat.v4.new_notebook()
    new.cells = [nbformat.v4.new_code_cell("a = 1"), nbformat.v4.new_code_cell("b = 3")]
    for i, c in enumerate(new.cells):
        c.id = f"cell-{i:02d}"
    outputs.keep_outputs(new, tmp_path / "n.ipynb")
    assert [len(c.outputs) for c in new.cells] == [1, 0]


# ---- the committed notebooks --------------------------------------------------------------------------------

@pytest.mark.parametrize("name", generated())
def test_committed_notebook_has_its_outputs_clean(name: str) -> None:
    nb = stored(name)
    code = [c for c in nb.cells if c.cell_type == "code"]
    showing = [c for c in code if shows_something(c.source)]
    assert showing and all(c.outputs for c in showing), f"{name}: a cell that shows something has no stored output"
    assert all(c.execution_count is None for c in code) and "language_info" not in nb.metadata
    text = json.dumps([c.outputs for c in code])
    assert outputs.tempfile.gettempdir() + "/" not in text and not re.search(r" at 0x[0-9a-f]+>", text)
    figures = outputs.figures(nb)
    assert all(data is not None for _, data in figures), f"{name}: a figure without its plotted data"
    assert not any(o.get("output_type") == "error" for c in code for o in c.outputs)


def test_every_generated_notebook_is_committed() -> None:
    assert set(generated()) <= {p.name for p in NOTEBOOKS.glob("*.ipynb")}


def test_notebook_01_shows_whole_formulas_a_circuit_picture_and_colour_bars() -> None:
    from itl.analysis.reference import xi_sem
    from itl.experiments.thesis import worked_example as we
    from itl.language.parser import parse_refexpr

    nb = stored("01_exploring_inferences.ipynb")
    phi = str(xi_sem(parse_refexpr("the one red cube"), ["o2"], we.OBJECTS))
    (table,) = html_of(nb, "formulas = pd.DataFrame")
    assert phi in table and "…" not in table and "..." not in table  # the whole ξ_sem, its consequences included
    circuit = next(c for c in nb.cells if c.cell_type == "code" and "dot_figure" in c.source)
    assert any("image/png" in o.get("data", {}) for o in circuit.outputs)
    assert "digraph" not in json.dumps(circuit.outputs)  # a picture, not DOT text
    scatter = next(c for c in nb.cells if c.cell_type == "code" and "prototypes.of(p)" in c.source and "scatter" in c.source)
    (data,) = [json.loads(o.metadata[outputs.KEY]) for o in scatter.outputs if outputs.KEY in o.get("metadata", {})]
    panels = [a for a in data["axes"] if a["title"]]
    assert len(data["axes"]) == 2 * len(panels) == 6  # each panel with its colour bar
    assert all(a["legend"] == ["z⁺", "z⁻"] for a in panels)
    (explain,) = html_of(nb, 'b23.explain("blue(o1)")')
    assert "word-break: normal" in explain


def test_notebooks_03_to_05_tables_keep_numbers_whole_and_fit_the_page() -> None:
    nb3, nb5 = stored("03_reference_resolution.ipynb"), stored("05_rearrangement.ipynb")
    for table in html_of(nb3, "readable(") + html_of(stored("04_dialogue_strategies.ipynb"), "set_uuid"):
        cells = re.findall(r"<td[^>]*>([^<]*)</td>", table)
        assert cells and not any(re.fullmatch(r"-?[\d.]+e-\d+", c) for c in cells)  # e‑19: a non-breaking hyphen
    (readings,) = [t for t in html_of(nb3, "readings.csv") if "T_readings" in t]
    assert readings.count("<th") <= 9  # 8 columns, no index
    (table_6_4,) = html_of(nb5, "compact(fruit_table)")
    assert table_6_4.count("</tr>") <= 12  # metric × agent rows, not one per reading × agent × metric
    values = [float(v) for v in re.findall(r">(-?\d+\.\d+) ±", table_6_4)]
    f1 = re.search(r"mF1</th>(.*)", table_6_4, re.S).group(1)
    assert values and all(float(v) <= 1.0 for v in re.findall(r">(\d+\.\d+) ±", f1))  # mF1 on 0–1
    trace = next(c for c in nb5.cells if c.cell_type == "code" and "readable_trace" in c.source)
    printed = "".join(o.get("text", "") for o in trace.outputs)
    assert "[Q: " not in printed and max(map(len, printed.splitlines())) <= 100


# ---- how to run them: one documented way ------------------------------------------------------------------------

def test_one_documented_way_to_run_and_regenerate_the_notebooks() -> None:
    python_md, readme = (ROOT / "docs" / "python.md").read_text(), (ROOT / "README.md").read_text()
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    assert "pip install jupyterlab" not in python_md + readme
    assert 'pip install -e ".[notebooks]"' in python_md and 'pip install -e ".[notebooks]"' in readme
    assert "python notebooks/make_notebooks.py --execute" in python_md
    assert "make_notebooks.py\n--execute" in readme or "make_notebooks.py --execute" in readme
    needs = {"nbclient", "nbformat", "ipykernel"}  # what --execute imports (stored_outputs.py), in both extras
    for extra in ("dev", "notebooks"):
        names = {re.split(r"[<>=\[]", r)[0] for r in extras[extra]}
        assert needs <= names, extra
    if "nbconvert" in python_md + readme:  # a documented nbconvert command needs it in the dev extra too
        assert any(r.startswith("nbconvert") for r in extras["dev"])
