"""MPE by one max-product pass and one top-down decode over an SDD, with a lexicographic tie rule.

The circuit is read once into flat lists (:class:`FlatSdd`, from the library's own ``sdd_save``
text, children before parents), which is several times faster than walking PySDD's node wrappers
and is independent of the weights, so a theory keeps it for every later MAP query.

Max-product runs in log space over the decision nodes; a variable that a sub-circuit does not
mention (a vtree gap) takes its better literal.  Ties follow an optional *priority* list of
variables: among complete assignments whose log weight is within ``tol`` of the best, the one
that is lexicographically smallest on the priority variables (false < true, in list order) wins.
That order is compatible with the product of a decision element -- prime and sub mention disjoint
variables, so the first priority variable on which two candidates differ lies in the factor that
differs -- hence the best (value, bit-vector) of a node is the best over its elements of the best
prime times the best sub, exactly as for plain max-product.  Bit-vectors are Python ints (priority
variable i is bit ``len - 1 - i``; smaller int = lexicographically smaller).  Without a priority list the first maximal element of each node
wins and a free variable is true when w(x) ≥ w(¬x).
"""

from __future__ import annotations

import atexit
import contextlib
import math
import os
import tempfile
import threading
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from pysdd.sdd import SddManager, SddNode, Vtree

FALSE, TRUE, LITERAL, DECISION = 0, 1, 2, 3


@dataclass(frozen=True, slots=True)
class FlatSdd:
    """One SDD as flat lists indexed by node (children before parents) plus its manager's vtree.

    ``vt[i]`` is the node's vtree position (``n_positions`` for the constants, whose span is empty);
    a decision node's primes and subs alternate in ``elements[offset[i]:offset[i + 1]]``;
    ``lit[i]`` is a literal node's literal.
    """

    kind: list[int]
    vt: list[int]
    lit: list[int]
    elements: list[int]
    offset: list[int]
    root: int
    left: dict[int, int]
    right: dict[int, int]
    lo: list[int]
    hi: list[int]
    leaf_var: dict[int, int]  # leaf position -> variable
    vtree_root: int
    n_positions: int


# tags of the SDD file format as numbers no node id, vtree position or literal can take
_TAG_BASE = -(10**15)
_TAGS = {"D": _TAG_BASE - 1, "L": _TAG_BASE - 2, "T": _TAG_BASE - 3, "F": _TAG_BASE - 4}
_KIND_OF_CODE = np.array([-1, DECISION, LITERAL, TRUE, FALSE])  # indexed by _TAG_BASE - code


_scratch = threading.local()


def _scratch_file() -> bytes:
    """A per-thread scratch file for ``sdd_save`` (in RAM where /dev/shm exists), removed at exit.

    Reused across calls: creating and unlinking a file per call costs more than the read itself.
    """
    path = getattr(_scratch, "path", None)
    if path is None:
        shm = "/dev/shm"
        where = shm if os.path.isdir(shm) and os.access(shm, os.W_OK) else None
        fd, name = tempfile.mkstemp(prefix="itl-sdd-", suffix=".sdd", dir=where)
        os.close(fd)
        atexit.register(_remove, name)
        path = _scratch.path = name.encode()
    return path


def _remove(name: str) -> None:
    with contextlib.suppress(OSError):
        os.unlink(name)


def flatten(mgr: SddManager, root: SddNode) -> FlatSdd:
    """Read ``root`` (via the SDD library's file format) and the manager's vtree into flat lists."""
    path = _scratch_file()
    root.save(path)
    with open(path, encoding="ascii") as fh:
        text = fh.read()
    left, right, leaf_var, lo_d, hi_d, vroot = _vtree(mgr.vtree())
    npos = max(lo_d) + 1
    lo = [0] * (npos + 1)
    hi = [-1] * (npos + 1)  # the constants' slot npos spans nothing
    for p, v in lo_d.items():
        lo[p], hi[p] = v, hi_d[p]

    body = text[text.index("\nsdd ") + 1:]
    body = body[body.index("\n") + 1:]  # node lines only, children before parents
    for tag, code in _TAGS.items():
        body = body.replace(tag, str(code))
    tok = np.fromstring(body, dtype=np.int64, sep=" ")
    start = np.flatnonzero(tok <= _TAGS["D"])
    n = len(start)
    tags = tok[start]
    ids = tok[start + 1]
    idmap = np.zeros(int(ids.max()) + 1, dtype=np.int64)
    idmap[ids] = np.arange(n)
    is_d, is_l = tags == _TAGS["D"], tags == _TAGS["L"]
    has_vt = is_d | is_l
    vt = np.full(n, npos, dtype=np.int64)
    vt[has_vt] = tok[start[has_vt] + 2]
    lit = np.zeros(n, dtype=np.int64)
    lit[is_l] = tok[start[is_l] + 3]
    count = np.where(is_d, 2 * tok[np.minimum(start + 3, len(tok) - 1)], 0)  # 2 × number of elements
    offset = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(count, out=offset[1:])
    first = np.repeat(start + 4, count)  # token index of each element field
    within = np.arange(int(offset[-1])) - np.repeat(offset[:-1], count)
    elements = idmap[tok[first + within]]
    kind = _KIND_OF_CODE[_TAG_BASE - tags].tolist()
    return FlatSdd(kind, vt.tolist(), lit.tolist(), elements.tolist(), offset.tolist(), n - 1,
                   left, right, lo, hi, leaf_var, vroot, npos)


def _vtree(root: Vtree):
    left: dict[int, int] = {}
    right: dict[int, int] = {}
    leaf_var: dict[int, int] = {}
    lo: dict[int, int] = {}
    hi: dict[int, int] = {}
    stack, order = [root], []
    while stack:
        v = stack.pop()
        order.append(v)
        if not v.is_leaf():
            stack.append(v.left())
            stack.append(v.right())
    for v in reversed(order):  # children before parents
        p = v.position()
        if v.is_leaf():
            lo[p] = hi[p] = p
            leaf_var[p] = v.var()
        else:
            lp, rp = v.left().position(), v.right().position()
            left[p], right[p] = lp, rp
            lo[p], hi[p] = lo[lp], hi[rp]
    return left, right, leaf_var, lo, hi, root.position()


def mpe(flat: FlatSdd, pos: list[float], neg: list[float], *, priority: Sequence[int] = (),
        tol: float = 0.0) -> tuple[dict[int, bool], float]:
    """Most probable complete assignment of all manager variables that satisfies the circuit.

    ``pos``/``neg`` are log w(x), log w(¬x) per variable (index 0 unused).  Returns (variable ->
    value, log of its unnormalised weight); the log weight is -inf iff no model has positive
    weight.  Ties: see the module docstring (``tol`` is absolute in log space, i.e. relative on
    probabilities).
    """
    bit = {v: 1 << (len(priority) - 1 - i) for i, v in enumerate(priority)}
    # the literal a free variable takes, its log weight and its bit
    choice: dict[int, bool] = {}
    npos = flat.n_positions
    span = [0.0] * (npos + 1)  # span[p] = Σ chosen log weights of the leaves under position p
    span_mask = [0] * (npos + 1)
    prefix, prefix_mask = [0.0] * (npos + 2), [0] * (npos + 2)
    acc, accm = 0.0, 0
    for p in range(npos + 1):
        prefix[p], prefix_mask[p] = acc, accm
        v = flat.leaf_var.get(p)
        if v is not None:
            c = pos[v] > neg[v] + tol if v in bit else pos[v] >= neg[v]
            choice[v] = c
            acc += pos[v] if c else neg[v]
            accm += bit.get(v, 0) if c else 0
    prefix[npos + 1], prefix_mask[npos + 1] = acc, accm
    lo, hi = flat.lo, flat.hi
    for p in range(npos):
        if hi[p] >= lo[p]:
            span[p] = prefix[hi[p] + 1] - prefix[lo[p]]
            span_mask[p] = prefix_mask[hi[p] + 1] - prefix_mask[lo[p]]

    kind, vt, lit, elements, offset = flat.kind, flat.vt, flat.lit, flat.elements, flat.offset
    left, right = flat.left, flat.right
    n = len(kind)
    val = [0.0] * n
    msk = [0] * n  # bits of the priority variables true in the node's best assignment of its span
    arg = [-1] * n  # the chosen element of a decision node
    ties = bool(bit)
    for i in range(n):
        k = kind[i]
        if k == DECISION:
            v = vt[i]
            lv, rv = left[v], right[v]
            sl, sr = span[lv], span[rv]
            o0, o1 = offset[i], offset[i + 1]
            if not ties:
                best, first = -math.inf, -1
                for j in range(o0, o1, 2):
                    p, s = elements[j], elements[j + 1]
                    if kind[s] == FALSE:
                        continue
                    x = val[p] + (sl - span[vt[p]]) + val[s] + (sr - span[vt[s]])  # fixed association: raw-MPE ties
                    if first < 0 or x > best:
                        best, first = x, j
                val[i], arg[i] = best, first
                continue
            best, first = -math.inf, -1
            xs = []
            for j in range(o0, o1, 2):
                s = elements[j + 1]
                if kind[s] == FALSE:
                    continue
                p = elements[j]
                x = val[p] + (sl - span[vt[p]]) + val[s] + (sr - span[vt[s]])
                xs.append((x, j))
                if first < 0 or x > best:
                    best, first = x, j
            ml, mr = span_mask[lv], span_mask[rv]
            best_m = -1
            for x, j in xs:  # the smallest bit-vector among the elements within tol of the best
                if x >= best - tol:
                    p, s = elements[j], elements[j + 1]
                    m = msk[p] | (ml - span_mask[vt[p]]) | msk[s] | (mr - span_mask[vt[s]])
                    if best_m < 0 or m < best_m:
                        first, best_m = j, m
            msk[i], arg[i] = best_m, first
            val[i] = best
        elif k == LITERAL:
            x = lit[i]
            val[i] = pos[x] if x > 0 else neg[-x]
            if x > 0:
                msk[i] = bit.get(x, 0)
        elif k == FALSE:
            val[i] = -math.inf

    # decode top-down, filling vtree gaps with the free variables' chosen literals
    assign: dict[int, bool] = {}

    def fill(outer: int, inner: int) -> None:
        ilo, ihi = lo[inner], hi[inner]
        for p in range(lo[outer], hi[outer] + 1, 2):
            if not ilo <= p <= ihi:
                v = flat.leaf_var[p]
                assign[v] = choice[v]

    root = flat.root
    vroot = flat.vtree_root
    total = span[vroot] - span[vt[root]] + val[root]
    fill(vroot, vt[root])
    todo = [root]
    while todo:
        i = todo.pop()
        k = kind[i]
        if k == LITERAL:
            assign[abs(lit[i])] = lit[i] > 0
        elif k == DECISION:
            j = arg[i]
            p, s = elements[j], elements[j + 1]
            v = vt[i]
            fill(left[v], vt[p])
            fill(right[v], vt[s])
            todo.append(p)
            todo.append(s)
    return assign, total
