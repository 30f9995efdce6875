"""MPE by one max-product pass and one top-down decode over an SDD, with a lexicographic tie rule.

The circuit is read once into flat arrays (:class:`FlatSdd`, from the library's own ``sdd_save``
text, children before parents), which is several times faster than walking PySDD's node wrappers
and is independent of the weights, so a theory keeps it for every later MAP query.  The decision
nodes are grouped by the height of their vtree node: a node's primes and subs sit strictly below it
in the vtree, so each group depends only on earlier ones and its elements are evaluated in one numpy
pass (values, the best per node by a segmented max) — the cost per group is a few array operations,
not a Python step per element.

Max-product runs in log space over the decision nodes; a variable that a sub-circuit does not
mention (a vtree gap) takes its better literal.  Ties follow an optional *priority* list of
variables: among complete assignments whose log weight is within ``tol`` of the best, the one
that is lexicographically smallest on the priority variables (false < true, in list order) wins.
That order is compatible with the product of a decision element -- prime and sub mention disjoint
variables, so the first priority variable on which two candidates differ lies in the factor that
differs -- hence the best (value, bit-vector) of a node is the best over its elements of the best
prime times the best sub, exactly as for plain max-product.  Bit-vectors are Python ints (priority
variable i is bit ``len - 1 - i``; smaller int = lexicographically smaller); they are built only for
the nodes a tie needs (a node with several elements within ``tol`` of its best, and what lies below
its candidates), so a circuit without ties costs no Python work per node.  Without a priority list
the first maximal element of each node wins and a free variable is true when w(x) ≥ w(¬x).
Every sum is the same IEEE operation in the same order as an element-by-element pass, so values and
choices do not depend on how the nodes are grouped.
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
class Level:
    """The decision nodes of one vtree height and their elements, flattened (element k belongs to
    ``nodes[owner[k]]``; ``starts`` are the first element of each node, for segmented reductions)."""

    nodes: np.ndarray
    prime: np.ndarray
    sub: np.ndarray
    starts: np.ndarray
    owner: np.ndarray
    left: np.ndarray  # the vtree position of the node's left child, per element
    right: np.ndarray
    false_sub: np.ndarray  # elements whose sub is the constant false (never chosen)
    pair: np.ndarray  # each element's index among all the circuit's elements (prime at 2k, sub at 2k + 1)


@dataclass(frozen=True, slots=True)
class FlatSdd:
    """One SDD as flat arrays indexed by node (children before parents) plus its manager's vtree.

    ``vt[i]`` is the node's vtree position (``n_positions`` for the constants, whose span is empty);
    a decision node's primes and subs alternate in ``elements[offset[i]:offset[i + 1]]``;
    ``lit[i]`` is a literal node's literal; ``levels`` the decision nodes by vtree height.
    """

    kind: np.ndarray
    vt: np.ndarray
    lit: np.ndarray
    elements: np.ndarray
    offset: np.ndarray
    root: int
    left: dict[int, int]
    right: dict[int, int]
    lo: list[int]
    hi: list[int]
    leaf_var: dict[int, int]  # leaf position -> variable
    vtree_root: int
    n_positions: int
    levels: tuple[Level, ...]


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
    """Read ``root`` (via the SDD library's file format) and the manager's vtree into flat arrays."""
    path = _scratch_file()
    root.save(path)
    with open(path, encoding="ascii") as fh:
        text = fh.read()
    left, right, leaf_var, lo_d, hi_d, vroot, height_d = _vtree(mgr.vtree())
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
    kind = _KIND_OF_CODE[_TAG_BASE - tags]
    levels = _levels(kind, vt, elements, offset, left, right, height_d, npos)
    return FlatSdd(kind, vt, lit, elements, offset, n - 1, left, right, lo, hi, leaf_var, vroot, npos, levels)


def _levels(kind: np.ndarray, vt: np.ndarray, elements: np.ndarray, offset: np.ndarray, left: dict[int, int],
            right: dict[int, int], height_d: dict[int, int], npos: int) -> tuple[Level, ...]:
    """The decision nodes grouped by the height of their vtree node, lowest first, each group's elements
    flattened (node order, then element order, as an element-by-element pass meets them)."""
    dec = np.flatnonzero(kind == DECISION)
    if not len(dec):
        return ()
    table = np.full(npos + 1, -1, dtype=np.int64)
    lt, rt = table.copy(), table.copy()
    for p, h in height_d.items():
        table[p] = h
    for p, c in left.items():
        lt[p], rt[p] = c, right[p]
    height = table[vt[dec]]
    order = np.argsort(height, kind="stable")
    dec, height = dec[order], height[order]
    cuts = np.flatnonzero(np.diff(height)) + 1
    prime_all, sub_all = elements[0::2], elements[1::2]
    out = []
    for nodes in np.split(dec, cuts):
        n_el = (offset[nodes + 1] - offset[nodes]) // 2
        starts = np.zeros(len(nodes), dtype=np.int64)
        np.cumsum(n_el[:-1], out=starts[1:])
        owner = np.repeat(np.arange(len(nodes)), n_el)
        el = np.repeat(offset[nodes] // 2, n_el) + (np.arange(int(n_el.sum())) - np.repeat(starts, n_el))
        prime, sub = prime_all[el], sub_all[el]
        v = vt[nodes][owner]
        out.append(Level(nodes, prime, sub, starts, owner, lt[v], rt[v], kind[sub] == FALSE, el))
    return tuple(out)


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
    height: dict[int, int] = {}
    for v in reversed(order):  # children before parents
        p = v.position()
        if v.is_leaf():
            lo[p] = hi[p] = p
            leaf_var[p] = v.var()
            height[p] = 0
        else:
            lp, rp = v.left().position(), v.right().position()
            left[p], right[p] = lp, rp
            lo[p], hi[p] = lo[lp], hi[rp]
            height[p] = 1 + max(height[lp], height[rp])
    return left, right, leaf_var, lo, hi, root.position(), height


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

    kind, vt, lit = flat.kind, flat.vt, flat.lit
    pos_a, neg_a = np.asarray(pos, dtype=np.float64), np.asarray(neg, dtype=np.float64)
    val = np.zeros(len(kind))  # TRUE: log 1
    is_lit = kind == LITERAL
    lits = lit[is_lit]
    val[is_lit] = np.where(lits > 0, pos_a[np.abs(lits)], neg_a[np.abs(lits)])
    val[kind == FALSE] = -math.inf
    span_a = np.asarray(span)
    arg = np.full(len(kind), -1, dtype=np.int64)  # the chosen element (index into ``elements``) of a decision
    tied: dict[int, np.ndarray] = {}  # decision node -> its candidate elements, when several are within tol
    ties = bool(bit)
    for lv in flat.levels:
        p, s = lv.prime, lv.sub
        x = val[p] + (span_a[lv.left] - span_a[vt[p]])
        x += val[s]
        x += span_a[lv.right] - span_a[vt[s]]
        x[lv.false_sub] = -math.inf
        best = np.maximum.reduceat(x, lv.starts)
        val[lv.nodes] = best
        live = ~lv.false_sub
        near = live & (x >= best[lv.owner] - tol) if ties else live & (x == best[lv.owner])
        if not ties:
            near |= live & np.isneginf(best[lv.owner])  # nothing better than -inf: the first live element
        idx = np.arange(len(x))
        firsts = np.minimum.reduceat(np.where(near, idx, len(x)), lv.starts)
        has = firsts < len(x)
        el = np.where(has, firsts, 0)
        arg[lv.nodes] = np.where(has, 2 * lv.pair[el], -1)
        if ties:
            many = np.flatnonzero(np.add.reduceat(near, lv.starts) > 1)
            for k in many.tolist():
                lo_k = int(lv.starts[k])
                hi_k = int(lv.starts[k + 1]) if k + 1 < len(lv.starts) else len(x)
                cand = np.flatnonzero(near[lo_k:hi_k]) + lo_k
                tied[int(lv.nodes[k])] = 2 * lv.pair[cand]
    if tied:
        _break_ties(flat, arg, tied, bit, span_mask)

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
    elements, left, right = flat.elements, flat.left, flat.right
    total = float(span[vroot] - span[int(vt[root])] + val[root])
    fill(vroot, int(vt[root]))
    todo = [root]
    while todo:
        i = todo.pop()
        k = kind[i]
        if k == LITERAL:
            x = int(lit[i])
            assign[abs(x)] = x > 0
        elif k == DECISION:
            j = int(arg[i])
            p, s = int(elements[j]), int(elements[j + 1])
            v = int(vt[i])
            fill(left[v], int(vt[p]))
            fill(right[v], int(vt[s]))
            todo.append(p)
            todo.append(s)
    return assign, total


def _break_ties(flat: FlatSdd, arg: np.ndarray, tied: dict[int, np.ndarray], bit: dict[int, int],
                span_mask: list[int]) -> None:
    """Set ``arg`` of each tied decision node to its candidate element whose assignment has the smallest
    priority bit-vector (the first such), building the bit-vectors of the nodes below the candidates only.

    Bit-vectors are computed children first with an explicit stack (circuits are deeper than Python's
    recursion limit); an untied node's is its chosen element's."""
    kind, vt, lit, elements = flat.kind, flat.vt, flat.lit, flat.elements
    left, right = flat.left, flat.right
    msk: dict[int, int] = {}

    def element_mask(node: int, j: int) -> int:
        v = int(vt[node])
        p, s = int(elements[j]), int(elements[j + 1])
        return (msk[p] | (span_mask[left[v]] - span_mask[int(vt[p])]) | msk[s]
                | (span_mask[right[v]] - span_mask[int(vt[s])]))

    def needs(node: int) -> list[int]:
        js = tied[node].tolist() if node in tied else [int(arg[node])]
        return [int(elements[j + d]) for j in js for d in (0, 1)]

    for start in sorted(tied):
        stack = [start]
        while stack:
            node = stack[-1]
            if node in msk:
                stack.pop()
                continue
            k = kind[node]
            if k != DECISION:
                x = int(lit[node]) if k == LITERAL else 0
                msk[node] = bit.get(x, 0) if x > 0 else 0
                stack.pop()
                continue
            missing = [c for c in needs(node) if c not in msk]
            if missing:
                stack.extend(missing)
                continue
            stack.pop()
            if node in tied:
                best_j, best_m = -1, -1
                for j in tied[node].tolist():
                    m = element_mask(node, j)
                    if best_m < 0 or m < best_m:
                        best_j, best_m = j, m
                arg[node] = best_j
                msk[node] = best_m
            else:
                msk[node] = element_mask(node, int(arg[node]))
