"""No test or notebook compares a computed float with ``==``: on another CPU the last bits differ
(docs/method.md, "Reproducibility"), so such a test passes on one machine and fails on the next.

The guard reads every test module and every notebook's code cells and refuses an ``==`` / ``!=`` one of whose
sides is a float literal, a float reduction (``max``, ``sum``, ``mean``, ``exp``, ...), a float attribute of
the library (``.q``, ``.probability``, ``.entropy``, ...) or the bytes of a file.  Such a comparison is either
moved to the tolerance (``pytest.approx(rel=1e-9, abs=1e-12)``, ``itl.ties.tie``) or to exact fractions, or,
where the value is exact in every IEEE arithmetic (a configured value read back, the 0 of a contradiction, a
ratio of small integers, a reward), marked on its line with ``# exact: <why>`` so that a reader sees why.
"""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MARK = re.compile(r"#\s*exact:\s*\S")
REDUCTIONS = {"max", "min", "sum", "mean", "median", "fsum", "exp", "log", "log1p", "sqrt", "prod", "std", "var",
              "amax", "amin", "nanmax", "nanmin", "dot", "norm"}
FLOAT_ATTRIBUTES = {"q", "probability", "conditional", "entropy", "info_gain", "expected_reward", "p_value",
                    "log_z", "marginal", "weight", "cost"}


def _is_float_literal(node: ast.AST) -> bool:
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.UAdd):
        node = node.operand
    return isinstance(node, ast.Constant) and isinstance(node.value, float) and node.value not in (
        float("inf"), float("-inf"))


def _call_name(node: ast.AST) -> str:
    func = node.func if isinstance(node, ast.Call) else None
    if isinstance(func, ast.Name):
        return func.id
    if isinstance(func, ast.Attribute):
        return func.attr
    return ""


def _floaty(node: ast.AST) -> str:
    """Why ``node`` (one side of a comparison) is a computed float, or ""."""
    if _is_float_literal(node):
        return "a float literal"
    if isinstance(node, ast.Call):
        name = _call_name(node)
        if name in REDUCTIONS:
            return f"a float {name}()"
        if name == "read_bytes":
            return "the bytes of a file"
    if isinstance(node, ast.Attribute) and node.attr in FLOAT_ATTRIBUTES:
        return f"the float .{node.attr}"
    if isinstance(node, ast.List | ast.Tuple | ast.Set) and any(_is_float_literal(e) for e in node.elts):
        return "floats in a literal"
    if isinstance(node, ast.Dict) and any(v is not None and _is_float_literal(v) for v in node.values):
        return "floats in a literal"
    return ""


def _exempt(compare: ast.Compare) -> bool:
    """Compared within a tolerance (``approx``) or as exact fractions."""
    return any(_call_name(n) in ("approx", "Fraction") for n in ast.walk(compare))


def float_equalities(source: str) -> list[tuple[int, str]]:
    """(line, why) of each unmarked ``==``/``!=`` on a computed float in ``source``."""
    lines = source.splitlines()
    found = []
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.Compare) or not any(isinstance(op, ast.Eq | ast.NotEq) for op in node.ops):
            continue
        if _exempt(node):
            continue
        why = next((w for w in map(_floaty, [node.left, *node.comparators]) if w), "")
        if not why:
            continue
        span = lines[node.lineno - 1:(node.end_lineno or node.lineno)]
        if any(MARK.search(line) for line in span):
            continue
        found.append((node.lineno, why))
    return found


def _sources() -> list[tuple[str, str]]:
    out = [(str(p.relative_to(ROOT)), p.read_text()) for p in sorted((ROOT / "tests").glob("*.py"))]
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        cells = json.loads(nb.read_text())["cells"]
        for i, cell in enumerate(cells):
            if cell["cell_type"] == "code":
                text = "".join(cell["source"])
                # IPython's magics and shell escapes are not Python
                text = "\n".join("" if line.lstrip().startswith(("%", "!")) else line for line in text.splitlines())
                out.append((f"{nb.relative_to(ROOT)} cell {i}", text))
    return out


def test_the_guard_finds_float_equalities_and_honours_the_mark() -> None:
    source = "\n".join([
        "assert b.query('red(o1)') == 0.4",  # a literal
        "assert d.chosen.q == table['Q'].max()",  # an argmax
        "assert x.probability != y",  # a library float
        "assert out.read_bytes() == ref.read_bytes()",  # bytes of floats
        "assert b.query('red(o1)') == 0.0  # exact: a contradiction's WMC is 0",
        "assert b.query('red(o1)') == pytest.approx(0.4, rel=1e-9)",
        "assert Fraction(p) == Fraction(2, 5)",
        "assert len(rows) == 3 and name == 'red'",
        "assert (a ==\n        1.5)",
        "assert b.labels() == {'red(o1)': 0.5}",
    ])
    found = float_equalities(source)
    assert [line for line, _ in found] == [1, 2, 3, 4, 9, 11]
    assert [why for _, why in found][:4] == ["a float literal", "the float .q", "the float .probability",
                                             "the bytes of a file"]


def test_no_unmarked_equality_on_a_computed_float() -> None:
    sources = _sources()
    assert len(sources) > 100  # the test modules and the notebooks' cells were read
    found = [f"{where}:{line}: == on {why}" for where, source in sources for line, why in float_equalities(source)]
    assert not found, ("compare within the tolerance, as fractions, or mark the line '# exact: <why>': "
                       + "; ".join(found))
