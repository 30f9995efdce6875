"""Small modules: no class of the conversation code spans more than 300 lines, and the chat's
Session module stays short (its helpers live in modules named for what they hold)."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("itl/chat", "itl/interaction", "itl/experiments")
MAX_CLASS_LINES = 300
MAX_SESSION_LINES = 313


def spans_in(source: str) -> dict[str, int]:
    """Class name -> lines from its ``class`` line to its last line (ast: end_lineno - lineno + 1)."""
    return {node.name: node.end_lineno - node.lineno + 1  # type: ignore[operator]
            for node in ast.walk(ast.parse(source)) if isinstance(node, ast.ClassDef)}


def class_spans() -> dict[str, int]:
    """``path:Class`` -> its span, for every class defined under the packages."""
    spans = {}
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            for name, n in spans_in(path.read_text(encoding="utf-8")).items():
                spans[f"{path.relative_to(ROOT)}:{name}"] = n
    return spans


def test_the_span_counts_every_line_of_a_class():
    source = "@dec\nclass A:\n    x = 1\n\n    class Inner:\n        pass\n\n    def f(self):\n        return 2\n\n\nclass B: ...\n"
    assert spans_in(source) == {"A": 8, "Inner": 2, "B": 1}
    spans = class_spans()
    assert "itl/chat/session.py:Session" in spans and "itl/interaction/agent.py:Agent" in spans  # the files were read


def test_no_class_of_the_conversation_code_spans_more_than_300_lines():
    too_long = {name: n for name, n in class_spans().items() if n > MAX_CLASS_LINES}
    assert too_long == {}


def test_the_chat_session_module_has_at_most_313_lines():
    """Half of what it was when it also played the turns (627 lines), which now are the one rollout's."""
    lines = (ROOT / "itl/chat/session.py").read_text(encoding="utf-8").splitlines()
    assert len(lines) <= MAX_SESSION_LINES, len(lines)
