"""The learner's side of a rearrangement task (docs/method.md, Protocols): deciding, executing, being corrected.

A :class:`RearrangementSession` is what :class:`~itl.interaction.agent.Agent` delegates to for "Move r1
<rel> r2." and "Put r inside the basket.".  Its states:

- ``decide`` (at the start and after every correction): the agent's **question policy** returns an
  exploration question "Before that, show me r_show." or None; None means act: the learner says
  "Okay. Let's try to execute the task." and the plan is made from M̂ (:mod:`~itl.interaction.planner`);
- ``execute``: the plan's pick / place steps, then "I have finished the task." — only these are valid;
- ``sorry``: after a correction "No. This is r_corr." the learner updates with ζ (docs/method.md, Analyses; the agent's
  coherence switch; the environment has undone the move) and says "Sorry. Let's try again.", then
  decides again.

The question policy is pluggable: ``QuestionPolicy = Callable[[RearrangementSession], ExplorationQuestion
| None]``.  The thesis's is the expected-information-gain policy (docs/method.md, Dialogue),
:class:`itl.dialogue.rearrangement.EigQuestionPolicy` (Q = θ·[I, E[R]] over {act} ∪ :meth:`candidates`,
on :meth:`decision_belief`; E[R] of acting is :meth:`act_value`, C̃ of a question :meth:`expected_cost`).
:func:`never_ask` (the session's default, π_corr's) always acts; :func:`ask_own_referents` is a fixed,
non-EIG policy (ask r_direct and r_indirect under their own quantifiers once, before the first attempt).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

from itl.analysis.correction import correction
from itl.analysis.reference import xi
from itl.analysis.task import task_theory
from itl.belief.state import Belief
from itl.dialogue.costs import DEFAULT_COSTS, Costs
from itl.interaction.actions import Pick, Place
from itl.interaction.planner import Plan, Step, make_plan
from itl.language.messages import (
    Execute,
    ExplorationQuestion,
    Finished,
    HereItIs,
    Message,
    Move,
    Put,
    Shown,
    Sorry,
    TaskCorrect,
    ThisIs,
)
from itl.logic.formula import Formula, RefExpr, content_symbols
from itl.logic.quantifiers import Quantifier

if TYPE_CHECKING:
    from itl.interaction.agent import Agent

QuestionPolicy = Callable[["RearrangementSession"], ExplorationQuestion | None]


def never_ask(session: RearrangementSession) -> ExplorationQuestion | None:
    """Always act (π_corr's policy, and the ``none`` reading for every agent)."""
    return None


def ask_own_referents(session: RearrangementSession) -> ExplorationQuestion | None:
    """A fixed policy, not the thesis's: before the first attempt ask "Before that, show me r." for
    r_direct, then r_indirect, under their own quantifiers; then act."""
    if session.attempts:
        return None
    own = {session.target, session.landmark}
    return next((q for q in session.candidates() if q.ref in own), None)


def requantify(ref: RefExpr, quantifier: Quantifier) -> RefExpr:
    return RefExpr(quantifier, ref.var, ref.rstr)


def candidate_questions(target: RefExpr, landmark: RefExpr) -> list[ExplorationQuestion]:
    """"Before that, show me r_show." for r_show = r_direct or r_indirect under its own quantifier, `a`
    or `every` (docs/method.md, Protocols), without duplicates, in that order."""
    out: list[ExplorationQuestion] = []
    for ref in (target, landmark):
        for r in (ref, requantify(ref, Quantifier("a")), requantify(ref, Quantifier("every"))):
            q = ExplorationQuestion(r)
            if q not in out:
                out.append(q)
    return out


def expected_cost(question: ExplorationQuestion, n_objects: int, costs: Costs = DEFAULT_COSTS) -> float:
    """C̃(q) = c_point·Obj + c_ref·Sym (docs/method.md, Protocols): Obj = 1 for `a` / `the one`, n for `the n`, (|O| − 1)/2 for
    `every` (:func:`itl.dialogue.costs.expected_cost`, the one home of C̃)."""
    from itl.dialogue.costs import expected_cost as dialogue_cost

    return dialogue_cost(question, n_objects, costs)


class RearrangementSession:
    """One rearrangement task as the agent plays it (see the module docstring)."""

    def __init__(self, agent: Agent, instruction: Move | Put, policy: QuestionPolicy = never_ask,
                 costs: Costs = DEFAULT_COSTS):
        self.agent, self.instruction, self.policy, self.costs = agent, instruction, policy, costs
        self.target: RefExpr = instruction.target
        if isinstance(instruction, Put):
            self.relation, self.landmark = "inside", instruction.container
        else:
            self.relation, self.landmark = instruction.relation, instruction.landmark
        self.state = "decide"
        self.asked: list[ExplorationQuestion] = []
        self.attempts = 0  # corrections received
        self.plan: Plan | None = None  # the last plan: what F1 is scored on
        self.plans = 0
        self.boxes: Mapping[str, Any] = {}
        self._steps: deque[Step] = deque()
        b = self.belief
        b.extend_vocabulary(content_symbols(self.target) + content_symbols(self.landmark))
        self.phi_t = task_theory(self.target, b.objects, self.landmark)
        self.stored = agent.task_theory == "stored"
        if self.stored:
            b.update(self.phi_t, source=agent.instruction_text)

    @property
    def belief(self) -> Belief:
        return self.agent._require()

    @property
    def given(self) -> Formula | None:
        """Φ(t) when it is not in Δ (the ``hypothetical`` task-theory reading)."""
        return None if self.stored else self.phi_t

    # ---- what a question policy may call -------------------------------------------------------------
    def candidates(self) -> list[ExplorationQuestion]:
        """The questions still valid now (none during execution; none already asked in this task)."""
        if self.state != "decide":
            return []
        return [q for q in candidate_questions(self.target, self.landmark) if q not in self.asked]

    def expected_cost(self, question: ExplorationQuestion) -> float:
        return expected_cost(question, len(self.belief.objects), self.costs)

    def decision_belief(self) -> Belief:
        """The belief decisions are made on: b, or Update(b, Φ(t)) hypothetically when Φ(t) is not in Δ."""
        b = self.belief
        return b if self.given is None else b.hypothetical(self.given, source="instruction")

    def act_value(self, how: str = "referent") -> float:
        """E_b[R(act)] = 2·CON_{w_g}(ξ_sem(r_direct, D̂) ∧ ξ_sem(r_indirect, L̂) | b) − 1 (the authors' code's reading
        for rearrangement; `a` = one satisfier), D̂, L̂ the planned referents | ``model``: the MAP model's
        (:func:`itl.dialogue.rearrangement.move_act_value`)."""
        from itl.dialogue.rearrangement import move_act_value

        plan = self.make_plan()
        return move_act_value(self.decision_belief(), self.target, self.landmark, plan.direct, plan.landmarks, how)

    def make_plan(self) -> Plan:
        return make_plan(self.belief, self.target, self.relation, self.landmark, self.boxes, self.given)

    # ---- the turn loop ------------------------------------------------------------------------------
    def act(self) -> Message | Pick | Place:
        if self.state == "sorry":
            self.state = "decide"
            return Sorry()
        if self.state == "decide":
            question = self.policy(self) if self.agent.spec.asks_questions else None
            if question is not None:
                if question not in self.candidates():
                    raise ValueError(f"the question policy chose an invalid question: {question!r}")
                self.asked.append(question)
                return question
            self.plan = self.make_plan()
            self.plans += 1
            self._steps = deque(self.plan.steps)
            self.state = "execute"
            return Execute()
        if self.state == "execute" and self._steps:
            return self._steps.popleft()
        raise RuntimeError(f"rearrangement session: nothing to do in state {self.state!r}")

    def observe(self, said: Message | Pick | Place, reply: Message | None, info: Mapping[str, Any],
                source: str | None = None) -> None:
        """Update with the teacher's reply: ξ of an answer to a question (per the grounding switch), ζ of
        a correction (per the coherence switch)."""
        percept = info.get("percept")
        if percept is not None:
            self.boxes = getattr(percept, "boxes", {}) or {}
        b, spec = self.belief, self.agent.spec
        if isinstance(said, ExplorationQuestion) and isinstance(reply, Shown | HereItIs):
            if spec.stores_answers:
                b.update(xi(said.ref, reply.pointing, b.objects, spec.semantic), source=source)
                self.agent.updates += 1
            return
        if isinstance(reply, TaskCorrect):
            self.state = "done"
            return
        if isinstance(reply, ThisIs) and isinstance(said, Pick | Place | Finished):
            (obj,) = reply.pointing
            wrong = self.target if isinstance(said, Pick) else self.landmark if isinstance(said, Place) else None
            if spec.correction_coherence is not None:
                b.update(correction(reply.ref, obj, b.objects, wrong, semantic=spec.semantic,
                                    with_coherence=spec.correction_coherence), source=source)
                self.agent.updates += 1
            self.attempts += 1
            self._steps.clear()
            self.state = "sorry"
