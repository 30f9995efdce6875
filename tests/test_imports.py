"""The module import graph of itl, itl_sims and itl_kb is acyclic, and itl_sims never imports itl.

Rule: every ``import`` / ``from ... import`` in a module counts, at top level or inside a function
(a function-local import only postpones a cycle, it does not remove it), except under
``if TYPE_CHECKING:``.  ``from a.b import c`` is an edge to ``a.b.c`` when that is a module, else
to ``a.b``.  Implicit imports of parent packages are not edges (every submodule would otherwise
"cycle" through its package's ``__init__``).
"""

from __future__ import annotations

import ast
from graphlib import CycleError, TopologicalSorter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = {"itl": "itl", "sims": "itl_sims", "kb": "itl_kb"}  # folder -> import name


def module_files() -> dict[str, Path]:
    out = {}
    for folder, pkg in PACKAGES.items():
        for path in (ROOT / folder).rglob("*.py"):
            parts = (pkg, *path.relative_to(ROOT / folder).with_suffix("").parts)
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            out[name] = path
    return out


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    skip: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            for sub in node.body:
                skip.update(id(n) for n in ast.walk(sub))
    return skip


def imports_of(name: str, path: Path, modules: set[str]) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    skip = _type_checking_nodes(tree)
    is_pkg = path.name == "__init__.py"
    out: set[str] = set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative import
                anchor = name.split(".") if is_pkg else name.split(".")[:-1]
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join(anchor + ([base] if base else []))
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names]
        else:
            continue
        for t in targets:
            while t and t not in modules:  # "import a.b.c" of a non-module attribute: its module
                t = t.rpartition(".")[0]
            if t and t != name:
                out.add(t)
    return out


def graph() -> dict[str, set[str]]:
    files = module_files()
    names = set(files)
    return {name: imports_of(name, path, names) for name, path in files.items()}


def test_every_package_is_seen() -> None:
    g = graph()
    assert {"itl.logic.formula", "itl.belief.state", "itl_sims.env", "itl_kb"} <= set(g)


def test_import_graph_is_acyclic() -> None:
    try:
        tuple(TopologicalSorter(graph()).static_order())
    except CycleError as exc:
        raise AssertionError(f"import cycle: {' -> '.join(exc.args[1])}") from None


# the floors of itl, bottom up: a module may import its own floor and those below, never one above, at top level,
# inside a function or under TYPE_CHECKING (only the command line imports lazily, and it is the top floor)
FLOORS: tuple[tuple[str, ...], ...] = (
    ("errors", "inputs", "files", "ties", "progress", "figure_text", "figure_data", "number_text"),
    ("logic",), ("language", "reasoning"), ("analysis", "grounding"), ("belief",), ("dialogue",),
    ("interaction",), ("chat", "experiments.report"), ("experiments.protocols",),
    ("experiments.run",), ("experiments.thesis", "benchmarking"), ("cli", "__main__", "itl"),
)  # the benchmarks measure the protocols (chapter-4 beliefs), so they sit beside the thesis's chapters


def floor_of(module: str) -> int | None:
    parts = module.split(".")
    if parts[0] != "itl":
        return None
    name = "itl" if len(parts) == 1 else ".".join(parts[1:3]) if parts[1] == "experiments" else parts[1]
    for i, floor in enumerate(FLOORS):
        if name in floor or name == "experiments":
            return i if name != "experiments" else next(j for j, f in enumerate(FLOORS) if "experiments.thesis" in f)
    raise AssertionError(f"{module} is on no floor of FLOORS")


def all_imports() -> dict[str, set[str]]:
    """The graph with the imports under TYPE_CHECKING too (an annotation that climbs a floor is an arrow)."""
    files = module_files()
    names = set(files)
    out = {}
    for name, path in files.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        deps: set[str] = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module and not node.level:
                for a in node.names:
                    t = f"{node.module}.{a.name}" if f"{node.module}.{a.name}" in names else node.module
                    deps.add(t)
            elif isinstance(node, ast.Import):
                deps.update(a.name for a in node.names)
        out[name] = {d for d in deps if d != name}
    return out


def test_no_import_climbs_a_floor() -> None:
    climbs = sorted(f"{m} -> {d}" for m, deps in all_imports().items() if m.startswith("itl")
                    for d in deps if d.startswith("itl.") and floor_of(d) is not None and floor_of(d) > floor_of(m))
    assert climbs == []


def test_the_floor_test_sees_a_climbing_import() -> None:
    assert floor_of("itl.dialogue.policy") < floor_of("itl.interaction.agent") < floor_of("itl.chat.session")
    assert floor_of("itl.experiments.report.plots") < floor_of("itl.experiments.protocols.dialogue")


def test_sims_imports_nothing_from_itl() -> None:
    offenders = {m: sorted(t for t in deps if t.split(".")[0] == "itl")
                 for m, deps in graph().items() if m.split(".")[0] == "itl_sims"}
    assert {m: d for m, d in offenders.items() if d} == {}


def test_the_cycle_detector_detects_cycles() -> None:
    """The test above would notice a cycle: a known one, built by hand, is reported."""
    try:
        tuple(TopologicalSorter({"a": {"b"}, "b": {"a"}}).static_order())
    except CycleError:
        return
    raise AssertionError("graphlib did not report a cycle")


def test_sims_relation_names_agree_with_itl() -> None:
    """itl_sims may not import itl, so it keeps its geometry keyed by name; the names must be itl's."""
    from itl_sims.relations import DIRECTIONS

    from itl.language.vocabulary import RELATION_PHRASES
    from itl.logic.model import SPATIAL_RELATIONS

    assert DIRECTIONS == SPATIAL_RELATIONS == tuple(RELATION_PHRASES)
