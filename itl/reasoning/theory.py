"""Theory: a ProbLog program + conjoined ground formulas (Δ) + weights, compiled to one SDD.

Theories are immutable values.  ``conjoin`` compiles the new formula on the shared manager and
conjoins it into the circuit (no re-grounding), ``with_weights`` only swaps literal weights, so a
hypothetical update of the dialogue policy costs one apply and one WMC pass and leaves the
original untouched.  Every theory owns a reference to its root (PySDD wrappers ref/deref their
node), so dropping a theory releases its circuit for the next garbage collection.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from pysdd.sdd import SddNode

from itl.errors import InconsistentEvidence
from itl.logic.formula import Formula
from itl.reasoning.circuit import LogWeights, Wmc
from itl.reasoning.compile import Compiler
from itl.reasoning.ground_program import GroundProgram
from itl.reasoning.mpe_world import MpeWorld
from itl.reasoning.render import atom_text, render_program
from itl.reasoning.vtree import OrderKey
from itl.reasoning.weights import WeightVector

if TYPE_CHECKING:
    from itl.reasoning.maxproduct import FlatSdd

FORMULA_PREFIX = "itl_delta_"
_INTERNAL = re.compile(r"choice\(|.*#\d+$")  # a probabilistic rule's choice; a second clause's atom of a name

_FORMULA_CACHE_LIMIT = 4096


def is_internal(name: str) -> bool:
    """Whether an atom name is ProbLog's internal (``choice(G,I,head)`` of a probabilistic rule) or a second
    clause's atom of one name (``a#2``, whose name's probability is the or of its clauses): never shown."""
    return _INTERNAL.match(name) is not None


_PlanRow = tuple[int, str, int | None, bool]  # (variable, atom name, LogicFormula key, the key is the fact)
# (atoms, compiler, their plan rows, their own queries, their variables when every one is its fact)
_AtomsPlan = tuple[Sequence[str], Compiler, list[_PlanRow], list[tuple[str, int | None]], tuple[int, ...] | None]
# (compiler, rows, own queries, rows by name, own queries by name)
_Plan = tuple[Compiler, list[_PlanRow], list[tuple[str, int | None]], dict[str, _PlanRow], dict[str, int | None]]


def _equal_dicts(a: Mapping[str, float], b: Mapping[str, float]) -> bool:
    """Two plain weight dicts with the same items (a weight vector is matched by identity: comparing it with
    a dict by value would cost more than its log weights)."""
    return type(a) is dict and type(b) is dict and a == b


def _fact_marginals(wmc: Wmc, variables: Sequence[int]) -> list[float]:
    """P(v | Δ) per variable after ``wmc``'s pass: :meth:`Wmc.marginal`, clipped as ``_clip`` does (exp is
    never negative; NaN stays NaN), in one pass over the literals (the hot path of every update)."""
    return [1.0 if p > 1.0 else p for p in map(math.exp, map(wmc.manager.literal_pr, variables))]


class _Core:
    """What theories of one program share: the ground program and the current compiler."""

    def __init__(self, program: GroundProgram, order_key: OrderKey | None):
        self.program = program
        self.order_key = order_key
        self.compiler = Compiler(program, order_key)
        self.cache: dict[Formula, SddNode] = {}
        self._ground: dict[Formula, bool] = {}
        self._plan: _Plan | None = None
        self._atoms_plans: list[_AtomsPlan] = []

    def is_ground(self, f: Formula) -> bool:
        """``f.is_ground()``, remembered: the decisions of a scene conjoin the same possible answers again
        and again, and the check walks the whole formula."""
        got = self._ground.get(f)
        if got is None:
            if len(self._ground) > _FORMULA_CACHE_LIMIT:
                self._ground = {}
            got = self._ground[f] = f.is_ground()
        return got

    def current(self) -> Compiler:
        """The compiler for the program as grounded so far (rebuilt if grounding added atoms)."""
        if self.compiler.version != self.program.version:
            self.compiler = Compiler(self.program, self.order_key)
            self.cache = {}
        return self.compiler

    def compile(self, f: Formula) -> tuple[Compiler, SddNode]:
        comp = self.compiler
        if comp.version == self.program.version and len(self.cache) <= _FORMULA_CACHE_LIMIT:
            got = self.cache.get(f)  # compiled on this compiler, so its atoms are resolved already
            if got is not None:
                return comp, got
        for a in dict.fromkeys(f.atoms()):  # ground any new derived atom before compiling anything (each once)
            self.program.resolve(atom_text(a))
        comp = self.current()
        if len(self.cache) > _FORMULA_CACHE_LIMIT:
            self.cache = {}
        return comp, comp.formula(f, self.cache)

    def marginal_plan(self, comp: Compiler) -> list[_PlanRow]:
        """(variable, atom name, LogicFormula key, whether the key is the fact itself) per probabilistic
        atom of ``comp`` that is not internal (see :func:`is_internal`), computed once per compiler: :meth:`Theory.marginals` runs for every hypothetical
        belief of a decision."""
        if self._plan is None or self._plan[0] is not comp:
            program = self.program
            rows = []
            for v, at in enumerate(comp.atomics, start=1):
                if at.probability is None:
                    continue
                key = program.atom_node(at.name)
                rows.append((v, at.name, key, key is None or _is_atom_node(program, key, at)))
            used = {name: key for _, name, key, _ in rows}
            # a query's own grounding decides (evidence propagation may have made it, e.g., false)
            own = [(name, key) for name, key in program.queries if name not in used or used[name] != key]
            shown = [row for row in rows if not is_internal(row[1])]  # what marginals() lists
            self._plan = (comp, shown, own, {row[1]: row for row in rows}, dict(own))
        return self._plan[1]

    def plan_by_name(self, comp: Compiler) -> tuple[dict[str, _PlanRow], dict[str, int | None]]:
        """:meth:`marginal_plan` by atom name, and :meth:`own_queries` as a map (name -> key): what
        :meth:`Theory.marginals` reads for some atoms only."""
        self.marginal_plan(comp)
        return self._plan[3], self._plan[4]

    def atoms_plan(self, comp: Compiler, atoms: Sequence[str]) -> tuple[list[_PlanRow], list[tuple[str, int | None]]]:
        """The plan rows and own queries of ``atoms`` (in their order); KeyError naming atoms that are no
        probabilistic atom of ``comp``."""
        entry = self._atoms_entry(comp, atoms)
        return entry[2], entry[3]

    def fact_variables(self, comp: Compiler, atoms: Sequence[str]) -> tuple[int, ...] | None:
        """The variables of ``atoms`` (in their order) when each atom is its own fact and none is a query
        with a grounding of its own, so its marginal is its variable's literal marginal; else None."""
        return self._atoms_entry(comp, atoms)[4]

    def _atoms_entry(self, comp: Compiler, atoms: Sequence[str]) -> _AtomsPlan:
        """Remembered for the last few sequences by identity: a belief asks with the same tuple of its atoms
        at every update and entropy."""
        for entry in self._atoms_plans:
            if entry[0] is atoms and entry[1] is comp:
                return entry
        by_name, own_keys = self.plan_by_name(comp)
        try:
            plan = [by_name[a] for a in atoms]
        except KeyError:
            unknown = [a for a in atoms if a not in by_name]
            raise KeyError(f"not probabilistic atoms of the theory: {', '.join(unknown[:5])}") from None
        own = [(a, own_keys[a]) for a in atoms if a in own_keys]
        facts = tuple(row[0] for row in plan) if not own and all(row[3] for row in plan) else None
        entry = (atoms, comp, plan, own, facts)
        if isinstance(atoms, tuple):  # immutable: safe to remember by identity (the entry keeps it alive)
            self._atoms_plans = [entry, *self._atoms_plans[:3]]
        return entry

    def own_queries(self, comp: Compiler) -> list[tuple[str, int | None]]:
        """The queries :meth:`Theory.marginals` answers from their own grounding: those that are no
        atom of the plan, or whose grounding is not the plan's (evidence propagation may have made it,
        e.g., false)."""
        self.marginal_plan(comp)
        return self._plan[2]


class Theory:
    """See module docstring.  Build with :meth:`from_problog`."""

    __slots__ = ("_core", "_comp", "_delta", "_formulas", "_overrides", "_lw", "_lw_last", "_wmc", "_wmc_lw",
                 "_qwmc", "_flat", "_refits", "__weakref__")

    def __init__(self, core: _Core, comp: Compiler, delta: SddNode, formulas: tuple, overrides: Mapping[str, float]):
        self._core, self._comp, self._delta = core, comp, delta
        self._formulas: tuple[tuple[str, Formula, str | None], ...] = formulas
        self._overrides = dict(overrides)
        self._lw: LogWeights | None = None
        # the last weights given and their log weights: a belief queries one theory many times under
        # the same grounded weights, and recomputing them costs more than the WMC pass
        self._lw_last: tuple[dict[str, float], LogWeights] | None = None
        self._wmc: Wmc | None = None
        self._wmc_lw: LogWeights | None = None  # the log weights _wmc holds
        self._qwmc: dict[str, Wmc] = {}
        self._flat: FlatSdd | None = None  # the circuit as arrays, for MPE
        self._refits: dict[Any, Theory] | None = None

    # -- construction ----------------------------------------------------------------------
    @classmethod
    def from_problog(cls, text_or_texts: str | Sequence[str], *, order_key: OrderKey | None = None,
                     source: str | os.PathLike[str] | None = None, relevant_only: bool = False,
                     propagate_evidence: bool | None = None) -> Theory:
        """Ground the program with ProbLog once and compile it (evidence/1,2 and ADs included).

        ``order_key`` maps an atom string to a sort key for the SDD variable order (default:
        object-major, see :mod:`itl.reasoning.vtree`).  Raises ParseError (line, column) on bad
        syntax and InconsistentEvidence when the program's evidence has no model.  ``source``: the
        file the text came from (``consult`` resolves against its folder, see :class:`GroundProgram`).
        ``relevant_only``: only the atoms the queries and evidence depend on (``problog mpe``'s program).
        ``propagate_evidence``: as the ``problog`` flags of that name (default: propagated, except with
        ``relevant_only``, as ``problog mpe``).
        """
        program = GroundProgram(text_or_texts, source=source, relevant_only=relevant_only,
                                propagate_evidence=propagate_evidence)
        core = _Core(program, order_key)
        comp = core.compiler
        if comp.base.is_false():
            culprit = getattr(comp, "unsat_evidence", None) or "evidence"
            raise InconsistentEvidence(f"the program's evidence is inconsistent: no model is left after {culprit}",
                                       culprit=culprit)
        return cls(core, comp, comp.base, (), {})

    def reordered(self, order_key: OrderKey | None) -> Theory:
        """This theory (program, Δ, weights) on a circuit whose variables follow ``order_key``: the program
        is not grounded again; Δ's formulas are conjoined anew in their order.  The numbers are the same up
        to float rounding (a sum's order follows the circuit's)."""
        core = _Core(self._core.program, order_key)
        comp = core.current()
        delta = comp.base
        for _, f, _ in self._formulas:
            delta = comp.mgr.conjoin(delta, core.compile(f)[1])
        comp.maybe_collect()
        return Theory(core, comp, delta, self._formulas, self._overrides)

    @property
    def refits(self) -> dict[Any, Theory]:
        """A caller's cache of :meth:`reordered` copies of this theory (a belief keys them by the order's
        groups), kept as long as the theory."""
        if self._refits is None:
            self._refits = {}
        return self._refits

    @property
    def order_key(self) -> OrderKey | None:
        """The sort key of the circuit's variable order (``None``: object-major, alphabetical)."""
        return self._core.order_key

    def _migrate(self) -> tuple[Compiler, SddNode]:
        """This theory's Δ on the core's current compiler (recompiled if grounding grew)."""
        comp = self._core.current()
        if comp is self._comp:
            return comp, self._delta
        delta = comp.base
        for _, f, _ in self._formulas:
            delta = comp.mgr.conjoin(delta, comp.formula(f, self._core.cache))
        return comp, delta

    def conjoin(self, formula: Formula | str, *, source: str | None = None, checked: bool = False) -> Theory:
        """A new theory with Δ ∧ formula; raises InconsistentEvidence (naming ``source`` or the
        formula) if that has no model, and this theory is unchanged either way.  ``formula`` may be
        ground ProbLog text (``"red(a), \\+ cube(b)"``), whose predicates must be defined.  Atoms of a
        Formula that the program never defines are false (closed world); when that is what leaves
        no model, the error names the unknown predicate instead.  ``checked``: the caller has checked
        that the formula is ground (a belief checks every atom of a message against its scene), so it
        is not walked again."""
        if isinstance(formula, str):
            formula = self._text_formula(formula, "formula")
        if not checked and not self._core.is_ground(formula):
            raise ValueError(f"conjoin needs a ground formula, got {formula}")
        comp, fnode = self._core.compile(formula)
        base_comp, delta = self._migrate()
        if base_comp is not comp:  # compiling may have re-grounded; retry on the newest compiler
            comp, fnode = self._core.compile(formula)
            base_comp, delta = self._migrate()
        new = comp.mgr.conjoin(delta, fnode)
        if new.is_false():
            self._raise_unknown(formula)
            culprit = source if source is not None else formula
            raise InconsistentEvidence(f"inconsistent with what is known: {culprit}", culprit=culprit)
        name = f"{FORMULA_PREFIX}{len(self._formulas) + 1}"
        out = Theory(self._core, comp, new, (*self._formulas, (name, formula, source)), self._overrides)
        if comp is self._comp:  # log weights depend on the compiler, overrides and weights only
            out._lw, out._lw_last = self._lw, self._lw_last
        comp.maybe_collect()
        return out

    def with_weights(self, weights: Mapping[str, float]) -> Theory:
        """Same Δ, new weights for the named atoms (others keep theirs); no recompilation."""
        from itl.reasoning.query import UnknownName, check_weight_names

        check_weight_names(weights, self.atoms)
        facts = set(self.fact_atoms)
        for name in weights:
            if name not in facts:  # its weight is a rule's, which the program text cannot say for one grounding
                raise UnknownName(f"weight for {name!r}: it is the head of a probabilistic rule, whose probability "
                                  "is the rule's; weights name probabilistic facts (change the rule's probability "
                                  "in the program instead)")
        merged = {**self._overrides, **{k: float(v) for k, v in weights.items()}}
        out = Theory(self._core, self._comp, self._delta, self._formulas, merged)
        out._log_weights(None)  # validate now
        return out

    # -- properties -------------------------------------------------------------------------------
    @property
    def atoms(self) -> list[str]:
        """Probabilistic atoms (SDD variables): the program's probabilistic facts and AD members, never
        ProbLog's internal atoms (an AD's "none chosen", the ``choice(...)`` of a probabilistic rule, a
        second clause's ``a#2``; see :func:`is_internal`)."""
        return [a.name for a in self._comp.atomics if a.probability is not None and not is_internal(a.name)]

    @property
    def fact_atoms(self) -> list[str]:
        """The probabilistic atoms written as facts or annotated-disjunction heads (``p::a.``): those
        :meth:`with_weights` may reweight (the others are groundings of probabilistic rules)."""
        text = self._core.program.text
        return [a for a in self.atoms if re.search(_PROB + re.escape(a) + r"(?=\s*[.;:,])", text)]

    @property
    def weights(self) -> dict[str, float]:
        comp = self._comp
        return {
            a.name: float(self._overrides.get(a.name, a.probability))
            for a in comp.atomics
            if a.probability is not None and not is_internal(a.name)
        }

    @property
    def queries(self) -> list[str]:
        return [name for name, _ in self._core.program.queries]

    @property
    def formulas(self) -> list[tuple[str, Formula, str | None]]:
        """Conjoined formulas as (ProbLog head name, formula, source)."""
        return list(self._formulas)

    @property
    def size(self) -> int:
        """Size of the circuit of Δ: the number of (prime, sub) elements summed over its decision
        nodes — the measure WMC and MPE passes are linear in (PySDD ``SddNode.size``)."""
        return self._delta.size()

    @property
    def node_count(self) -> int:
        """Number of decision nodes of the circuit of Δ (PySDD ``SddNode.count``)."""
        return self._delta.count()

    def to_dot(self, *, max_nodes: int = 2000) -> str:
        """The circuit of Δ as Graphviz DOT text, literals named by their atoms (see itl.reasoning.dot)."""
        from itl.reasoning.dot import sdd_to_dot

        names = {v: at.name for v, at in enumerate(self._comp.atomics, start=1)}
        return sdd_to_dot(self._delta, names, max_nodes=max_nodes)

    def _repr_html_(self) -> str:
        from itl.reasoning.dot import theory_html

        return theory_html(self)

    @property
    def program_text(self) -> str:
        """ProbLog text equivalent to this theory: program (with current weights) + Δ renderings."""
        base = _reweight(self._core.program.text, self._overrides)
        named = [(n, f) for n, f, _ in self._formulas]
        unknown = any(not self._core.program.knows(atom_text(a)) for _, f in named for a in f.atoms())
        if unknown:  # closed world for atoms the program never mentions, as the fast path does
            base = ":- unknown(fail).\n" + base
        return render_program(base, named)

    # -- weights and WMC ------------------------------------------------------------------------
    def _log_weights(self, weights: Mapping[str, float] | None) -> LogWeights:
        if weights:
            last = self._lw_last
            if last is not None and (last[0] is weights or _equal_dicts(last[0], weights)):
                return last[1]
            lw = self._comp.cached_log_weights({**self._overrides, **weights} if self._overrides else weights)
            # (a weight vector is immutable: remembered as it is, and matched by identity)
            self._lw_last = (weights if isinstance(weights, WeightVector) else dict(weights), lw)
            return lw
        if self._lw is None:
            self._lw = self._comp.log_weights(self._overrides)
        return self._lw

    def _root_wmc(self, lw: LogWeights) -> Wmc:
        if self._wmc is None:
            self._wmc = Wmc(self._delta, lw)
        elif lw is not self._wmc_lw:
            self._wmc.load(lw)
        self._wmc_lw = lw
        if self._wmc.log_z == -math.inf:
            raise self._zero_error(lw)
        return self._wmc

    def _zero_error(self, lw: LogWeights) -> InconsistentEvidence:
        """Name the first evidence or conjoined formula after which Δ has probability zero."""
        comp = self._comp
        acc = comp.ad_base
        steps = [(f"evidence({name}, {'true' if value else 'false'})", comp.lf_node(node))
                 for (name, node), value in zip(self._core.program.evidence, self._core.program.evidence_values,
                                                strict=True)]
        steps += [(str(source if source is not None else f), comp.formula(f, self._core.cache))
                  for _, f, source in self._formulas]
        for culprit, node in steps:
            acc = comp.mgr.conjoin(acc, node)
            if Wmc(acc, lw).log_z == -math.inf:
                return InconsistentEvidence(f"{culprit} has probability zero under these weights", culprit=culprit)
        return InconsistentEvidence("Δ has probability zero under these weights", culprit="weights")

    def marginals(self, weights: Mapping[str, float] | None = None, *,
                  atoms: Sequence[str] | None = None) -> dict[str, float]:
        """P(A | Δ, evidence) for every probabilistic atom and every query, in one WMC pass
        (derived queries: one extra pass each).  ``weights`` override the theory's for this call.
        ``atoms``: only these probabilistic atoms, in this order (the same values; no derived query is
        evaluated) — what a belief's update and entropy read, once per hypothetical belief."""
        comp = self._comp
        plan = self._core.marginal_plan(comp)  # (may ground an atom's other clauses)
        if self._core.current() is not comp:  # grounding an atom's other clauses grew the program
            comp, delta = self._migrate()
            return Theory(self._core, comp, delta, self._formulas, self._overrides).marginals(weights, atoms=atoms)
        if atoms is None:
            own = self._core.own_queries(comp)
        else:
            if isinstance(atoms, str):
                raise TypeError(f"atoms must be a sequence of atom names, not the string {atoms!r}")
            plan, own = self._core.atoms_plan(comp, atoms)
        lw = self._log_weights(weights)
        wmc = self._root_wmc(lw)
        if not own and all(row[3] for row in plan):  # every atom is its fact: their literals in one pass
            return dict(zip([row[1] for row in plan], _fact_marginals(wmc, [row[0] for row in plan]), strict=True))
        literal_pr, exp = wmc.manager.literal_pr, math.exp
        out = {}
        for v, name, key, simple in plan:
            if simple:
                p = exp(literal_pr(v))  # Wmc.marginal, clipped as _clip does (inlined: the hot loop)
                out[name] = 0.0 if p < 0.0 else 1.0 if p > 1.0 else p
            else:  # the atom has other clauses too: its probability is not its fact's
                out[name] = self._query(name, key, lw, wmc)
        for name, key in own:  # a query's own grounding decides
            out[name] = self._query(name, key, lw, wmc)
        return out

    def reads_literals(self, atoms: Sequence[str]) -> bool:
        """Whether :meth:`marginal_values` of ``atoms`` reads each off its variable's literal after one WMC pass
        (each atom is its own fact): then it builds no circuit of its own (a query's would be a new SDD node)."""
        return self._literal_variables(atoms) is not None

    def _literal_variables(self, atoms: Sequence[str]) -> tuple[int, ...] | None:
        """The variables whose literals are ``atoms``' marginals, or None (an atom with other clauses, a query's
        own grounding, or a grown program)."""
        comp = self._comp
        self._core.marginal_plan(comp)  # (may ground an atom's other clauses)
        return self._core.fact_variables(comp, atoms) if self._core.current() is comp else None

    def marginal_values(self, weights: Mapping[str, float] | None, atoms: Sequence[str]) -> list[float]:
        """``marginals(weights, atoms=atoms)`` as a list in the atoms' order (the same values), without the
        dict: what a belief reads for its labels and its entropy, once per hypothetical update."""
        facts = self._literal_variables(atoms)
        if facts is None:
            m = self.marginals(weights, atoms=atoms)
            return [m[a] for a in atoms]
        return _fact_marginals(self._root_wmc(self._log_weights(weights)), facts)

    def _query(self, name: str, key: int | None, lw, wmc: Wmc) -> float:
        comp = self._comp
        node = comp.lf_node(key)
        if node.is_literal():
            return _clip(wmc.marginal(node.literal))  # a negative literal's own: no residue of 1 - p
        if node.is_false():
            return 0.0
        if node.is_true():
            return 1.0
        q = self._qwmc.get(name)
        if q is None:
            q = self._qwmc[name] = Wmc(comp.mgr.conjoin(self._delta, node), lw)
        else:
            q.load(lw)
        return _clip(math.exp(q.log_z - wmc.log_z)) if q.log_z > -math.inf else 0.0

    def probability(self, formula: Formula | str, weights: Mapping[str, float] | None = None, *,
                    strict: bool | None = None) -> float:
        """CON_w(φ | Δ) = WMC(φ ∧ Δ) / WMC(Δ) for a ground formula φ or ground ProbLog text
        (``"\\+ red(a), cube(b)"``).  ``strict`` (default: True for text, False for a Formula) makes
        an atom whose predicate the program does not define an error naming it; otherwise such atoms
        are false (closed world)."""
        if isinstance(formula, str):
            formula = self._text_formula(formula, "query")
        elif strict:
            self._check_known(formula, "query")
        comp, fnode = self._core.compile(formula)
        if comp is self._comp:
            delta, lw = self._delta, self._log_weights(weights)
            z = self._root_wmc(lw).log_z
        else:  # grounding grew: evaluate on the migrated circuit
            comp, delta = self._migrate()
            lw = comp.log_weights({**self._overrides, **(weights or {})})
            z = Wmc(delta, lw).log_z
            if z == -math.inf:
                raise InconsistentEvidence("Δ has probability zero under these weights", culprit="weights")
        joint = comp.mgr.conjoin(delta, fnode)
        if joint.is_false():
            return 0.0
        if joint == delta:
            return 1.0
        jz = Wmc(joint, lw).log_z
        return _clip(math.exp(jz - z)) if jz > -math.inf else 0.0

    def refinement(self, weights: Mapping[str, float] | None = None) -> ConjunctionCircuit:
        """Δ as the start of a chain Δ ∧ φ1 ∧ … ∧ φk extended one conjunct at a time, each step one apply
        and one WMC pass (a depth-first search over partial assignments, e.g. the candidate referents of
        an expression, needs the probability of every prefix).  Each step's probability equals
        :meth:`probability` of the conjunction (the SDD is canonical for the fixed vtree)."""
        comp, delta = self._migrate()
        lw = self._log_weights(weights) if comp is self._comp else comp.log_weights({**self._overrides,
                                                                                     **(weights or {})})
        z = self._root_wmc(lw).log_z if comp is self._comp else Wmc(delta, lw).log_z
        if z == -math.inf:
            raise InconsistentEvidence("Δ has probability zero under these weights", culprit="weights")
        return ConjunctionCircuit(self, weights, comp, delta, delta, lw, z, (), 1.0)

    def query(self, query: str, evidence: str | Mapping[str, bool] | Formula | None = None,
              weights: Mapping[str, float] | None = None) -> object:
        """A ProbLog query: ``"cuboid(a)"``, ``"\\+ red(a), cube(b)"``, ``"s"`` give P(goal | Δ, evidence);
        a goal with variables (``"cube(X)"``) gives a pandas DataFrame with one row per instance the
        program derives (the instances ``problog`` reports).  ``evidence`` is ground ProbLog text or a
        dict ``{"red(a)": True}``.  Unknown predicates are errors with a close-match hint."""
        from itl.reasoning.query import query_theory

        return query_theory(self, query, evidence, weights)

    def _text_formula(self, text: str, what: str) -> Formula:
        from itl.reasoning.query import check_goal, defined_predicates, parse_goal, to_formula

        goal = parse_goal(text, what=what)
        check_goal(goal, defined_predicates(self._core.program), what)
        if not goal.ground:
            raise ValueError(f"{what} {text!r} must be ground (it has the variable {goal.variables[0]}); "
                             "use query() for answers with variables")
        return to_formula(goal.term, text)

    def _unknown(self, formula: Formula) -> list[tuple[str, int]]:
        from itl.reasoning.query import defined_predicates

        known = defined_predicates(self._core.program)
        return [(a.pred, len(a.args)) for a in formula.atoms() if (a.pred, len(a.args)) not in known]

    def _check_known(self, formula: Formula, what: str) -> None:
        from itl.reasoning.query import defined_predicates, unknown_predicate

        missing = self._unknown(formula)
        if missing:
            raise unknown_predicate(*missing[0], defined_predicates(self._core.program), f"{what} {formula}")

    def _raise_unknown(self, formula: Formula) -> None:
        """An inconsistency caused by closed-world atoms of undefined predicates is a name error."""
        if self._unknown(formula):
            self._check_known(formula, "formula")

    def evidence_probability(self, weights: Mapping[str, float] | None = None) -> float:
        """P(evidence ∧ Δ) = WMC(Δ) under the (normalised) ProbLog weights."""
        if not self._comp.atomics:  # nothing probabilistic: Δ is certain (an inconsistent one never compiles)
            return 0.0 if self._delta.is_false() else 1.0
        return math.exp(self._root_wmc(self._log_weights(weights)).log_z)

    def mpe(self, weights: Mapping[str, float] | None = None, *, prefer_false: Sequence[str] = (),
            tol: float = 0.0) -> MpeWorld:
        """The most probable explanation: the most probable complete assignment of the probabilistic atoms
        given Δ and evidence, as an :class:`~itl.reasoning.mpe_world.MpeWorld`.

        ``probability`` is the joint P(world, evidence) (with Δ: P(world, Δ, evidence)), what ``problog mpe``
        prints; ``conditional`` is P(world | evidence) = probability / P(evidence).  ``assignment`` holds the
        probabilistic facts and AD members (never ProbLog's internal atoms, see :attr:`atoms`), ``derived``
        each query that is no probabilistic atom, true or false in that world.  Ties: see
        :meth:`mpe_assignment`.
        """
        return self._mpe_world(weights, prefer_false, tol)[0]

    def _mpe_world(self, weights: Mapping[str, float] | None = None, prefer_false: Sequence[str] = (),
                   tol: float = 0.0) -> tuple[MpeWorld, dict[str, bool]]:
        """:meth:`mpe` and the complete assignment behind it (internal atoms too, for :meth:`_query_truth`)."""
        lw = self._log_weights(weights)
        z = self._root_wmc(lw).log_z
        if not self._comp.atomics:  # no probabilistic atom: the empty world, certainly (as ProbLog)
            return MpeWorld({}, self._query_truth({}), 1.0, 1.0), {}
        full, best = self._mpe(lw, prefer_false, tol)
        assignment = {a: v for a, v in full.items() if not is_internal(a)}
        derived = self._query_truth(full, skip=assignment)
        return MpeWorld(assignment, derived, _clip(math.exp(best)), _clip(math.exp(best - z))), full

    def mpe_assignment(self, weights: Mapping[str, float] | None = None, *, prefer_false: Sequence[str] = (),
                       tol: float = 0.0) -> dict[str, bool]:
        """The MPE assignment alone (one max-product pass and one decode; no WMC pass).

        Ties: among assignments whose probability is within a relative ``tol`` of the best, the
        lexicographically smallest on ``prefer_false`` (atom names; false < true, in that order)
        wins; atoms not listed, and every atom when the list is empty, follow the circuit (first
        maximal branch; a free atom is true when w ≥ 1 − w).  Raises InconsistentEvidence when no
        model has positive weight.
        """
        if not self._comp.atomics:
            return {}
        lw = self._log_weights(weights)
        out, best = self._mpe(lw, prefer_false, tol)
        if best == -math.inf:
            raise InconsistentEvidence("Δ has probability zero under these weights", culprit="weights")
        return {a: v for a, v in out.items() if not is_internal(a)}

    def _mpe(self, lw: LogWeights, prefer_false: Sequence[str],
             tol: float) -> tuple[dict[str, bool], float]:
        comp = self._comp
        if self._flat is None:
            from itl.reasoning.maxproduct import flatten  # numpy: loaded when MPE is asked, not by `itl infer`

            self._flat = flatten(comp.mgr, self._delta)
        unknown = [a for a in prefer_false if a not in comp.var_of_name]
        if unknown:
            raise KeyError(f"not atoms of the theory: {', '.join(unknown)}")
        priority = [comp.var_of_name[a] for a in prefer_false]
        log_tol = -math.log1p(-tol) if tol else 0.0  # p ≥ (1 − tol)·best  ⇔  log p ≥ log best − log_tol
        from itl.reasoning.maxproduct import mpe

        assign, best = mpe(self._flat, *lw, priority=priority, tol=log_tol)
        out = {
            at.name: assign.get(v, lw[0][v] >= lw[1][v])
            for v, at in enumerate(comp.atomics, start=1)
            if at.probability is not None
        }
        return out, best

    def _query_truth(self, assignment: Mapping[str, bool], *, certain: bool = True,
                     skip: Mapping[str, bool] | frozenset[str] = frozenset()) -> dict[str, bool]:
        """Each query's truth in the world where the probabilistic atoms take ``assignment`` (a complete
        one, internal atoms included, as :meth:`_mpe` returns; an AD's hidden "none" atom is true when no
        member is).  This is how the derived atoms of an MPE world are read.  ``certain=False`` leaves out
        the queries whose grounding is true or false outright (``problog mpe`` does not print them);
        ``skip``: queries not wanted (not evaluated)."""
        comp = self._comp
        value = [False] * (len(comp.atomics) + 1)
        for v, at in enumerate(comp.atomics, start=1):
            if at.probability is not None:
                value[v] = bool(assignment[at.name])
        for members, extra in comp.ad_groups:
            if extra is not None:
                value[extra] = not any(value[m] for m in members)
        lw: LogWeights | None = None  # the world as 0/1 weights, built for the first compound query
        out = {}
        for name, key in self._core.program.queries:
            if (not certain and key in (0, None)) or name in skip:
                continue
            node = comp.lf_node(key)
            if node.is_true() or node.is_false():
                out[name] = node.is_true()
            elif node.is_literal():
                out[name] = value[abs(node.literal)] == (node.literal > 0)
            else:
                if lw is None:
                    lw = LogWeights([0.0 if x else -math.inf for x in value], [-math.inf if x else 0.0 for x in value])
                out[name] = Wmc(node, lw).log_z > -math.inf
        return out

    def entropy(self, weights: Mapping[str, float] | None = None) -> float:
        """Σ_A H(P(A | Δ)) in nats over the probabilistic atoms of :attr:`atoms` (each AD member counted
        as a binary atom; ProbLog's internal atoms excluded); derived queries are not included."""
        m = self.marginals(weights)
        from itl.reasoning.entropy import binary_entropy

        return float(binary_entropy([m[a] for a in self.atoms]).sum())

    def __repr__(self) -> str:
        return f"Theory({len(self.atoms)} atoms, {len(self._formulas)} formulas, size {self.size})"


def _is_atom_node(program: GroundProgram, key: int, at: object) -> bool:
    """Whether LogicFormula node ``key`` is the probabilistic atom ``at`` itself (not a rule's or node)."""
    if key <= 0:
        return False
    node = program.lf.get_node(key)
    return type(node).__name__ == "atom" and node.identifier == at.identifier


class ConjunctionCircuit:
    """The circuit of Δ ∧ φ1 ∧ … ∧ φk of one theory under fixed weights, with its probability (see
    :meth:`Theory.refinement`); :class:`itl.belief.state.Refinement` is the belief-level chain built on it.

    The probability is computed when first read: a depth-first search reads it only where it needs a
    number, and asks :attr:`excluded` elsewhere, which a non-false circuit under weights that give every
    literal a non-zero weight answers without a WMC pass."""

    __slots__ = ("_theory", "_weights", "_comp", "_delta", "node", "_lw", "_log_z", "formulas", "_parent", "_p")

    def __init__(self, theory: Theory, weights: Mapping[str, float] | None, comp: Compiler, delta: SddNode,
                 node: SddNode, lw: LogWeights, log_z: float, formulas: tuple[Formula, ...],
                 probability: float | None, parent: ConjunctionCircuit | None = None):
        self._theory, self._weights, self._comp, self._delta, self.node = theory, weights, comp, delta, node
        self._lw, self._log_z, self.formulas = lw, log_z, formulas
        self._p, self._parent = probability, parent

    @property
    def probability(self) -> float:
        """CON_w(φ1 ∧ … ∧ φk | Δ); 0 once a prefix's probability is 0 (as if the chain had stopped there)."""
        p = self._p
        if p is None:
            joint = self.node
            if joint.is_false():
                p = 0.0
            elif joint == self._delta:
                p = 1.0
            else:
                jz = Wmc(joint, self._lw).log_z
                p = _clip(math.exp(jz - self._log_z)) if jz > -math.inf else 0.0
            # the parent's probability is at least this one's, up to rounding far below _TINY: only a tiny
            # value needs the parent's own, which is zero when its exponent underflowed
            if p < _TINY and self._parent is not None and self._parent.probability == 0.0:
                p = 0.0
            self._p = p
            self._parent = None
        return p

    @property
    def excluded(self) -> bool:
        """Whether the probability is known to be 0: a false circuit is, with no WMC pass; under weights
        that give every literal a non-zero weight a circuit that is not false has WMC > 0, so only an
        underflowing exponent could make it 0, which :attr:`probability` at the chain's end decides; under
        other weights the pass decides."""
        if self._p is not None:
            return self._p == 0.0
        return self.node.is_false() or not self._lw.all_finite and self.probability == 0.0

    def conjoin(self, formula: Formula) -> ConjunctionCircuit:
        """This conjunction ∧ ``formula`` (a ground formula; atoms the program never defines are false)."""
        formulas = (*self.formulas, formula)
        if self._p == 0.0:
            return ConjunctionCircuit(self._theory, self._weights, self._comp, self._delta, self.node, self._lw,
                                      self._log_z, formulas, 0.0)
        comp, fnode = self._theory._core.compile(formula)
        if comp is not self._comp:  # grounding the formula grew the program: redo the chain on the new circuit
            again = self._theory.refinement(self._weights)
            for f in formulas:
                again = again.conjoin(f)
            return again
        joint = comp.mgr.conjoin(self.node, fnode)
        return ConjunctionCircuit(self._theory, self._weights, comp, self._delta, joint, self._lw, self._log_z,
                                  formulas, 0.0 if joint.is_false() else None, self)


_TINY = 1e-250


def _clip(p: float) -> float:
    return 0.0 if p < 0.0 else 1.0 if p > 1.0 else p


_PROB = r"(?<![\w.])(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+)\s*::\s*"


def _reweight(text: str, overrides: Mapping[str, float]) -> str:
    """Rewrite ``p::atom`` annotations of overridden atoms (facts and AD heads as written)."""
    for name, w in overrides.items():
        pattern = re.compile(_PROB + re.escape(name) + r"(?=\s*[.;:,])")
        text = pattern.sub(lambda _m, w=w, name=name: f"{w!r}::{name}", text)
    return text
