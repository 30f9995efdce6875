"""Belief state b = (O, X, V, S, Δ, w_b, w_g) and its online update (docs/method.md, Update: Algorithm 1).

A :class:`Belief` wraps an immutable snapshot.  ``update`` computes the next snapshot completely
and only then swaps it in, so a contradiction (or any other error) leaves the belief exactly as it
was; ``hypothetical`` returns the next snapshot as a separate Belief and leaves this one untouched.
Snapshots share everything that does not change — the compiled base program when V does not grow,
the frozen part of the support memory, the configuration — so the dialogue policy's dozens of
hypothetical updates per decision cost one conjoin, two marginal passes and a prototype refresh over
the current scene.

Compilation discipline: the base program (object and relation facts, one probabilistic fact per
p(o), kb/user rules) is grounded and compiled once per scene and whenever V or the rules change;
each utterance's ground formula is conjoined into the existing theory; w_b and w_g are swapped in as
weight vectors, never by recompiling.
"""

from __future__ import annotations

import functools
import os
import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np
import torch

from itl.belief.config import DEFAULT_TAU, BeliefConfig
from itl.belief.mpe import MpeWorld, canonical_mpe, mpe_world
from itl.belief.persistence import MemoryFileError, read_belief, save_belief
from itl.belief.program import RuleSource, base_program, rule_heads
from itl.errors import ArityError, InconsistentEvidence, ItlError, SceneDescriptionError
from itl.grounding.network import PrototypeGrounder, cosine_rows, ground_scenes
from itl.grounding.prototypes import Prototypes, prototypes_of_labels
from itl.grounding.single_thread import single_threaded
from itl.grounding.support import SupportMemory, check_embeddings
from itl.logic.atoms import atom_key
from itl.logic.formula import OBJECT, Atom, Bottom, Formula, Quantified, RefExpr, Top, Var
from itl.logic.propositional import condition
from itl.reasoning.entropy import binary_entropy
from itl.reasoning.weights import WeightVector

WeightKind = Literal["grounded", "base"]

@dataclass(frozen=True, eq=False)
class _Scene:
    objects: tuple[str, ...]
    relations: frozenset[str]  # keys of the true observed relation atoms
    index: dict[str, int]
    # (formula, V) -> what _prepare makes of it against this scene, for beliefs without rule blocks:
    # a decision prepares each possible answer for its probability and again for its hypothetical update
    prepared: dict[Any, tuple[Formula, tuple[str, ...]]] = field(default_factory=dict, repr=False)


@dataclass(frozen=True, eq=False)
class _Snapshot:
    config: BeliefConfig
    scene: _Scene
    vocabulary: tuple[str, ...]
    rules: tuple[RuleSource, ...]
    derived: frozenset[tuple[str, int]]
    delta: tuple[tuple[Formula, str | None], ...]
    theory: Any  # itl.reasoning.Theory: base program + Δ
    memory: SupportMemory
    prototypes: Prototypes | None
    base_weights: dict[str, float]
    grounded_weights: Mapping[str, float]  # a WeightVector once grounded (the engine loads it by position)
    cache: dict[Any, Any] = field(default_factory=dict)

    def weights_of(self, kind: WeightKind) -> Mapping[str, float]:
        """The weights of ``kind`` themselves (not a copy: for the belief's own queries, which never
        change them)."""
        if kind == "grounded":
            return self.grounded_weights
        if kind == "base":
            return self.base_weights
        raise ValueError(f"weights must be 'grounded' or 'base', not {kind!r}")


def _make_theory(scene: _Scene, vocabulary: Sequence[str], rules: Sequence[RuleSource],
                 weights: Mapping[str, float], derived: frozenset[tuple[str, int]], order: Any = None) -> Any:
    from itl.belief.rules import compile_belief_program

    return compile_belief_program(base_program(scene.objects, vocabulary, weights, scene.relations, rules),
                                  rules, derived, order)


def _fitted_order(s: _Snapshot, formulas: Sequence[Formula]) -> Any:
    """The circuit order of a theory of Δ = ``formulas`` (see :class:`BeliefConfig`, ``circuit_order``): the
    components order of Δ (:class:`~itl.reasoning.vtree.FittedOrder`); ``None`` (object-major, alphabetical)
    under ``circuit_order="alphabetical"`` and for a belief with rules, whose clauses relate predicates that
    the formulas of Δ do not show."""
    if s.config.circuit_order == "alphabetical" or s.rules:
        return None
    from itl.reasoning.vtree import FittedOrder

    return FittedOrder(formulas)


def _refitted(theory: Any, delta: Sequence[Formula]) -> Any:
    """``theory`` (whose Δ is ``delta`` but its last formula) on a circuit order that suits all of ``delta``:
    itself when its order fits, else reordered (once per theory and Δ: a decision's hypothetical answers
    that join the same groups share it)."""
    from itl.reasoning.vtree import FittedOrder, constrained_groups, relating_sets

    order = theory.order_key
    if getattr(order, "fits", None) is None or not relating_sets(delta[-1]):
        return theory  # (literals relate nothing: Δ ∧ φ has Δ's groups, which the theory's order fits)
    if order.fits(delta):
        return theory

    key = frozenset(frozenset(g) for g in constrained_groups(delta))
    got = theory.refits.get(key)
    if got is None:
        got = theory.refits[key] = theory.reordered(FittedOrder(delta))
    return got


class Belief:
    """The learner's belief about the current scene plus its lifelong support memory.

    Parameters: ``objects`` (ids) and ``embeddings`` (one row each) of the scene; ``vocabulary``
    symbols known from the start (usually none: the learner starts unaware); ``tau`` entropy threshold
    in nats; ``default_prior``/``priors`` base weights (per-symbol overrides may name symbols the
    learner does not know yet); ``support_fallback``/``fallback_seed`` the tie rule of an empty support
    set and ``new_symbol_label`` the label earlier objects get for a new symbol (:class:`BeliefConfig`);
    ``relations`` true observed relation atoms (``"left(o1,o2)"``,
    closed world); ``rules`` ProbLog texts or paths (kb/ files, user rules); ``memory`` a support
    memory to continue from (its current scene is frozen and this scene starts).
    """

    def __init__(self, objects: Sequence[str], embeddings: Any, *, vocabulary: Iterable[str] = (),
                 tau: float = DEFAULT_TAU, default_prior: float = 0.5, priors: Mapping[str, float] | None = None,
                 relations: Iterable[str | Atom] = (), rules: Iterable[str | os.PathLike[str]] = (),
                 memory: SupportMemory | None = None, config: BeliefConfig | None = None,
                 support_fallback: str = "first", fallback_seed: int = 0, new_symbol_label: str = "prior"):
        cfg = config or BeliefConfig(tau=tau, default_prior=default_prior, priors=dict(priors or {}),
                                     support_fallback=support_fallback, fallback_seed=fallback_seed,
                                     new_symbol_label=new_symbol_label)
        from itl.belief.rules import name_blocks

        rule_srcs = name_blocks([r if isinstance(r, RuleSource) else RuleSource.load(r)
                                 for r in ([rules] if isinstance(rules, str | os.PathLike) else rules)])
        derived = frozenset(rule_heads(rule_srcs))
        scene = _new_scene(objects, relations)
        x = check_embeddings(embeddings, names=list(scene.objects))
        if memory is None:
            memory = SupportMemory.empty(x.shape[1])
        vocab = tuple(memory.symbols)
        for s in vocabulary:
            _check_symbol(s, derived)
            if s not in vocab:
                vocab += (s,)
                memory = memory.with_symbol(s, cfg.new_symbol_weight(s))
        memory = memory.start_scene(scene.objects, x, {s: cfg.prior(s) for s in vocab})
        self._s = _relabel(_Snapshot(cfg, scene, vocab, rule_srcs, derived, (), None, memory, None, {}, {}),
                           recompile=True)

    @classmethod
    def _wrap(cls, snap: _Snapshot) -> Belief:
        b = cls.__new__(cls)
        b._s = snap
        return b

    # ---- the state, read-only ------------------------------------------------------------------
    @property
    def objects(self) -> tuple[str, ...]:
        """O: the current scene's objects, in scene order."""
        return self._s.scene.objects

    @property
    def embeddings(self) -> np.ndarray:
        """X: the current scene's embeddings (read-only), one row per object."""
        return self._s.memory.scene_x

    @property
    def vocabulary(self) -> tuple[str, ...]:
        """V: known grounded symbols, in the order the learner met them."""
        return self._s.vocabulary

    @property
    def memory(self) -> SupportMemory:
        """S: the support memory (immutable value)."""
        return self._s.memory

    @property
    def delta(self) -> tuple[tuple[Formula, str | None], ...]:
        """Δ: the formulas conjoined in this scene, with the message each came from — each grounded
        against the relations observed when it was conjoined (its spatial atoms replaced by ⊤/⊥)."""
        return self._s.delta

    @property
    def config(self) -> BeliefConfig:
        return self._s.config

    @property
    def tau(self) -> float:
        return self._s.config.tau

    @property
    def relations(self) -> frozenset[str]:
        return self._s.scene.relations

    def rules(self) -> tuple[RuleSource, ...]:
        """The rule blocks (kb/ files, user text), in the order they enter the program; each has a
        ``name`` (for :meth:`add_rules` / :meth:`remove_rules`), an ``origin`` and its ``text``."""
        return self._s.rules

    @property
    def base_weights(self) -> dict[str, float]:
        """w_b: prior weight of every grounded atom p(o)."""
        return dict(self._s.base_weights)

    @property
    def grounded_weights(self) -> dict[str, float]:
        """w_g: the prototype network's probability of every grounded atom p(o)."""
        return dict(self._s.grounded_weights)

    @property
    def prototypes(self) -> Prototypes | None:
        return self._s.prototypes

    @property
    def grounder(self) -> PrototypeGrounder | None:
        """The torch module behind ``nn(grounder, [o]) :: p(o).`` (built on first use: an update
        computes w_g without it)."""
        s = self._s
        if s.prototypes is None:
            return None
        if "grounder" not in s.cache:
            s.cache["grounder"] = PrototypeGrounder.from_prototypes(s.prototypes)
        return s.cache["grounder"]

    @property
    def theory(self) -> Any:
        """The compiled theory (base program + Δ); weights are chosen per query."""
        return self._s.theory

    def atoms(self) -> list[str]:
        """Keys of the grounded atoms p(o), object-major."""
        return list(_atom_keys(self._s.scene.objects, self._s.vocabulary))

    def labels(self) -> dict[str, float]:
        """y_p(o) = CON_{w_b}(p(o) | b) for the current scene (the memory's current entries)."""
        y = self._s.memory.scene_y
        return {atom_key(p, o): float(y[i, j]) for i, o in enumerate(self.objects)
                for j, p in enumerate(self.vocabulary)}

    def weights(self, kind: WeightKind = "grounded") -> dict[str, float]:
        return dict(self._s.weights_of(kind))

    # ---- updates ---------------------------------------------------------------------------------
    def extend_vocabulary(self, symbols: Iterable[str]) -> Belief:
        """Become aware of ``symbols`` (a message used them) without learning anything about them:
        the hypothesis space grows, Δ is unchanged; earlier memory entries get a new symbol's base weight (or 0.5
        under ``new_symbol_label="half"``) and the scene is relabelled from Δ.  Returns
        self; symbols already known and `object` are skipped.  A symbol a rule block defines
        (``blue(o1).``, ``cuboid(X) :- cube(X).``) is derived, never grounded: it is skipped with a
        warning naming the block (remove the block first to ground it)."""
        s = self._s
        new = []
        for p in symbols:
            if p == OBJECT or p in s.vocabulary or p in new:
                continue
            if (p, 1) in s.derived:
                from itl.belief.rules import defining_block

                warnings.warn(f"extend_vocabulary: {p!r} is defined by {defining_block(s.rules, p, 1)}, so it is "
                              "derived, not grounded; skipped (remove that block to ground it)", stacklevel=2)
                continue
            _check_symbol(p, s.derived)
            new.append(p)
        if not new:
            return self
        memory = s.memory
        for p in new:
            memory = memory.with_symbol(p, s.config.new_symbol_weight(p))
        self._s = _relabel(replace(s, vocabulary=s.vocabulary + tuple(new), memory=memory, cache={}),
                           recompile=True)
        return self

    def update(self, formula: Formula, *, source: str | None = None) -> Belief:
        """Update(b, φ) in place (Algorithm 1); returns self.  Raises InconsistentEvidence if Δ ∧ φ
        has no model, naming ``source``; the belief is then unchanged."""
        self._s = _update(self._s, formula, source)
        return self

    def hypothetical(self, formula: Formula, *, source: str | None = None) -> Belief:
        """Update(b, φ) as a new Belief; this one is untouched.  Shares the compiled base program and
        the frozen memory, so it is cheap enough for the dialogue policy."""
        return Belief._wrap(_update(self._s, formula, source))

    def hypotheticals(self, formulas: Iterable[Formula], *, source: str | None = None) -> list[Belief]:
        """``[self.hypothetical(f) for f in formulas]``, the same beliefs bit for bit, with the prototypes and
        grounded weights of all of them computed in one vectorised pass: what a decision asks of the
        answers of its candidate actions."""
        batch = HypotheticalUpdates(self._s, source)
        for f in formulas:
            batch.add(f)
        return batch.beliefs()

    def hypothetical_updates(self, *, source: str | None = None) -> HypotheticalUpdates:
        """A :class:`HypotheticalUpdates` of this belief: ``add`` formulas as they come (each compiled then, in
        that order), then ``beliefs()`` builds them all at once (what :meth:`hypotheticals` does in one go)."""
        return HypotheticalUpdates(self._s, source)

    def new_scene(self, objects: Sequence[str], embeddings: Any, *, relations: Iterable[str | Atom] = ()) -> Belief:
        """A new environment: Δ is reset and the objects replaced; V and S persist (the current scene's
        entries become part of the frozen past).  Returns self."""
        scene = _new_scene(objects, relations)
        x = check_embeddings(embeddings, names=list(scene.objects), dim=self._s.memory.dim)
        s = self._s
        memory = s.memory.start_scene(scene.objects, x, {p: s.config.prior(p) for p in s.vocabulary})
        self._s = _relabel(replace(s, scene=scene, delta=(), memory=memory, cache={}), recompile=True)
        return self

    def set_relations(self, relations: Iterable[str | Atom]) -> Belief:
        """The observed spatial relations changed (an object was moved): later messages are read
        against the new relations; Δ keeps the meaning its formulas had when they were said (they
        were grounded against the relations of that moment).  Objects, V, S and Δ are unchanged.
        Returns self."""
        s = self._s
        scene = _new_scene(s.scene.objects, relations)
        if scene.relations == s.scene.relations:
            return self
        self._s = _relabel(replace(s, scene=scene, cache={}), recompile=True)
        return self

    def set_prior(self, symbol: str, weight: float) -> Belief:
        """Override the base weight of ``symbol`` (known or not yet known); relabels the scene."""
        priors = dict(self._s.config.priors)
        priors[symbol] = weight
        cfg = replace(self._s.config, priors=priors)
        self._s = _relabel(replace(self._s, config=cfg, cache={}), recompile=False)
        return self

    def set_atom_priors(self, priors: Mapping[str, float]) -> Belief:
        """Per-atom base weights for this scene (``{"granny_smith(o3)": 0.62}``, e.g. a detector's scores),
        replacing any earlier per-atom ones; per-symbol priors stay.  Relabels the scene; returns self."""
        for key in priors:
            atom = Atom.from_key(key)
            if len(atom.args) != 1 or str(atom.args[0]) not in self._s.scene.index:
                raise ItlError(f"per-atom prior {key!r}: expected p(o) for an object o of the scene")
        kept = {k: v for k, v in self._s.config.priors.items() if "(" not in k}
        cfg = replace(self._s.config, priors={**kept, **{Atom.from_key(k).key: float(v) for k, v in priors.items()}})
        self._s = _relabel(replace(self._s, config=cfg, cache={}), recompile=False)
        return self

    def add_rules(self, source: str | os.PathLike[str], name: str | None = None) -> Belief:
        """Add ProbLog rules that take part in every query from now on; returns self.

        ``source`` is ProbLog text, a ``Path``, or a ``str`` naming an existing ``.pl`` file.  A block
        with the ``name`` of an existing block replaces it (a re-run notebook cell changes nothing);
        a file's default name is its path, so re-adding a file replaces it too.  Unnamed text is
        appended, except that the exact text of an existing block is not added twice.  Every goal of
        the block must call a predicate the program defines (the vocabulary, ``object/1``, relations,
        rule heads, ProbLog builtins; not checked under ``:- unknown(fail).``).  Errors (syntax,
        undefined predicates with the closest defined names, head variables the body leaves unbound,
        any other ProbLog error, rules that contradict Δ) are one line naming the block and a line
        in it; the belief is then unchanged."""
        from itl.belief.rules import with_rules

        self._s = with_rules(self._s, RuleSource.load(source, name), _relabel)
        return self

    def remove_rules(self, name: str) -> Belief:
        """Remove the rule block called ``name`` (see :meth:`rules`); returns self."""
        from itl.belief.rules import without_rules

        self._s = without_rules(self._s, name, _relabel)
        return self

    # ---- queries ------------------------------------------------------------------------------------
    def marginals(self, kind: WeightKind = "grounded", *, atoms: Sequence[str] | None = None) -> dict[str, float]:
        """CON_w(A | b) for every grounded atom (and every derived atom of the user rules); ``atoms``: only
        these grounded atoms, in this order (the same values without the derived ones: what an entropy
        over some symbols reads)."""
        cache = self._s.cache
        full = cache.get(("marginals", kind))
        if atoms is None:
            if full is None:
                from itl.belief.display import reported_marginals

                full = cache[("marginals", kind)] = reported_marginals(
                    self.atoms(), self._s.theory.marginals(weights=self._s.weights_of(kind)))
            return dict(full)
        return dict(self._marginals_of(kind, self._grounded_atoms(atoms, "marginals")))

    def _grounded_atoms(self, atoms: Sequence[str], what: str) -> tuple[str, ...]:
        """``atoms`` as a tuple, each checked to be a grounded atom of the belief (an error naming the others)."""
        if isinstance(atoms, str):
            raise ItlError(f"{what}(atoms=...) takes a list of atom names, not the string {atoms!r}")
        atoms = atoms if isinstance(atoms, tuple) else tuple(atoms)
        known = _atom_key_set(self._s.scene.objects, self._s.vocabulary)
        if not known.issuperset(atoms):
            missing = [a for a in atoms if a not in known]
            raise ItlError(f"{what} of {', '.join(missing[:5])}: not grounded atoms of the belief "
                           f"(atoms are p(o) for a symbol p of V and an object o of the scene)")
        return atoms

    def _marginals_of(self, kind: WeightKind, atoms: tuple[str, ...]) -> dict[str, float]:
        """:meth:`marginals` of grounded ``atoms`` (unchecked: the belief's own), remembered; not a copy."""
        cache = self._s.cache
        key = ("marginals", kind, atoms)
        got = cache.get(key)
        if got is None:
            got = cache[key] = dict(zip(atoms, self._marginal_values_of(kind, atoms), strict=True))
        return got

    def _marginal_values_of(self, kind: WeightKind, atoms: tuple[str, ...]) -> list[float]:
        """The same as a list in the atoms' order, remembered (what the labels and the entropy read); taken
        from the full marginals when those are already known."""
        cache = self._s.cache
        key = ("marginal-values", kind, atoms)
        got = cache.get(key)
        if got is None:
            full = cache.get(("marginals", kind))
            got = cache[key] = ([full[a] for a in atoms] if full is not None else
                                self._s.theory.marginal_values(self._s.weights_of(kind), atoms))
        return got

    def query_memo(self, key: Any, value: Any = None) -> Any:
        """A value derived from this belief as it is now, remembered under ``key`` (a hashable tuple
        naming the query): with ``value`` stores it, without returns it or None.  Forgotten on any
        change, like the belief's own query cache."""
        if value is None:
            return self._s.cache.get(key)
        self._s.cache[key] = value
        return value

    def con(self, formula: Formula | str, kind: WeightKind = "grounded") -> float:
        """CON_w(φ | b) = WMC(φ ∧ Δ) / WMC(Δ) of a ground formula or ground ProbLog text
        (``"cuboid(o1)"``, ``"\\+ red(o1), cube(o2)"``).  A predicate the learner does not know (not in V,
        not defined by the rules, not an observed relation) is an error naming it."""
        from itl.belief.query import belief_formula

        return self._con(belief_formula(self, formula), kind)

    def _con(self, formula: Formula, kind: WeightKind = "grounded") -> float:
        f = self._prepare(formula)
        if isinstance(f, Top):
            return 1.0
        if isinstance(f, Bottom):
            return 0.0
        return float(self._s.theory.probability(f, weights=self._s.weights_of(kind)))

    def refinement(self, kind: WeightKind = "grounded") -> Refinement:
        """CON_w of a growing conjunction: ``belief.refinement().conjoin(φ1).conjoin(φ2).probability`` =
        ``belief.con(φ1 ∧ φ2)``, each step one apply on the previous step's circuit instead of compiling
        the whole conjunction again (what a depth-first search over partial assignments needs)."""
        return Refinement(self, self._s.theory.refinement(weights=self._s.weights_of(kind)), ())

    def query(self, query: str, evidence: str | Mapping[str, bool] | Sequence[Any] | Formula | None = None,
              kind: WeightKind = "grounded") -> Any:
        """A ProbLog query on the belief: a ground goal (``"cuboid(o1)"``, ``"\\+ red(o1), cube(o2)"``,
        ``"s"``) gives CON_w(goal | b, evidence); a goal with variables (``"cube(X)"``) a pandas
        DataFrame, one row per instance ProbLog derives.  ``evidence``: ground ProbLog text, a dict
        ``{"red(o1)": True}``, a list of (atom, bool) pairs ``[("red(o1)", True)]`` or a list of atoms
        (each observed true); it conditions this query only (Δ is unchanged).

        Arguments: an atom of the vocabulary or an observed relation takes objects of the scene; an
        atom of a rule-defined predicate also takes numbers and any constant the rules mention
        (``size(o1,big)``, ``n(2)``), so every atom of :meth:`marginals` can be asked.  Any other
        argument (``red(o9)``, ``size(o9,big)``) is an error naming the scene's objects."""
        from itl.belief.query import query_belief

        return query_belief(self, query, evidence, kind)

    def explain(self, atom: str, kind: WeightKind = "grounded") -> Any:
        """Why the belief holds what it holds about ``atom``: the messages of Δ and the rules that
        force or constrain it, its base and grounded weights, marginals, MAP value, and — when MAP
        and the thresholded marginal disagree — the joint assignments that decide it."""
        from itl.belief.explain import explain

        s = self._s
        return explain(self, atom, kind, base_theory=lambda: _make_theory(s.scene, s.vocabulary, s.rules,
                                                                          s.base_weights, s.derived))

    def map_assignment(self, kind: WeightKind = "grounded", given: Formula | str | None = None) -> dict[str, bool]:
        """MAP_w(b): the most probable complete assignment of the grounded atoms given Δ (MPE); with
        ``given``, of Δ ∧ given — a hypothetical condition (e.g. the instruction's Φ(t); a ground Formula
        or ProbLog text) that is not stored.

        Ties: see :data:`itl.belief.mpe.TIE_RULE` (false first, object-major)."""
        if given is not None and not isinstance(given, Formula | str):
            self._given(given, "map_assignment")  # the error naming the operation (before it is a cache key)
        key = ("mpe", kind, given)
        cache = self._s.cache
        if key not in cache:
            theory = self._s.theory if given is None else self._given(given, "map_assignment")
            cache[key] = canonical_mpe(theory, self.weights(kind), self.atoms())
        return dict(cache[key])

    def mpe(self, kind: WeightKind = "grounded", given: Formula | str | None = None) -> MpeWorld:
        """The most probable explanation (ProbLog's MPE; here also called MAP_w(b)) as a
        :class:`~itl.belief.mpe.MpeWorld`: the assignment of the grounded atoms (equal to
        :meth:`map_assignment`, same tie rule), the rules' own probabilistic facts (``facts``), the truth
        of every derived atom of the user rules in that world (``derived``), its joint probability
        P(world, Δ) (``probability``, what ``problog mpe`` prints for :meth:`to_problog`'s program) and
        the conditional P(world | Δ) (``conditional``).  ``given``: a hypothetical condition (a ground
        Formula or ProbLog text such as ``"red(o1)"``), not stored: the MPE of Δ ∧ given."""
        theory = self._s.theory if given is None else self._given(given, "mpe")
        return mpe_world(theory, self.weights(kind), self.atoms())

    def map_model(self, kind: WeightKind = "grounded", given: Formula | None = None) -> Any:
        """The MAP assignment as an :class:`itl.logic.model.Model` (with the observed relations and
        the derived atoms of the user rules evaluated in it)."""
        from itl.logic.model import Model

        true = [a for a, v in self.map_assignment(kind, given).items() if v]
        true += sorted(self._s.scene.relations)
        true += self._derived_in_map(kind, given)
        return Model.from_atoms(self.objects, true)

    def _given(self, formula: Formula | str, operation: str = "map_assignment") -> Any:
        """The theory Δ ∧ formula (ground, over known symbols; a Formula or ProbLog text), for hypothetical
        queries; errors name ``operation``'s ``given=``."""
        what = f"{operation}(given=...)"
        if isinstance(formula, str):
            from itl.belief.query import belief_formula

            formula = belief_formula(self, formula, what)
        elif isinstance(formula, RefExpr | Quantified) or not isinstance(formula, Formula):
            raise ItlError(f"{what} takes a ground formula or ground ProbLog text (\"red(o1), \\+ cube(o2)\"), "
                           f"got {type(formula).__name__}")
        f, new = _prepare(self._s, formula)
        if new:
            raise ItlError(f"hypothetical condition uses unknown symbols {', '.join(new)}; extend the vocabulary first")
        if isinstance(f, Bottom):
            raise InconsistentEvidence("the hypothetical condition is false in the observed scene", culprit=formula)
        return self._s.theory if isinstance(f, Top) else self._s.theory.conjoin(f, source="hypothetical condition")

    def _derived_in_map(self, kind: WeightKind, given: Formula | None = None) -> list[str]:
        """Derived atoms true in the MAP world: condition Δ on the world, read their (0/1) marginals."""
        queries = [q for q in self._s.theory.queries if "(" in q and q.count(",") <= 1]
        if not queries:
            return []
        from itl.logic.formula import conj

        world = conj(*(Atom.from_key(a) if v else ~Atom.from_key(a)
                       for a, v in self.map_assignment(kind, given).items()))
        marg = self._s.theory.conjoin(world).marginals(weights=self.weights(kind))
        return [q for q in queries if marg.get(q, 0.0) > 0.5]

    def referents(self, ref: RefExpr, kind: WeightKind = "grounded") -> frozenset[frozenset[str]]:
        """The referent of ``ref`` in the MAP model (a set of object sets; empty on failure)."""
        from itl.logic.semantics import referents

        return referents(ref, self.map_model(kind))

    def predict_referent(self, ref: RefExpr, kind: WeightKind = "grounded") -> frozenset[str]:
        """The designation the learner commits to: its referent of ``ref`` in the MAP model.

        When the quantifier admits several sets (a, exactly n, at least n, ...) the set whose members
        have the largest summed posterior CON_w(φ[x/o] | b) is chosen (ties, see docs/method.md
        (Decisions and ties): the set whose sorted scene positions come first); on referential failure
        the empty set."""
        from itl.ties import best

        sets = self.referents(ref, kind)
        if len(sets) <= 1:
            return next(iter(sets), frozenset())
        score = self.posteriors_of(ref, kind)
        order = self._s.scene.index
        ordered = sorted(sets, key=lambda s: sorted(order[o] for o in s))
        return best(ordered, lambda s: sum(score[o] for o in sorted(s, key=order.__getitem__)),
                    context="belief: summed posterior over r's referent sets")

    def posteriors_of(self, ref: RefExpr, kind: WeightKind = "grounded") -> dict[str, float]:
        """CON_w(φ[x/o] | b) for every object o: how likely each object satisfies the restrictor."""
        from itl.logic.propositional import instantiate_ref

        return {o: self._con(instantiate_ref(ref, o, self.objects), kind) for o in self.objects}

    def entropy(self, kind: WeightKind = "grounded", *, atoms: Sequence[str] | None = None) -> float:
        """H[b] = Σ_A H(CON_w(A | b)) over the grounded atoms, in nats; ``atoms``: over these grounded atoms
        only, summed in this order (an entropy over some symbols)."""
        atoms = (_atom_keys(self._s.scene.objects, self._s.vocabulary) if atoms is None
                 else self._grounded_atoms(atoms, "entropy"))
        values = self._marginal_values_of(kind, atoms)
        return float(np.add.reduce(binary_entropy(np.array(values, dtype=np.float64)), axis=None))  # = .sum()

    # ---- the program as text --------------------------------------------------------------------
    def program(self, *, resolved: bool = False, kind: WeightKind = "grounded") -> str:
        """The full ProbLog text of the belief.  ``resolved=False`` shows the grounded atoms as neural
        facts ``nn(grounder, [o]) :: p(o).`` — DeepProbLog notation for display (a comment says so; no
        engine here runs it); ``resolved=True`` gives the numeric weights (w_g, or w_b with
        ``kind="base"``) and a ``query/1`` per atom of :meth:`marginals`: the exact program the
        engine compiles, runnable by ``problog`` and ``itl infer`` (see :meth:`to_problog`)."""
        from itl.belief.export import belief_program

        return belief_program(self, resolved=resolved, kind=kind)

    def to_problog(self, path: str | os.PathLike[str] | None = None, kind: WeightKind = "grounded") -> str:
        """A self-contained ProbLog program of the belief (resolved weights, kb/ and user rules, Δ as
        evidence, ``query/1`` per atom): ``problog FILE`` and ``itl infer FILE`` print
        :meth:`marginals` (to 1e-9).  Written atomically to ``path`` when given; returns the text."""
        from itl.belief.export import to_problog

        return to_problog(self, path, kind)

    def to_frame(self, what: str = "marginals") -> Any:
        """pandas views: ``"marginals"`` (object, symbol, w_b, w_g, CON under both, MAP), ``"memory"``
        (the support memory: one row per entry), ``"prototypes"`` (z⁺/z⁻ per symbol and dimension)."""
        from itl.belief.display import belief_frame

        return belief_frame(self, what)

    def to_dot(self) -> str:
        """The compiled circuit of Δ as Graphviz DOT text (see :meth:`itl.reasoning.Theory.to_dot`)."""
        return self._s.theory.to_dot()

    def _repr_html_(self) -> str:
        from itl.belief.display import belief_html

        return belief_html(self)

    # ---- persistence ------------------------------------------------------------------------------
    def save(self, path: str | os.PathLike[str], *, scene: bool = True) -> None:
        """Atomically write the lifelong memory (vocabulary, support, priors, τ) and, unless
        ``scene=False``, the current scene (objects, relations, Δ, rules) as JSON."""
        save_belief(self, path, scene=scene)

    @classmethod
    def load(cls, path: str | os.PathLike[str], objects: Sequence[str] | None = None, embeddings: Any = None,
             *, relations: Iterable[str | Atom] = (), rules: Iterable[str | os.PathLike[str]] = ()) -> Belief:
        """Restore a saved belief.  With ``objects``/``embeddings`` the saved memory continues in that
        new scene; without them the saved scene (and its Δ) is restored exactly."""
        saved = read_belief(path)
        if objects is not None:  # continue the lifelong memory in a new scene
            if embeddings is None:
                raise ItlError("load: objects given without embeddings")
            return cls(objects, embeddings, relations=relations, rules=rules, memory=saved.memory,
                       config=saved.config)
        if saved.scene is None:
            raise MemoryFileError(path, "holds no scene; pass objects and embeddings to continue in a new scene")
        sc = saved.scene
        return _restore_scene(saved.memory, saved.config, sc.relations,
                              [*sc.rules, *(RuleSource.load(r) for r in rules)], sc.delta, path)

    def delta_formula(self) -> Formula:
        """Δ as one ground formula over the grounded atoms (observed atoms substituted): what the
        brute-force oracle enumerates to check the engine."""
        from itl.logic.formula import conj

        return conj(*(self._prepare(f) for f, _ in self._s.delta))

    # ---- internals -----------------------------------------------------------------------------------
    def _prepare(self, formula: Formula) -> Formula:
        return _prepare(self._s, formula)[0]

    def __repr__(self) -> str:
        return (f"Belief(objects={list(self.objects)}, vocabulary={list(self.vocabulary)}, "
                f"|Δ|={len(self.delta)}, |S|={len(self.memory)}, tau={self.tau})")


class Refinement:
    """CON_w(φ1 ∧ … ∧ φk | b) built one conjunct at a time (see :meth:`Belief.refinement`); the formulas
    are validated and their observed atoms substituted as :meth:`Belief.con` does."""

    __slots__ = ("_belief", "_chain", "formulas", "_prepared")

    def __init__(self, belief: Belief, chain: Any, formulas: tuple[Formula, ...],
                 prepared: dict[int, tuple[Formula, Formula]] | None = None):
        self._belief, self._chain, self.formulas = belief, chain, formulas
        # a search conjoins the same few literals on many branches: prepare each once (by identity; the
        # memo holds the formula, so its id is not reused while the entry lives)
        self._prepared = {} if prepared is None else prepared

    @property
    def probability(self) -> float:
        return 0.0 if self._chain is None else float(self._chain.probability)

    @property
    def excluded(self) -> bool:
        """Whether the probability is known to be 0 without a WMC pass (a false circuit, or a formula that is
        false in the scene); under weights with a zero literal weight, whether it is 0.  A chain that is
        not excluded may still have probability 0 through an underflowing exponent, which reading
        :attr:`probability` at its end decides (its extensions underflow too)."""
        return self._chain is None or self._chain.excluded

    def conjoin(self, formula: Formula) -> Refinement:
        formulas = (*self.formulas, formula)
        if self._chain is None:
            return Refinement(self._belief, None, formulas, self._prepared)
        hit = self._prepared.get(id(formula))
        if hit is None or hit[0] is not formula:
            hit = self._prepared[id(formula)] = (formula, self._belief._prepare(formula))
        f = hit[1]
        if isinstance(f, Bottom):
            return Refinement(self._belief, None, formulas, self._prepared)
        chain = self._chain if isinstance(f, Top) else self._chain.conjoin(f)
        return Refinement(self._belief, chain, formulas, self._prepared)


# ---- pure transition functions ---------------------------------------------------------------------

def _check_symbol(symbol: str, derived: frozenset[tuple[str, int]]) -> None:
    if not isinstance(symbol, str) or not symbol or not symbol[0].islower() or not symbol.replace("_", "a").isalnum():
        raise ItlError(f"{symbol!r} is not a valid predicate symbol (lowercase letter, then letters/digits/_)")
    if symbol == OBJECT:
        raise ItlError(f"'{OBJECT}' is true of every object; it is not a symbol to ground")
    if (symbol, 1) in derived:
        raise ItlError(f"{symbol!r} is defined by a user rule; it is derived, not grounded")


def _new_scene(objects: Sequence[str], relations: Iterable[str | Atom]) -> _Scene:
    objs = tuple(objects)
    if not objs:
        raise SceneDescriptionError("empty scene: a belief needs at least one object")
    for o in objs:
        if not isinstance(o, str) or not o or not o[0].islower() or not o.replace("_", "a").isalnum():
            raise SceneDescriptionError(f"{o!r} is not a valid object id (lowercase letter, then letters/digits/_)")
    if len(set(objs)) != len(objs):
        dup = next(o for i, o in enumerate(objs) if o in objs[:i])
        raise SceneDescriptionError(f"object {dup!r} is listed twice")
    if hasattr(relations, "binary") and hasattr(relations, "objects"):  # an itl.logic.model.Model
        relations = [atom_key(r, a, b) for r, ext in relations.binary.items() for a, b in sorted(ext)]
    rels = set()
    for r in relations:
        atom = r if isinstance(r, Atom) else Atom.from_key(str(r))
        if len(atom.args) != 2:
            raise ArityError(f"observed relation {atom.key} must have two arguments")
        for t in atom.args:
            if str(t) not in objs:
                raise SceneDescriptionError(f"relation {atom.key}: {str(t)!r} is not an object of the scene")
        rels.add(atom.key)
    return _Scene(objs, frozenset(rels), {o: i for i, o in enumerate(objs)})


def _prepare(s: _Snapshot, formula: Formula) -> tuple[Formula, list[str]]:
    """Validate a ground formula against the scene, substitute the observed atoms; return it with the
    new symbols it introduces (in order of first occurrence).  Remembered per scene when no rule block
    takes part (the rules' constants and derived atoms would make it depend on more than the scene and V)."""
    if s.rules or not isinstance(formula, Formula) or isinstance(formula, Quantified):
        return _prepare_now(s, formula)
    memo = s.scene.prepared
    key = (formula, s.vocabulary)
    hit = memo.get(key)
    if hit is None:
        f, new = _prepare_now(s, formula)
        if len(memo) >= _PREPARED_LIMIT:
            memo.clear()
        hit = memo[key] = (f, tuple(new))
    return hit[0], list(hit[1])


_PREPARED_LIMIT = 4096


def _prepare_now(s: _Snapshot, formula: Formula) -> tuple[Formula, list[str]]:
    if isinstance(formula, RefExpr | Quantified) or not isinstance(formula, Formula):
        raise ItlError("a belief is updated with a ground formula (run the semantic analysis on the "
                       f"message first), got {type(formula).__name__}")
    new: list[str] = []
    index = s.scene.index
    for a in dict.fromkeys(formula.atoms()):  # each atom once, in order of first occurrence
        for t in a.args:
            if isinstance(t, Var):
                raise ItlError(f"formula is not ground: {a.key} has the variable {t}")
            if str(t) not in index and not _rule_constant(s, a, str(t)):
                rules = " nor a constant of the rules" if (a.pred, len(a.args)) in s.derived else ""
                raise SceneDescriptionError(f"{a.key}: {str(t)!r} is not an object of the scene "
                                 f"(objects: {', '.join(s.scene.objects)}){rules}")
        if a.pred == OBJECT:
            if len(a.args) != 1:
                raise ArityError(f"predicate '{OBJECT}' is unary but is used with {len(a.args)} arguments")
            continue
        arity = len(a.args)
        if (a.pred, arity) in s.derived:
            continue
        other = {ar for p, ar in s.derived if p == a.pred}
        if other:
            raise ArityError(f"predicate '{a.pred}' is defined by the rules with arity {min(other)}, used with {arity}")
        if arity == 1:
            if a.pred not in s.vocabulary and a.pred not in new:
                if any(a.pred == r.partition("(")[0] for r in s.scene.relations):
                    raise ArityError(f"predicate '{a.pred}' is an observed relation but is used with 1 argument")
                _check_symbol(a.pred, s.derived)
                new.append(a.pred)
        elif arity == 2:
            if a.pred in s.vocabulary or a.pred in new:
                raise ArityError(f"predicate '{a.pred}' is a property but is used with 2 arguments")
        else:
            raise ArityError(f"predicate '{a.pred}' has {arity} arguments; only 1 or 2 are supported")

    def known(atom: Atom) -> bool | None:
        if atom.pred == OBJECT:
            return True
        if len(atom.args) == 2 and (atom.pred, 2) not in s.derived:
            return atom.key in s.scene.relations
        return None

    return condition(formula, known), new


def _rule_constant(s: _Snapshot, atom: Atom, value: str) -> bool:
    """Whether ``value``, an argument of ``atom`` that is no object of the scene, is still a constant of
    the program: only atoms of rule-defined predicates take such arguments — a number, a constant the
    rules mention (``size(o1,big)``), or any argument of a derived atom the belief reports."""
    from itl.belief.rule_check import is_number, rule_constants

    if (atom.pred, len(atom.args)) not in s.derived:
        return False
    if is_number(value) or value in rule_constants(s.rules):
        return True
    return s.theory is not None and atom.key in s.theory.queries


def _update(s: _Snapshot, formula: Formula, source: str | None) -> _Snapshot:
    batch = HypotheticalUpdates(s, source)
    batch.add(formula)
    return batch.snapshots()[0]


class HypotheticalUpdates:
    """Updates of one snapshot by formulas each on its own (a decision's possible answers, not a sequence), in
    two steps: :meth:`add` compiles Δ ∧ φ and takes the scene's labels at once, :meth:`snapshots` then runs
    steps 3–4 of all of them in one vectorised pass (:func:`_ground`).  Each result is, bit for bit, the
    update alone, and the circuit work happens in the order of the :meth:`add` calls, as one by one."""

    def __init__(self, s: _Snapshot, source: str | None):
        self._s, self._source = s, source
        self._done: list[_Snapshot | None] = []
        self._pending: list[tuple[int, _Snapshot, np.ndarray]] = []

    def add(self, formula: Formula) -> int:
        """Δ ∧ ``formula`` and its labels now (an error names the formula's source, as the update alone);
        returns the update's position among the results."""
        s, source = self._s, self._source
        f, new = _prepare(s, formula)
        if isinstance(f, Bottom):
            label = f" from {source!r}" if source else ""
            raise InconsistentEvidence(f"the formula{label} is false in the observed scene", culprit=source or formula)
        if new:  # a new theory, which the others do not share: complete at once
            memory = s.memory
            for p in new:
                memory = memory.with_symbol(p, s.config.new_symbol_weight(p))
            grown = replace(s, vocabulary=s.vocabulary + tuple(new), memory=memory, delta=s.delta + ((f, source),),
                            cache={})
            self._done.append(_relabel(grown, recompile=True))
            return len(self._done) - 1
        # Δ stores the formula grounded against the relations observed *now* (relations are fluents: a
        # later move must not change what an earlier message meant)
        item = _Snapshot(s.config, s.scene, s.vocabulary, s.rules, s.derived, s.delta + ((f, source),), s.theory,
                         s.memory, s.prototypes, s.base_weights, s.grounded_weights, {})
        item = _with_theory(item, recompile=False, conjoin=f, base=s.base_weights)
        self._pending.append((len(self._done), item, _labels(item)))
        self._done.append(None)
        return len(self._done) - 1

    def snapshots(self) -> list[_Snapshot]:
        """The updated snapshots, in the order added."""
        if self._pending:
            pending, self._pending = self._pending, []
            for (i, _, _), snap in zip(pending, _ground([(item, y) for _, item, y in pending]), strict=True):
                self._done[i] = snap
        return list(self._done)  # type: ignore[arg-type]

    def beliefs(self) -> list[Belief]:
        """The updated beliefs, in the order added (the ones added since the last call are built now)."""
        return [Belief._wrap(s) for s in self.snapshots()]


def _relabel(s: _Snapshot, *, recompile: bool, conjoin: Formula | None = None,
             base: dict[str, float] | None = None) -> _Snapshot:
    """Steps 2–4 of Algorithm 1 on a snapshot whose Δ (and possibly V) has just changed.  ``base``: the
    base weights when the caller knows they are unchanged (same scene, V and priors; an update that
    adds no symbol), so that a hypothetical update does not rebuild them."""
    s = _with_theory(s, recompile=recompile, conjoin=conjoin, base=base)
    return _ground([(s, _labels(s))])[0]


def _with_theory(s: _Snapshot, *, recompile: bool, conjoin: Formula | None, base: dict[str, float] | None
                 ) -> _Snapshot:
    """``s`` with the theory of its Δ (compiled anew, or the current one ∧ ``conjoin``) and its base weights."""
    if base is None:
        base = {atom_key(p, o): s.config.prior(p, o) for o in s.scene.objects for p in s.vocabulary}
    if recompile or s.theory is None:
        prepared = [(g, src) for f, src in s.delta for g in [_prepare(s, f)[0]] if not isinstance(g, Top)]
        theory = _make_theory(s.scene, s.vocabulary, s.rules, base, s.derived,
                              _fitted_order(s, [g for g, _ in prepared]))
        for g, src in prepared:
            theory = _conjoin(theory, g, src)
    else:
        theory = s.theory
        if conjoin is not None and not isinstance(conjoin, Top):
            theory = _refitted(theory, [f for f, _ in s.delta])  # s.delta ends with ``conjoin``
            theory = _conjoin(theory, conjoin, s.delta[-1][1] if s.delta else None)
    # (the constructor, not dataclasses.replace: this runs for every hypothetical update of a decision)
    return _Snapshot(s.config, s.scene, s.vocabulary, s.rules, s.derived, s.delta, theory, s.memory, s.prototypes,
                     base, s.grounded_weights, {})


def _labels(s: _Snapshot) -> np.ndarray:
    """Step 2: the scene's labels, CON under the *base* weights, as an (n, |V|) array."""
    objects, vocab = s.scene.objects, s.vocabulary
    if not vocab:
        return np.zeros((len(objects), 0))
    y = np.array(s.theory.marginal_values(s.base_weights, _atom_keys(objects, vocab)), dtype=np.float64)
    return y.reshape(len(objects), len(vocab))


@single_threaded()
def _ground(items: Sequence[tuple[_Snapshot, np.ndarray]]) -> list[_Snapshot]:
    """Steps 2–4 from the labels of each snapshot, for snapshots that differ in Δ (and so in their theory and
    labels) only: the labels replace the scene's entries, then the prototypes and grounded weights of all of
    them in one vectorised pass (:func:`prototypes_of_labels`, :func:`ground_scenes`), each bit for bit
    what it would be alone."""
    s = items[0][0]
    y = np.stack([labels for _, labels in items])
    # (the engine's marginals are probabilities already: the clip is for anything else)
    if not (np.minimum.reduce(y, axis=None, initial=0.0) >= 0.0 and np.maximum.reduce(y, axis=None, initial=1.0) <= 1.0):
        y = np.clip(y, 0.0, 1.0)
    vocab = s.vocabulary
    if not vocab:
        return [_Snapshot(t.config, t.scene, t.vocabulary, t.rules, t.derived, t.delta, t.theory,
                          t.memory.with_scene_labels(y[h]), None, t.base_weights, {}, {})
                for h, (t, _) in enumerate(items)]
    # steps 3–4: prototypes from the whole memory, grounded weights for the scene
    stack = prototypes_of_labels(s.memory, y, s.config.tau, s.config.fallback, draw=len(s.delta))
    wg = ground_scenes(stack.positive, stack.negative, *_scene_rows(s.memory))
    keys = _atom_keys(s.scene.objects, vocab)
    return [_Snapshot(t.config, t.scene, t.vocabulary, t.rules, t.derived, t.delta, t.theory,
                      t.memory.with_scene_labels(y[h]), stack[h], t.base_weights,
                      WeightVector.from_array(keys, wg[h]), {})
            for h, (t, _) in enumerate(items)]


@functools.lru_cache(maxsize=64)
def _atom_keys(objects: tuple[str, ...], vocabulary: tuple[str, ...]) -> tuple[str, ...]:
    """Keys of the grounded atoms p(o), object-major (asked for on every update and query)."""
    return tuple(atom_key(p, o) for o in objects for p in vocabulary)


@functools.lru_cache(maxsize=64)
def _atom_key_set(objects: tuple[str, ...], vocabulary: tuple[str, ...]) -> frozenset[str]:
    return frozenset(_atom_keys(objects, vocabulary))


@single_threaded()
def _scene_rows(memory: SupportMemory) -> tuple[Any, Any]:
    """The scene embeddings' side of the network's cosines (rescaled rows, their norms as numpy), once per
    scene (the memory's cache is kept while only the scene's labels change)."""
    key = "cosine-rows"
    rows = memory._cache.get(key)
    if rows is None:
        x, xn = cosine_rows(torch.from_numpy(np.array(memory.scene_x, dtype=np.float64)))
        rows = memory._cache[key] = (x, xn.numpy())
    return rows


def _conjoin(theory: Any, f: Formula, source: str | None) -> Any:
    try:
        return theory.conjoin(f, source=source, checked=True)  # _prepare checked every atom: no variable
    except InconsistentEvidence as exc:
        if source and source not in str(exc):
            raise InconsistentEvidence(f"{exc} (message: {source!r})", culprit=source) from exc
        raise


def _restore_scene(memory: SupportMemory, cfg: BeliefConfig, relations: Sequence[str], rules: Sequence[RuleSource],
                   delta: Sequence[tuple[Formula, str | None]], path: Any) -> Belief:
    """Rebuild a saved scene exactly: the memory's past stays frozen, the scene's Δ is replayed."""
    from itl.belief.rules import name_blocks

    scene = _new_scene(memory.scene_objects, relations)
    rules = name_blocks(rules)
    derived = frozenset(rule_heads(rules))
    snap = _Snapshot(cfg, scene, tuple(memory.symbols), tuple(rules), derived, tuple(delta), None, memory,
                     None, {}, {})
    try:
        snap = _relabel(snap, recompile=True)
    except ItlError as exc:
        raise MemoryFileError(path, f"saved scene cannot be restored: {exc}") from None
    return Belief._wrap(replace(snap, cache={}))


__all__ = ["Belief", "BeliefConfig", "DEFAULT_TAU"]
