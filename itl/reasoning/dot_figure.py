"""A picture of a circuit's DOT text drawn with matplotlib, for where Graphviz is not installed.

:func:`itl.reasoning.dot.render_dot` needs the ``graphviz`` package and Graphviz's ``dot`` program; this
reads the DOT text that :func:`~itl.reasoning.dot.sdd_to_dot` writes (nodes, record labels, edges) and
lays it out in layers, each node one step below the lowest node pointing at it, so that a notebook shows
the circuit as a picture wherever it runs.
"""

from __future__ import annotations

import re
from typing import Any

_NODE = re.compile(r'^\s*(n\w+) \[label="(.*)", shape=(\w+)')
_EDGE = re.compile(r"^\s*(n\w+?)(?::(\w))? -> (n\w+)")


def parse_dot(dot: str) -> tuple[dict[str, tuple[str, str]], list[tuple[str, str, str | None]]]:
    """The nodes {id: (label, shape)} and edges [(from, to, port)] of :func:`sdd_to_dot`'s text."""
    nodes: dict[str, tuple[str, str]] = {}
    edges: list[tuple[str, str, str | None]] = []
    for line in dot.splitlines():
        edge = _EDGE.match(line)
        if edge:
            edges.append((edge[1], edge[3], edge[2]))
            continue
        node = _NODE.match(line)
        if node:
            label = re.sub(r"<\w> ", "", node[2]).replace("\\|", "\0").replace("\\", "")
            nodes[node[1]] = (label.replace("\0", "|"), node[3])
    return nodes, edges


def layers(nodes: dict[str, Any], edges: list[tuple[str, str, str | None]]) -> dict[str, int]:
    """Each node's layer: 0 for the roots, else one below its deepest parent (the DOT's graph is acyclic)."""
    from graphlib import TopologicalSorter

    parents: dict[str, set[str]] = {n: set() for n in nodes}
    for a, b, _ in edges:
        parents[b].add(a)
    depth: dict[str, int] = {}
    for n in TopologicalSorter(parents).static_order():  # parents first, without recursion (deep circuits)
        depth[n] = 1 + max((depth[p] for p in parents[n]), default=-1)
    return depth


def dot_figure(dot: str, width: float = 8.0) -> Any:
    """A matplotlib figure of the circuit: ∨ nodes as circles, elements as boxes "prime | sub", edges as arrows
    (an element's arrow leaves from the side, prime or sub, that the child is)."""
    import matplotlib.pyplot as plt

    nodes, edges = parse_dot(dot)
    depth = layers(nodes, edges)
    rows: dict[int, list[str]] = {}
    for n in nodes:  # in the DOT's order, which keeps an element under its decision node
        rows.setdefault(depth[n], []).append(n)
    widest = max((len(r) for r in rows.values()), default=1)
    fig, ax = plt.subplots(figsize=(max(width, 1.9 * widest), 0.8 * max(len(rows), 1) + 0.6))
    where = {n: ((i + 0.5) / len(row), -d) for d, row in rows.items() for i, n in enumerate(row)}
    for a, b, port in edges:
        (x0, y0), (x1, y1) = where[a], where[b]
        if port is not None:  # from the prime's half or the sub's half of the box
            x0 += -0.03 if port == "p" else 0.03
        ax.annotate("", (x1, y1 + 0.18), (x0, y0 - 0.18),
                    arrowprops={"arrowstyle": "-|>", "color": "0.35", "lw": 0.8, "shrinkA": 0, "shrinkB": 0})
    for n, (label, shape) in nodes.items():
        x, y = where[n]
        box = ({"boxstyle": "circle,pad=0.3", "fc": "white", "ec": "black"} if shape == "circle" else
               {"boxstyle": "square,pad=0.3", "fc": "#eef3fb", "ec": "#345"} if shape == "record" else None)
        ax.text(x, y, label.replace(" | ", "  |  "), ha="center", va="center", fontsize=9, bbox=box, zorder=3)
    ax.set_xlim(0, 1)
    ax.set_ylim(-max(rows, default=0) - 0.5, 0.5)
    ax.axis("off")
    ax.set_title("the compiled SDD (∨: decision node; boxes: elements prime | sub; •: a sub-circuit below)",
                 fontsize=9)
    fig.tight_layout()
    return fig
