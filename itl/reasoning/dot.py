"""Looking at a compiled theory: its circuit as Graphviz DOT, and an HTML summary for Jupyter.

PySDD can write DOT itself (``SddNode.dot()``), but it names variables A, B, C, ...; this writer
names literals by their ProbLog atoms, so the picture can be read against the program.  Decision
nodes are circles (OR over elements), elements are boxes ``prime | sub`` (AND); terminals are ⊤/⊥.
"""

from __future__ import annotations

import html
from collections.abc import Mapping
from typing import Any

from itl.errors import ItlError


def _literal(node: Any, names: Mapping[int, str]) -> str:
    v = node.literal
    name = names.get(abs(v), f"x{abs(v)}")
    return name if v > 0 else f"¬{name}"


def _leaf(node: Any, names: Mapping[int, str]) -> str | None:
    if node.is_true():
        return "⊤"
    if node.is_false():
        return "⊥"
    if node.is_literal():
        return _literal(node, names)
    return None


def sdd_to_dot(root: Any, names: Mapping[int, str], *, max_nodes: int = 2000) -> str:
    """DOT text of the SDD rooted at ``root``; ``names`` maps SDD variables to atom names.

    Refuses circuits with more than ``max_nodes`` decision nodes (a picture of them is unreadable).
    """
    count = root.count()
    if count > max_nodes:
        raise ItlError(f"the circuit has {count} decision nodes (more than max_nodes={max_nodes}); "
                       "pass a larger max_nodes to draw it anyway")
    lines = ["digraph sdd {", '  rankdir=TB; node [fontname="Helvetica"];']
    leaf = _leaf(root, names)
    if leaf is not None:
        lines.append(f'  n{root.id} [label="{_esc(leaf)}", shape=plaintext];')
        return "\n".join(lines + ["}"]) + "\n"
    seen: set[int] = set()
    stack = [root]
    while stack:
        node = stack.pop()
        if node.id in seen:
            continue
        seen.add(node.id)
        lines.append(f'  n{node.id} [label="∨", shape=circle, width=0.3];')
        for k, (prime, sub) in enumerate(node.elements()):
            eid = f"n{node.id}e{k}"
            ports = []
            for part, side in ((prime, "p"), (sub, "s")):
                text = _leaf(part, names)
                ports.append(f"<{side}> {_esc(text) if text is not None else '•'}")
            lines.append(f'  {eid} [label="{" | ".join(ports)}", shape=record, height=0.3];')
            lines.append(f"  n{node.id} -> {eid} [arrowsize=0.5];")
            for part, side in ((prime, "p"), (sub, "s")):
                if part.is_decision():
                    lines.append(f"  {eid}:{side} -> n{part.id} [arrowsize=0.5];")
                    stack.append(part)
    return "\n".join(lines + ["}"]) + "\n"


def _esc(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"').replace("|", "\\|").replace("{", "\\{") \
        .replace("}", "\\}").replace("<", "\\<").replace(">", "\\>")


def graphviz_missing() -> str | None:
    """Why :func:`render_dot` cannot draw here (the ``graphviz`` Python package or Graphviz's ``dot``
    program is missing), or None when it can."""
    try:
        import graphviz  # type: ignore[import-not-found]
    except ImportError:
        return ("rendering DOT needs the graphviz Python package, which is not installed (pip install graphviz; "
                "it also needs Graphviz's dot program)")
    try:
        graphviz.version()  # runs `dot -V`
    except graphviz.ExecutableNotFound:
        return ("rendering DOT needs Graphviz's dot program, which is not on PATH (apt install graphviz, "
                "brew install graphviz or conda install graphviz)")
    except Exception as exc:  # noqa: BLE001 - a dot that does not run is as good as none
        return f"rendering DOT needs Graphviz's dot program, which does not run here ({exc})"
    return None


def render_dot(dot: str, fmt: str = "svg") -> Any:
    """The rendered picture of DOT text (an object Jupyter displays); an :class:`ItlError` saying what
    is missing when the ``graphviz`` package or the ``dot`` program is not installed (the DOT text
    itself can be pasted into any Graphviz viewer)."""
    missing = graphviz_missing()
    if missing:
        raise ItlError(missing)
    import graphviz  # type: ignore[import-not-found]

    src = graphviz.Source(dot, format=fmt)
    try:
        src.pipe()  # fails here, not in the notebook's display
    except graphviz.CalledProcessError as exc:
        detail = (exc.stderr or b"").decode(errors="replace").strip().splitlines()
        raise ItlError(f"Graphviz's dot could not render the DOT text: {detail[0] if detail else exc}") from None
    return src


def theory_html(theory: Any, *, limit: int = 60) -> str:
    """Atoms with their weight and marginal, and the circuit's size, as an HTML table."""
    try:
        marg = theory.marginals()
        note = ""
    except ItlError as exc:
        marg, note = {}, f"<p>marginals unavailable: {html.escape(str(exc))}</p>"
    weights = theory.weights
    rows = []
    names = list(dict.fromkeys([*theory.atoms, *theory.queries]))
    for name in names[:limit]:
        w = weights.get(name)
        m = marg.get(name)
        rows.append(f"<tr><td><code>{html.escape(name)}</code></td><td>{'' if w is None else f'{w:.4f}'}</td>"
                    f"<td>{'' if m is None else f'{m:.4f}'}</td></tr>")
    more = f"<p>… {len(names) - limit} more atoms</p>" if len(names) > limit else ""
    head = (f"<p><b>Theory</b>: {len(theory.atoms)} probabilistic atoms, {len(theory.formulas)} conjoined "
            f"formulas, circuit size {theory.size} ({theory.node_count} decision nodes)</p>")
    table = ("<table><thead><tr><th>atom</th><th>weight</th><th>P(atom | Δ)</th></tr></thead><tbody>"
             + "".join(rows) + "</tbody></table>")
    return head + note + table + more
