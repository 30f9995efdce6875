"""Learner agents as sets of switches (docs/method.md, Agents) and the one agent class that plays any protocol.

An :class:`AgentSpec` names what differs between π_sem, π_base, π_mix1, π_mix2 and π_corr:
- ``grounding``: what Update stores from the teacher's answers — ``"sem"`` ξ_sem, ``"base"`` ξ_base,
  ``"corrections-only"`` ξ_sem of corrections only (nothing from answers to "Show me" or questions);
- ``decision``: the analysis of hypothetical answers inside the expected information gain (docs/method.md, Dialogue), or
  None for an agent that takes no decisions (π_corr);
- ``asks_questions``: whether the agent may ask (a protocol may allow none);
- ``correction_coherence``: corrections analysed with the coherence conjunct (True), without it
  (False), or not at all (None: the agent has no analysis of corrections);
- ``head_only``: every referential expression the teacher says is read without its prepositional
  phrases (:func:`itl.analysis.head.head_only`, the NAACL 2022 baseline π_head: "the one red cube to the
  left of every dotted cylinder" read as "the one red cube").  Such a misreading can be false in the
  scene, so a head-only agent's Δ can become contradictory: a message whose analysis contradicts Δ is
  then not stored (the belief stays exactly as it was; ``Agent.rejected`` counts them), the MAP
  referent is taken without Φ(t) if Φ(t) itself contradicts Δ, and if that MAP model has no referent
  the agent points at the object most likely to satisfy φ.

:class:`Agent` answers "Show me r." with the referent of r in its MAP model M̂ of Δ ∧ Φ(t) under the
grounded weights — the belief's MAP with its tie rule — and updates with the analysis its switches
select.  Two readings of the protocol (docs/method.md, Readings) shape this for every agent alike:
- ``task_theory``: ``"stored"`` (the thesis, Algorithm 2 line 4) runs Update(b, Φ(t)) when the task
  starts, so Φ(t) enters Δ *and* relabels the support memory; ``"hypothetical"`` only conjoins Φ(t) to
  select M̂ (:meth:`Belief.map_model` with ``given``) and stores nothing;
- ``a_referent`` (told by the environment with the task): under ``"set"`` the answer to "Show me a φ."
  points at every satisfier of φ in M̂; under ``"member"`` at the one with the highest posterior of φ.
"Move r1 <rel> r2." and "Put r inside the basket." are played by a
:class:`~itl.interaction.rearrangement.RearrangementSession` (questions through the pluggable
``question_policy``, the plan from M̂, ζ after corrections).
A truthful teacher never makes Δ inconsistent: every stored Φ(t) and answer is true in the ground truth.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

from itl.analysis.head import without_pps
from itl.analysis.readings import check_a_referent, check_task_theory
from itl.analysis.reference import xi
from itl.analysis.task import task_theory
from itl.belief import DEFAULT_TAU
from itl.belief.state import Belief
from itl.errors import InconsistentEvidence, ItlError
from itl.grounding.fallback import SupportFallback
from itl.interaction.rearrangement import QuestionPolicy, RearrangementSession, never_ask
from itl.language.messages import (
    ClarificationQuestion,
    Correct,
    ExplorationQuestion,
    Message,
    Move,
    PointAnswer,
    Put,
    ShowMe,
    render,
)
from itl.logic.formula import RefExpr, content_symbols
from itl.logic.propositional import instantiate_ref
from itl.logic.semantics import candidates, count_referents, referents
from itl.ties import best

Grounding = Literal["sem", "base", "corrections-only"]
Analysis = Literal["sem", "base"]


@dataclass(frozen=True)
class AgentSpec:
    """One agent = one combination of switches (docs/method.md, Agents)."""

    name: str
    grounding: Grounding
    decision: Analysis | None
    asks_questions: bool
    correction_coherence: bool | None
    head_only: bool = False

    def __post_init__(self) -> None:
        if self.grounding not in ("sem", "base", "corrections-only"):
            raise ItlError(f"agent {self.name}: grounding must be sem, base or corrections-only, not {self.grounding!r}")
        if self.decision not in ("sem", "base", None):
            raise ItlError(f"agent {self.name}: decision must be sem, base or None, not {self.decision!r}")

    @property
    def stores_answers(self) -> bool:
        """Whether answers to "Show me r." and to questions enter Δ."""
        return self.grounding != "corrections-only"

    @property
    def semantic(self) -> bool:
        """Whether stored references are analysed with ξ_sem (FSA) rather than ξ_base."""
        return self.grounding != "base"


PRESETS: dict[str, AgentSpec] = {
    "sem": AgentSpec("sem", "sem", "sem", True, True),
    "base": AgentSpec("base", "base", "base", True, True),
    "mix1": AgentSpec("mix1", "base", "sem", True, None),
    "mix2": AgentSpec("mix2", "sem", "base", True, None),
    "corr": AgentSpec("corr", "corrections-only", None, False, True),
    "head": AgentSpec("head", "sem", "sem", True, True, head_only=True),
}


def agent_spec(name: str) -> AgentSpec:
    """A named preset (sem, base, mix1, mix2, corr, head)."""
    if name not in PRESETS:
        raise ItlError(f"unknown agent {name!r}; expected one of {', '.join(PRESETS)}")
    return PRESETS[name]


@dataclass
class Agent:
    """A learner with a lifelong belief, behaving as its switches say (and the protocol's readings)."""

    spec: AgentSpec
    tau: float = DEFAULT_TAU
    priors: Mapping[str, float] = field(default_factory=dict)
    belief: Belief | None = None
    updates: int = 0
    rejected: int = 0  # messages a head-only agent could not store: their misreading contradicted Δ
    instruction: Message | None = None
    task_theory: str = "stored"
    a_referent: str = "set"  # what "Show me a φ." asks for; each task's ``info["a_referent"]`` overrides it
    fallback: SupportFallback = field(default_factory=SupportFallback)
    dialogue: Any = None  # an itl.dialogue.learner.DialogueLearner: asks questions before acting
    question_policy: QuestionPolicy = never_ask  # rearrangement: "Before that, show me r." or act (None)
    session: RearrangementSession | None = None  # the current rearrangement task, if any
    instruction_text: str | None = None
    _stored: RefExpr | None = field(default=None, repr=False)  # the r whose Φ(t) is in this scene's Δ

    def __post_init__(self) -> None:
        check_task_theory(self.task_theory)
        check_a_referent(self.a_referent)

    @classmethod
    def make(cls, name: str, tau: float = DEFAULT_TAU, priors: Mapping[str, float] | None = None,
             task_theory: str = "stored", a_referent: str = "set", fallback: SupportFallback | None = None,
             question_policy: QuestionPolicy = never_ask) -> Agent:
        return cls(agent_spec(name), tau, dict(priors or {}), task_theory=task_theory, a_referent=a_referent,
                   fallback=fallback or SupportFallback(), question_policy=question_policy)

    @property
    def name(self) -> str:
        return self.spec.name

    # ---- the scene ---------------------------------------------------------------------------------
    def start_scene(self, percept: Any) -> None:
        """A new environment (``percept``: objects, embeddings, relations or relation_atoms()): Δ resets,
        vocabulary and support memory persist."""
        relations = percept.relations if hasattr(percept, "relations") else percept.relation_atoms()
        if self.belief is None:
            self.belief = Belief(percept.objects, percept.embeddings, tau=self.tau, priors=dict(self.priors),
                                 relations=relations, support_fallback=self.fallback.rule,
                                 fallback_seed=self.fallback.seed)
        else:
            self.belief.new_scene(percept.objects, percept.embeddings, relations=relations)
        priors = dict(getattr(percept, "priors", None) or {})  # a detector's per-atom scores (fruit)
        if priors or any("(" in k for k in self.belief.config.priors):  # this scene's, not the last one's
            self.belief.set_atom_priors(priors)
        self._stored = None

    def _require(self) -> Belief:
        if self.belief is None:
            raise RuntimeError(f"agent {self.name}: start_scene() first")
        return self.belief

    # ---- playing through a ConversationEnv ---------------------------------------------------------
    def begin(self, instruction: Message, info: Mapping[str, Any], source: str | None = None) -> None:
        """A task starts: a new scene resets Δ; the instruction (and the task's reading of `a`) is
        remembered; under ``task_theory="stored"`` Update(b, Φ(t)) runs (``source``: the instruction's
        text in Δ, default its rendering without a domain lexicon)."""
        if info.get("new_scene", self.belief is None):
            self.start_scene(info["percept"])
        elif "percept" in info:
            self._sync_relations(info["percept"])
        if self.spec.head_only:
            instruction = without_pps(instruction)
        self.instruction = instruction
        self.a_referent = check_a_referent(info.get("a_referent", self.a_referent))
        self.session = None
        self.instruction_text = (getattr(info["task"], "text", None) if "task" in info else None) or source or render(instruction)
        if isinstance(instruction, ShowMe) and self.task_theory == "stored":
            self.store_task(instruction.ref, source=source if source is not None else render(instruction))
        if self.dialogue is not None:
            self.dialogue.begin_task()
        if isinstance(instruction, Move | Put):  # Φ(t) is stored (or not) by the session
            self.session = RearrangementSession(self, instruction, self.question_policy)
            self.session.observe(instruction, None, info)

    def store_task(self, ref: RefExpr, source: str | None = None) -> None:
        """Update(b, Φ(t)) for "Show me r.": Φ(t) enters Δ and relabels the support (Algorithm 1)."""
        b = self._require()
        if not self._store(task_theory(ref, b.objects), source):
            self._stored = None
            return
        b.extend_vocabulary(content_symbols(ref))  # no-op unless Φ(t) simplified away a symbol
        self._stored = ref

    def _store(self, formula: Any, source: str | None) -> bool:
        """Update(b, formula); for a head-only agent a contradiction leaves b as it was (False)."""
        try:
            self._require().update(formula, source=source)
        except InconsistentEvidence:
            if not self.spec.head_only:
                raise
            self.rejected += 1
            return False
        return True

    def act(self) -> Message:
        """The learner's next message for the current task."""
        match self.instruction:
            case ShowMe():
                if self.dialogue is not None:  # the dialogue policy picks the act or a question
                    return self.dialogue.act(self)
                return self.answer(self.instruction.ref)
            case Move() | Put() if self.session is not None:
                return self.session.act()
        raise ItlError(f"agent {self.name}: cannot act on {type(self.instruction).__name__}")

    def observe(self, said: Message, reply: Message | None, info: Mapping[str, Any], source: str | None = None) -> None:
        """Update the belief with the teacher's reply to what the learner said (and with the relations
        now observed, if a move changed them)."""
        if "percept" in info:
            self._sync_relations(info["percept"])
        match self.instruction, said:
            case ShowMe(), PointAnswer():
                self.observe_reference(self.instruction.ref, said.pointing, reply, source=source)
            case Move() | Put(), _ if self.session is not None:
                self.session.observe(said, reply, info, source=source)
            case _, ExplorationQuestion() | ClarificationQuestion():
                self.observe_answer(said, reply, source=source)

    def _sync_relations(self, percept: Any) -> None:
        relations = percept.relations if hasattr(percept, "relations") else percept.relation_atoms()
        if self.belief is not None and frozenset(relations) != self.belief.relations:
            self.belief.set_relations(relations)

    # ---- reference resolution -----------------------------------------------------------------------
    def predict(self, ref: RefExpr) -> frozenset[str]:
        """The designation the learner points at for "Show me r.": r's referent in M̂ = MAP_{w_g}(b ∧ Φ(t))
        — Φ(t) already in Δ if it was stored for r, else conjoined hypothetically."""
        b = self._require()
        b.extend_vocabulary(content_symbols(ref))
        objects = b.objects
        phi_t = None if self._stored == ref else task_theory(ref, objects)
        try:
            model = b.map_model("grounded", given=phi_t)  # the belief's MAP, with its tie rule
        except InconsistentEvidence:
            if not self.spec.head_only or phi_t is None:
                raise
            phi_t = None  # a head-only misreading contradicting Δ: the MAP of Δ alone
            model = b.map_model("grounded")
        if ref.quantifier.kind == "a" and self.a_referent == "set":
            return candidates(ref, model)  # R̂ = {{o} : o satisfies φ in M̂}: point at all of them
        count = count_referents(ref, model)  # never enumerate: the sets are not needed beyond one
        if count == 0:
            return frozenset()
        if count == 1:
            return next(iter(referents(ref, model)))
        # `a` under "member" (or another quantifier admitting several sets): point at the member of the
        # predicted referent with the highest posterior of φ; ties (docs/method.md, Decisions and ties)
        # to the first object in scene order.  With two sets or more, every candidate is in one of them.
        members = sorted(candidates(ref, model), key=objects.index)
        theory = b.theory if phi_t is None else b.theory.conjoin(phi_t, source="instruction")
        weights = b.weights("grounded")
        post = {o: theory.probability(instantiate_ref(ref, o, objects), weights=weights) for o in members}
        return frozenset({best(members, post.__getitem__, context="agent: posterior of φ over r's members")})

    def answer(self, ref: RefExpr) -> PointAnswer:
        pointed = self.predict(ref)
        objects = self._require().objects
        if not pointed and self.spec.head_only:  # Δ (misread) has no referent for r: the likeliest satisfier
            post = self._require().posteriors_of(ref)
            pointed = frozenset({best(objects, post.__getitem__, context="agent: posterior of φ, no referent")})
        return PointAnswer(pointing=tuple(sorted(pointed, key=objects.index)))

    def observe_reference(self, ref: RefExpr, pointed: Sequence[str], feedback: Message | None,
                          source: str | None = None) -> None:
        """Update with ξ(r, D), D = the learner's own pointing after "Correct.", else the teacher's
        (for `a` under ``"set"``: every satisfier, so ξ_base = ξ_sem = ∧_{o∈D} φ[x/o])."""
        if not self.spec.stores_answers:
            return
        b = self._require()
        designated = list(pointed) if isinstance(feedback, Correct) else list(feedback.pointing)
        if self._store(xi(ref, designated, b.objects, semantic=self.spec.semantic), source):
            self.updates += 1

    def observe_answer(self, question: Message, reply: Message | None, source: str | None = None) -> None:
        """Update with the teacher's answer to a question (docs/method.md, Protocols): ξ(r_exp, D) after "Here it is.",
        p(o) / ¬p(o) after "Yes." / "No." — analysed as the agent's grounding switch says."""
        if not self.spec.stores_answers or reply is None:
            return
        from itl.dialogue.answers import stored_answer

        b = self._require()
        if self._store(stored_answer(question, reply, b.objects, semantic=self.spec.semantic), source):
            self.updates += 1
