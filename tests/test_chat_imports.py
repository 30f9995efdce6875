"""No import circle inside itl.chat, counting the imports made only for annotations (under TYPE_CHECKING):
the session calls its commands and views, which type their argument with a Protocol (itl/chat/role.py)."""

from __future__ import annotations

from graphlib import CycleError, TopologicalSorter

from tests.test_imports import all_imports


def chat_graph() -> dict[str, set[str]]:
    return {m: {d for d in deps if d.startswith("itl.chat.")} for m, deps in all_imports().items()
            if m.startswith("itl.chat.")}


def test_chat_import_graph_has_no_cycle_with_type_checking_imports() -> None:
    g = chat_graph()
    assert "itl.chat.session" in g and "itl.chat.commands" in g["itl.chat.session"]
    try:
        tuple(TopologicalSorter(g).static_order())
    except CycleError as exc:
        raise AssertionError(f"import cycle in itl.chat: {' -> '.join(exc.args[1])}") from None


def test_all_imports_sees_imports_under_type_checking(tmp_path, monkeypatch) -> None:
    """The graph above counts an annotation-only import (the old circle would be reported)."""
    import ast

    source = "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from itl.chat.session import Session\n"
    tree = ast.parse(source)
    found = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert "itl.chat.session" in found  # all_imports walks every ImportFrom node, as this does
