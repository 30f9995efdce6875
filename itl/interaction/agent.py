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
Before acting the agent asks its one question policy (:mod:`itl.interaction.question_policy`: eig, never
or fixed) whether to ask first.  "Move r1 <rel> r2." and "Put r inside the basket." are played by a
:class:`~itl.interaction.move_session.MoveSession` (the plan from M̂, its states).  What a reply adds
to Δ is decided in one place, :meth:`Agent.analyse`; :meth:`Agent.observe` stores it.
At every decision of a task the agent records what it would predict then (``Agent.predictions``: R̂, or the
plan's direct objects and landmarks), so that F1 can be scored at the first decision, the last, or on average
(reading ``f1``); recording computes nothing the decision did not already compute.
A truthful teacher never makes Δ inconsistent: every stored Φ(t) and answer is true in the ground truth.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

from itl.analysis.correction import correction
from itl.analysis.head import without_pps
from itl.analysis.readings import check_a_referent, check_task_theory
from itl.analysis.reference import xi
from itl.analysis.task import task_theory
from itl.belief import DEFAULT_TAU
from itl.belief.state import Belief
from itl.dialogue.actions import Act, is_question, message_of
from itl.dialogue.answers import stored_answer
from itl.dialogue.questions import candidate_questions, check_questions
from itl.errors import InconsistentEvidence, ItlError
from itl.grounding.fallback import SupportFallback
from itl.interaction.actions import Pick, Place
from itl.interaction.move_session import MoveSession
from itl.interaction.question_policy import NeverAsk, QuestionPolicy, Situation
from itl.language.messages import (
    ClarificationQuestion,
    Correct,
    ExplorationQuestion,
    Finished,
    Message,
    Move,
    NoHereItIs,
    PointAnswer,
    Put,
    ShowMe,
    ThisIs,
    render,
)
from itl.logic.formula import Formula, RefExpr, content_symbols
from itl.logic.propositional import instantiate_ref
from itl.logic.semantics import candidates, count_referents, referents
from itl.logic.simplify import mk_and, mk_not
from itl.ties import best

Grounding = Literal["sem", "base", "corrections-only"]
Analysis = Literal["sem", "base"]
# what the learner would predict at one decision: R̂ for "Show me r.", (direct, landmarks) of the plan for a move
Prediction = frozenset[str] | tuple[frozenset[str], frozenset[str]]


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
    new_symbol_label: str = "prior"  # earlier objects' label for a new symbol: its base weight | 0.5 (BeliefConfig)
    questions: QuestionPolicy = field(default_factory=NeverAsk)  # ask before acting (eig | never | fixed)
    question_set: str = "code"  # the exploration questions of "Show me r." (docs/method.md, Readings)
    session: MoveSession | None = None  # the current rearrangement task, if any
    asked: list[Message] = field(default_factory=list)  # this task's questions
    decided: int = 0  # this task's decisions
    predictions: list[Prediction] = field(default_factory=list)  # this task's prediction at each decision
    instruction_text: str | None = None
    _stored: RefExpr | None = field(default=None, repr=False)  # the r whose Φ(t) is in this scene's Δ

    def __post_init__(self) -> None:
        check_task_theory(self.task_theory)
        check_a_referent(self.a_referent)
        check_questions(self.question_set)

    @classmethod
    def make(cls, name: str, tau: float = DEFAULT_TAU, priors: Mapping[str, float] | None = None,
             task_theory: str = "stored", a_referent: str = "set", fallback: SupportFallback | None = None,
             questions: QuestionPolicy | None = None, question_set: str = "code",
             new_symbol_label: str = "prior") -> Agent:
        return cls(agent_spec(name), tau, dict(priors or {}), task_theory=task_theory, a_referent=a_referent,
                   fallback=fallback or SupportFallback(), new_symbol_label=new_symbol_label,
                   questions=questions or NeverAsk(), question_set=question_set)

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
                                 fallback_seed=self.fallback.seed, new_symbol_label=self.new_symbol_label)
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
        self.asked, self.decided, self.predictions = [], 0, []
        if isinstance(instruction, Move | Put):  # Φ(t) is stored (or not) by the session
            self.session = MoveSession(self, instruction)
            self.session.see(info)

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

    def act(self) -> Message | Pick | Place:
        """The learner's next message for the current task: a question its policy chooses, or the act."""
        match self.instruction:
            case ShowMe():
                ref = self.instruction.ref
                answer = self.answer(ref)  # R̂ as the policy sees it when deciding (recorded for F1)
                self.predictions.append(frozenset(answer.pointing))
                if not self.questions.asks:
                    return answer
                act = Act(answer, ref)
                questions = (candidate_questions(ref, self._require().objects, self.asked, self.question_set)
                             if self.spec.asks_questions else [])
                return self.ask_or(Situation(self._require(), act, questions, own=(ref,), first=not self.decided))
            case Move() | Put() if self.session is not None:
                return self.session.act()
        raise ItlError(f"agent {self.name}: cannot act on {type(self.instruction).__name__}")

    def ask_or(self, situation: Situation) -> Message:
        """The policy's choice in ``situation``: a question (remembered as asked) or the act's message."""
        action = self.questions.choose(situation)
        self.decided += 1
        if is_question(action):
            self.asked.append(action)  # type: ignore[arg-type]
        return message_of(action)

    def analyse(self, said: Message | Pick | Place, reply: Message | None) -> Formula | None:
        """What the teacher's ``reply`` to what the learner ``said`` adds to Δ, by this agent's switches (None:
        nothing) — the one place that decides it (docs/method.md, Analyses):

        - an answer to a question: ξ(r_exp, D) after "Here it is.", φ[x/o] / ¬φ[x/o] after "Yes." / "No."
          (:func:`~itl.dialogue.answers.stored_answer`), if the agent stores answers;
        - feedback on "I think you are asking for this." (pointing at P): "Correct." ⇒ ξ(r, P), "No. Here it
          is." pointing at D ⇒ ξ(r, D), if the agent stores answers; "No. This is r_corr." pointing at D (a
          person may correct by naming what the learner pointed at) ⇒ ξ(r_corr, D) ∧ ¬φ_r[x/o] for every o ∈ D
          ∩ P (the coherence entailment; without it ξ(r_corr, D); nothing without an analysis of corrections);
        - "No. This is r_corr." pointing at o after a pick, a place or "I have finished the task." ⇒ ζ:
          ξ(r_corr, {o}) ∧ ¬φ_direct[x/o] / ¬φ_indirect[x/o] / nothing more (the coherence switch)."""
        b, spec = self._require(), self.spec
        if reply is None:
            return None
        if isinstance(said, ExplorationQuestion | ClarificationQuestion):
            return stored_answer(said, reply, b.objects, semantic=spec.semantic) if spec.stores_answers else None
        if isinstance(said, PointAnswer) and isinstance(self.instruction, ShowMe):
            ref = self.instruction.ref
            if isinstance(reply, Correct | NoHereItIs):
                if not spec.stores_answers:
                    return None
                designated = said.pointing if isinstance(reply, Correct) else reply.pointing
                return xi(ref, designated, b.objects, semantic=spec.semantic)
            if isinstance(reply, ThisIs) and spec.correction_coherence is not None:
                named = xi(reply.ref, reply.pointing, b.objects, semantic=spec.semantic)
                if not spec.correction_coherence:
                    return named
                return mk_and(named, *(mk_not(instantiate_ref(ref, o, b.objects)) for o in reply.pointing
                                       if o in said.pointing))
            return None
        if isinstance(said, Pick | Place | Finished) and isinstance(reply, ThisIs) and self.session is not None:
            if spec.correction_coherence is None:
                return None
            (obj,) = reply.pointing
            s = self.session
            wrong = s.target if isinstance(said, Pick) else s.landmark if isinstance(said, Place) else None
            return correction(reply.ref, obj, b.objects, wrong, semantic=spec.semantic,
                              with_coherence=spec.correction_coherence)
        return None

    def check(self, said: Message | Pick | Place, reply: Message | None, source: str | None = None) -> Formula | None:
        """What ``reply`` would add to Δ (None: nothing); InconsistentEvidence if that contradicts Δ.  Nothing is
        changed either way: a person's contradicting reply is refused before the world or the belief moves."""
        formula = self.analyse(said, reply)
        if formula is not None:
            self._require().hypothetical(formula, source=source)
        return formula

    def check_task(self, instruction: Message, source: str | None = None) -> None:
        """InconsistentEvidence if the task's Φ(t) contradicts Δ (nothing is changed either way)."""
        b = self._require()
        if isinstance(instruction, Move | Put):
            landmark = instruction.landmark if isinstance(instruction, Move) else instruction.container
            b.hypothetical(task_theory(instruction.target, b.objects, landmark), source=source)
        elif isinstance(instruction, ShowMe):
            b.hypothetical(task_theory(instruction.ref, b.objects), source=source)

    def observe(self, said: Message | Pick | Place, reply: Message | None, info: Mapping[str, Any],
                source: str | None = None) -> None:
        """Update the belief with what :meth:`analyse` makes of the teacher's reply (and with the relations
        now observed, if a move changed them); a rearrangement moves on to its next state."""
        if "percept" in info:
            self._sync_relations(info["percept"])
        if self.session is not None:
            self.session.see(info)
        formula = self.analyse(said, reply)
        if formula is not None and self._store(formula, source):
            self.updates += 1
        if self.session is not None:
            self.session.after(said, reply)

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
