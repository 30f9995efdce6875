"""Variable order and vtree: object-major, so per-object constraints stay local in the circuit.

Counting constraints and per-object conjunctions (``red(o)∧cube(o)``) then compile to circuits of
width O(k) per object instead of exploding, which is the whole speed story of the engine.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence

from pysdd.sdd import Vtree

from itl.logic.atoms import parse_atom_key

_DIGITS = re.compile(r"(\d+)")

OrderKey = Callable[[str], object]


def natural(text: str) -> tuple:
    """``o10`` after ``o9``: digit runs compare as numbers."""
    return tuple(int(p) if p.isdigit() else p for p in _DIGITS.split(text))


def split_atom(name: str) -> tuple[str, tuple[str, ...]]:
    """``left(o1,o2)`` -> ("left", ("o1", "o2")), ignoring a ``#...`` suffix of ProbLog's names."""
    return parse_atom_key(name.split("#", 1)[0])


def object_major_key(name: str) -> tuple:
    """Sort key: constant arguments first (natural order), then the predicate."""
    pred, args = split_atom(name)
    return (tuple(natural(a) for a in args), natural(pred))


def build_vtree(
    names: Sequence[str], order_key: OrderKey | None = None, kind: str = "right"
) -> tuple[Vtree, list[int]]:
    """Vtree over variables 1..n (variable i+1 is ``names[i]``) in ``order_key`` order."""
    key = order_key or object_major_key
    order = sorted(range(len(names)), key=lambda i: (key(names[i]), i))
    var_order = [i + 1 for i in order]
    if not var_order:  # PySDD needs at least one variable
        var_order = [1]
    return Vtree(var_count=len(var_order), var_order=var_order, vtree_type=kind), var_order
