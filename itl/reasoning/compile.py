"""Ground program / ground formula -> SDD, bottom-up, on one shared manager.

A :class:`Compiler` is built for one snapshot of a :class:`GroundProgram`'s probabilistic atoms:
it owns the SddManager (vtree fixed, object-major), the variable map and a memo of compiled
LogicFormula nodes.  Formulas of semantic analysis are compiled directly (atoms resolved against
the program, Count by DP) and conjoined into the existing circuit, so an utterance costs one
apply, not a re-grounding.  PySDD wrappers reference their node while alive, so any SddNode a
Python object holds is protected from garbage collection; we collect explicitly when enough
dead nodes accumulate (never auto-minimise: a fixed vtree keeps WMC managers valid and timings
predictable).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from fractions import Fraction

from problog.cycles import break_cycles
from problog.formula import LogicDAG
from pysdd.sdd import SddManager, SddNode

from itl.logic.formula import And as AndF
from itl.logic.formula import Atom, Bottom, Count, Formula, Iff, Implies, Not, Or, Top
from itl.reasoning import counting
from itl.reasoning.circuit import LogWeights
from itl.reasoning.ground_program import Atomic, GroundProgram, ProgramError
from itl.reasoning.render import atom_text
from itl.reasoning.vtree import OrderKey, build_vtree, object_major_key
from itl.reasoning.weights import WeightVector

GC_DEAD_NODES = 200_000  # collect garbage when this many dead nodes accumulated


#: an AD's float residue 1 - Σp below this is checked against the weights' decimals (see :func:`none_chosen`)
NEAR_ONE = 1e-12


def none_chosen(total: float, weights: list[float]) -> float:
    """The weight of an AD's "none chosen" branch, 1 − Σp, exactly as the program means it.

    Written weights are decimals: ``0.57; 0.31; 0.12`` sums to 1, but their floats sum to 0.9999999999999999
    and the float residue, 1.1e-16, would be a phantom branch (a model where ProbLog has none).  So where the
    float residue is tiny, the weights are read as the decimals they print as (0.57 -> 57/100) and summed
    exactly; elsewhere the float residue is already as exact as the weights."""
    rest = 1.0 - total
    if rest >= NEAR_ONE:
        return rest
    return max(0.0, float(1 - sum(map(Fraction, map(repr, weights)), Fraction(0))))


class Compiler:
    """SDD compilation of one ground program snapshot (see module docstring)."""

    def __init__(self, program: GroundProgram, order_key: OrderKey | None = None, vtree_kind: str = "right"):
        self.program = program
        self.version = program.version
        self.atomics: list[Atomic] = []
        self.var_of: dict[object, int] = {}  # ProbLog atom identifier -> SDD variable
        self.var_of_name: dict[str, int] = {}
        groups: dict[object, list[str]] = {}
        for _, at in program.atomics():
            self.atomics.append(at)
            self.var_of[at.identifier] = len(self.atomics)
            self.var_of_name[at.name] = len(self.atomics)
            if at.group is not None and at.probability is not None:
                groups.setdefault(at.group, []).append(at.name)
        key = order_key or object_major_key

        def ordering(name: str) -> object:  # an AD's extra atom sits right after its members
            at = self.atomics[self.var_of_name[name] - 1]
            if at.probability is None and groups.get(at.group):
                return (key(max(groups[at.group], key=key)), 1)
            return (key(name), 0)

        names = [a.name for a in self.atomics]
        self.vtree, self.var_order = build_vtree(names, ordering, vtree_kind)
        self.mgr = SddManager.from_vtree(self.vtree)
        self.position = {v: i for i, v in enumerate(self.var_order)}
        self.memo: dict[int, SddNode] = {}
        self.cyclic = False
        self._dag = None
        self._dag_index: dict[int, int] = {}
        self.ad_groups = self._ad_groups()
        self._layout: tuple[list[float], list[bool]] | None = None
        self._lw_memo: list[tuple[dict[str, float], LogWeights]] = []
        # the variables of the last weight vector's names: all of them, or None, and (position, variable) pairs
        self._vector_vars: tuple[tuple[str, ...], list[int] | None, list[tuple[int, int]]] | None = None
        self.base = self._base()

    # -- AD groups and weights ------------------------------------------------------------
    def _ad_groups(self) -> list[tuple[list[int], int | None]]:
        """Nontrivial AD groups as (member variables, extra variable), see ``GroundProgram.ad_groups``."""
        return [([self._var_of_node(n) for n in nodes], self._var_of_node(extra) if extra else None)
                for nodes, extra in self.program.ad_groups()]

    def _var_of_node(self, index: int) -> int:
        return self.var_of[self.program.lf.get_node(index).identifier]

    def log_weights(self, overrides: Mapping[str, float] | None = None) -> LogWeights:
        """(log w(x), log w(¬x)) per variable (index 0 unused), ProbLog's AD convention:
        AD members weigh (p, 1) and the extra "none" atom (1 − Σp, 1) under an exactly-one
        constraint, so WMC sums to one and literal marginals are the AD probabilities."""
        p0, in_ad = self._weight_layout()
        p = list(p0)
        if isinstance(overrides, WeightVector):  # checked when built: loaded by position
            self._load_vector(p, overrides)
        elif overrides:
            var_of_name = self.var_of_name
            for name, w in overrides.items():
                v = var_of_name.get(name)
                if v is None:
                    continue
                w = float(w)
                if not 0.0 <= w <= 1.0:  # NaN too
                    raise ValueError(f"weight of {name} must be a probability, got {w}")
                p[v] = w
        for members, extra in self.ad_groups:
            total = sum(p[m] for m in members)
            if total > 1.0 + 1e-9:
                names = ", ".join(self.atomics[m - 1].name for m in members)
                raise ProgramError(f"annotated disjunction weights sum to {total:.10g} > 1 (members {names})")
            if extra is not None:
                p[extra] = none_chosen(total, [p[m] for m in members])
        log, inf = math.log, -math.inf  # log 0 = -inf; bound once: this runs for every hypothetical update
        pos = [log(q) if q > 0.0 else inf for q in p]
        pos[0] = 0.0
        if self.ad_groups:
            neg = [0.0 if ad else log(1.0 - q) if 1.0 - q > 0.0 else inf for q, ad in zip(p, in_ad, strict=True)]
        else:  # no AD member to weigh 1 (the hot path; for every float, q < 1 exactly when 1 − q > 0)
            neg = [log(1.0 - q) if q < 1.0 else inf for q in p]
        neg[0] = 0.0
        return LogWeights(pos, neg)

    def _load_vector(self, p: list[float], weights: WeightVector) -> None:
        """``p[v] = w`` for the vector's atoms that are variables here (the others are skipped, as by name), with
        the variables of its names tuple looked up once (a scene's updates share the tuple)."""
        held = self._vector_vars
        if held is None or held[0] is not weights.names:
            found = [self.var_of_name.get(n) for n in weights.names]
            held = self._vector_vars = (weights.names, found if None not in found else None,
                                        [(i, v) for i, v in enumerate(found) if v is not None])
        _, every, some = held
        if every is not None:
            for v, w in zip(every, weights.values, strict=True):
                p[v] = w
        else:
            values = weights.values
            for i, v in some:
                p[v] = values[i]

    def _weight_layout(self) -> tuple[list[float], list[bool]]:
        """The atoms' own probabilities (index 0 unused) and which variables belong to an AD group;
        fixed for the compiler's program, so computed once."""
        if self._layout is None:
            n = len(self.atomics)
            p0 = [0.0] + [at.probability if at.probability is not None else 0.0 for at in self.atomics]
            in_ad = [False] * (n + 1)
            for members, extra in self.ad_groups:
                for m in members:
                    in_ad[m] = True
                if extra is not None:
                    in_ad[extra] = True
            self._layout = (p0, in_ad)
        return self._layout

    def cached_log_weights(self, overrides: Mapping[str, float]) -> LogWeights:
        """:meth:`log_weights`, remembered for the last few distinct weight maps (compared by value): the
        theories of one decision's hypothetical updates share this compiler and ask for the same base
        weights every time."""
        if isinstance(overrides, WeightVector):  # a hypothetical update's grounding: new every time
            return self.log_weights(overrides)
        for key, lw in self._lw_memo:
            if key == overrides:
                return lw
        lw = self.log_weights(overrides)
        self._lw_memo = [(dict(overrides), lw), *self._lw_memo[:3]]
        return lw

    # -- compiling the ground program ---------------------------------------------------------
    def _base(self) -> SddNode:
        """AD exclusivity ∧ evidence: the Δ the program itself imposes."""
        mgr = self.mgr
        base = mgr.true()
        for members, extra in self.ad_groups:
            lits = [mgr.literal(m) for m in members] + ([mgr.literal(extra)] if extra else [])
            base = mgr.conjoin(base, counting.exactly(mgr, sorted(lits, key=self._lit_pos), 1))
        self.ad_base = base  # exclusivity alone: where the search for a zero-probability culprit starts
        self.unsat_evidence: str | None = None  # the first evidence after which no model is left
        for (name, node), value in zip(self.program.evidence, self.program.evidence_values, strict=True):
            base = mgr.conjoin(base, self.lf_node(node))
            if self.unsat_evidence is None and base.is_false():
                self.unsat_evidence = f"evidence({name}, {'true' if value else 'false'})"
        return base

    def _lit_pos(self, lit: SddNode) -> int:
        return self.position[abs(lit.literal)]

    def lf_node(self, key: int | None) -> SddNode:
        """SDD of a (signed) LogicFormula node: 0 is true, None is false."""
        mgr = self.mgr
        if key is None:
            return mgr.false()
        if key == 0:
            return mgr.true()
        if self.cyclic:
            return self._dag_node(key)
        try:
            node = self._compile_index(abs(key), self.program.lf, self.memo)
        except _Cycle:
            self._go_cyclic()
            return self._dag_node(key)
        return mgr.negate(node) if key < 0 else node

    def _compile_index(self, root: int, lf, memo: dict[int, SddNode]) -> SddNode:
        """Iterative post-order over the and/or graph (no recursion limit on deep programs)."""
        mgr = self.mgr
        if root in memo:
            return memo[root]
        stack = [(root, False)]
        grey: set[int] = set()  # expansion started, not finished: on the current DFS path
        while stack:
            index, expanded = stack.pop()
            if index in memo:
                continue
            node = lf.get_node(index)
            kind = type(node).__name__
            if kind == "atom":
                memo[index] = mgr.literal(self.var_of[node.identifier])
                continue
            if not expanded:
                if index in grey:  # pushed again by one of its own descendants
                    raise _Cycle()
                grey.add(index)
                stack.append((index, True))
                stack.extend((abs(c), False) for c in node.children if c and abs(c) not in memo)
                continue
            # a child 0 is ProbLog's TRUE (cycles can leave one in an or-node)
            parts = [mgr.true() if c == 0 else memo[c] if c > 0 else mgr.negate(memo[-c]) for c in node.children]
            if kind == "conj":
                acc = mgr.true()
                for p in parts:
                    acc = mgr.conjoin(acc, p)
            else:
                acc = mgr.false()
                for p in parts:
                    acc = mgr.disjoin(acc, p)
            memo[index] = acc
            grey.discard(index)
        return memo[root]

    def _go_cyclic(self) -> None:
        """Positive recursion: let ProbLog break the cycles (LogicDAG) and compile that instead."""
        lf = self.program.lf
        try:
            self._dag = break_cycles(lf, LogicDAG())
        except AssertionError:  # ProbLog 2.3.0's own pipeline fails the same way on these programs
            raise ProgramError("ProbLog cannot break the cycles of this program (a cycle through a "
                               "certainly true atom); ProbLog's own pipeline fails on it too") from None
        by_name = {}
        for name, idx, label in self._dag.get_names_with_label():
            by_name[(str(name), label)] = idx
        self._dag_index = {}
        for name, idx, label in lf.get_names_with_label():
            if isinstance(idx, int) and idx != 0 and (str(name), label) in by_name:
                self._dag_index.setdefault(idx, by_name[(str(name), label)])
        self.cyclic = True
        self._dag_memo: dict[int, SddNode] = {}

    def _dag_node(self, key: int) -> SddNode:
        if key not in self._dag_index and -key in self._dag_index:
            return self.mgr.negate(self._dag_node(-key))
        if key not in self._dag_index:
            # grounded after the cycle breaking: redo it with the new names
            self._go_cyclic()
            if key not in self._dag_index:
                raise KeyError(f"ground node {key} has no name to carry through cycle breaking")
        dkey = self._dag_index[key]
        if dkey is None:
            return self.mgr.false()
        if dkey == 0:
            return self.mgr.true()
        node = self._compile_index(abs(dkey), self._dag, self._dag_memo)
        return self.mgr.negate(node) if dkey < 0 else node

    # -- compiling formulas ---------------------------------------------------------------------
    def atom(self, atom: Atom) -> SddNode:
        return self.lf_node(self.program.resolve(atom_text(atom)))

    def formula(self, f: Formula, cache: dict[Formula, SddNode] | None = None) -> SddNode:
        """SDD of a ground, quantifier-free formula (atoms resolved against the program)."""
        mgr = self.mgr
        cache = {} if cache is None else cache
        got = cache.get(f)
        if got is not None:
            return got
        if isinstance(f, Atom):
            out = self.atom(f)
        elif isinstance(f, Top):
            out = mgr.true()
        elif isinstance(f, Bottom):
            out = mgr.false()
        elif isinstance(f, Not):
            out = mgr.negate(self.formula(f.arg, cache))
        elif isinstance(f, AndF):
            out = _balanced(self._sorted(f.args, cache), mgr.conjoin, mgr.true(), SddNode.is_false)
        elif isinstance(f, Or):
            out = _balanced(self._sorted(f.args, cache), mgr.disjoin, mgr.false(), SddNode.is_true)
        elif isinstance(f, Implies):
            out = mgr.disjoin(mgr.negate(self.formula(f.left, cache)), self.formula(f.right, cache))
        elif isinstance(f, Iff):
            a, b = self.formula(f.left, cache), self.formula(f.right, cache)
            out = mgr.disjoin(mgr.conjoin(a, b), mgr.conjoin(mgr.negate(a), mgr.negate(b)))
        elif isinstance(f, Count):
            out = counting.count(mgr, self._sorted(f.args, cache), f.op, f.k)
        else:
            raise TypeError(f"cannot compile {type(f).__name__}: formulas must be ground and quantifier-free")
        cache[f] = out
        return out

    def _sorted(self, args, cache) -> list[SddNode]:
        """Compile arguments and order them by their first variable in the vtree order."""
        nodes = [self.formula(a, cache) for a in args]
        return [n for _, _, n in sorted((self._first_pos(n), i, n) for i, n in enumerate(nodes))]

    def _first_pos(self, node: SddNode) -> int:
        if node.is_literal():  # in-order vtree positions: leaf i of the order sits at 2i
            return 2 * self.position[abs(node.literal)]
        if node.is_true() or node.is_false():
            return -1
        return node.vtree().position()

    def maybe_collect(self) -> None:
        if self.mgr.dead_count() > GC_DEAD_NODES:
            self.mgr.garbage_collect()


def _balanced(parts: list[SddNode], op, unit: SddNode, absorbed) -> SddNode:
    """``op`` over ``parts`` (in vtree order) as a balanced tree, stopping at an absorbing result.

    Folding left to right costs one root-to-leaf path of the growing circuit per part, quadratic in
    the number of parts on a deep vtree (``itl analyse --marginals`` over thousands of objects);
    pairing neighbours keeps each apply small: O(n log n)."""
    if not parts:
        return unit
    level = parts
    while len(level) > 1:
        nxt = []
        for i in range(0, len(level) - 1, 2):
            node = op(level[i], level[i + 1])
            if absorbed(node):
                return node
            nxt.append(node)
        if len(level) % 2:
            nxt.append(level[-1])
        level = nxt
    return level[0]


class _Cycle(Exception):
    pass

