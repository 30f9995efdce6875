"""The learner's side of a rearrangement task (docs/method.md, Protocols): deciding, executing, being corrected.

A :class:`MoveSession` is what :class:`~itl.interaction.agent.Agent` delegates to for "Move r1 <rel> r2." and
"Put r inside the basket.".  Its states:

- ``decide`` (at the start and after every correction): the agent's question policy
  (:mod:`itl.interaction.question_policy`) chooses between "Before that, show me r_show." and acting, over
  {act} ∪ :meth:`MoveSession.candidates` on :meth:`MoveSession.decision_belief` (E[R] of acting is
  :func:`itl.dialogue.move_values.move_act_value` of the plan, its outcomes
  :func:`~itl.dialogue.move_values.move_act_answers`; with no question left nothing is computed); to act, the
  learner says "Okay. Let's try to execute the task." and the plan is made from M̂ (:mod:`~itl.interaction.planner`);
- ``execute``: the plan's pick / place steps, then "I have finished the task." — only these are valid;
- a known landmark (``info["known_landmark"]``, the basket of a put task when it is fixed) is true in b from
  the start — ξ_sem(r_indirect, L) enters Δ when the session first sees it — and never asked about;
- ``sorry``: after a correction "No. This is r_corr." (the agent has stored ζ, the environment has undone the
  move) the learner says "Sorry. Let's try again.", then decides again.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping, Sequence
from typing import Any, Protocol

from itl.analysis.task import task_theory
from itl.belief.state import Belief
from itl.dialogue.actions import Act
from itl.dialogue.answers import referent_formula
from itl.dialogue.move_values import move_act_answers, move_act_value
from itl.errors import SceneDescriptionError
from itl.interaction.actions import Pick, Place
from itl.interaction.planner import Plan, Step, make_plan
from itl.interaction.question_policy import Situation
from itl.language.generator import generate
from itl.language.messages import (
    Execute,
    ExplorationQuestion,
    Finished,
    Message,
    Move,
    Put,
    Sorry,
    TaskCorrect,
    ThisIs,
)
from itl.logic.formula import Formula, RefExpr, content_symbols
from itl.logic.quantifiers import Quantifier


class Learner(Protocol):
    """What a move session needs of the agent that plays it (:class:`~itl.interaction.agent.Agent`): its
    belief, its question policy and switches, and this task's questions, decisions and predictions."""

    spec: Any
    questions: Any
    asked: list[Message]
    decided: int
    predictions: list
    task_theory: str
    instruction_text: str | None

    def _require(self) -> Belief: ...

    def ask_or(self, situation: Situation) -> Message: ...


def requantify(ref: RefExpr, quantifier: Quantifier) -> RefExpr:
    return RefExpr(quantifier, ref.var, ref.rstr)


def move_questions(target: RefExpr, landmark: RefExpr | None) -> list[ExplorationQuestion]:
    """"Before that, show me r_show." for r_show = r_direct or r_indirect under its own quantifier, `a`
    or `every` (docs/method.md, Protocols), without duplicates, in that order (none about a known
    landmark: ``landmark`` None)."""
    out: list[ExplorationQuestion] = []
    for ref in (target,) if landmark is None else (target, landmark):
        for r in (ref, requantify(ref, Quantifier("a")), requantify(ref, Quantifier("every"))):
            q = ExplorationQuestion(r)
            if q not in out:
                out.append(q)
    return out


class MoveSession:
    """One rearrangement task as the agent plays it (see the module docstring)."""

    def __init__(self, agent: Learner, instruction: Move | Put):
        self.agent, self.instruction = agent, instruction
        self.target: RefExpr = instruction.target
        if isinstance(instruction, Put):
            self.relation, self.landmark = "inside", instruction.container
        else:
            self.relation, self.landmark = instruction.relation, instruction.landmark
        self.state = "decide"
        self.attempts = 0  # corrections received
        self.plan: Plan | None = None  # the last plan (F1 under the reading ``final``)
        self.plans = 0
        self.boxes: Mapping[str, Any] = {}
        self.landmark_known = False  # r_indirect's referent told and stored in Δ (see :meth:`see`)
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
        landmark = None if self.landmark_known else self.landmark
        return [q for q in move_questions(self.target, landmark) if q not in self.agent.asked]

    @property
    def asked(self) -> list[Message]:
        return self.agent.asked

    def decision_belief(self) -> Belief:
        """The belief decisions are made on: b, or Update(b, Φ(t)) hypothetically when Φ(t) is not in Δ."""
        b = self.belief
        return b if self.given is None else b.hypothetical(self.given, source="instruction")

    def act_value(self, how: str = "referent") -> float:
        """E_b[R(act)] of the plan made now (:func:`itl.dialogue.move_values.move_act_value`)."""
        plan = self.make_plan()
        return move_act_value(self.decision_belief(), self.target, self.landmark, plan.direct, plan.landmarks, how)

    def situation(self, questions: list[ExplorationQuestion], plan: Plan | None = None) -> Situation:
        """What the question policy decides on now: {act} ∪ ``questions`` on the decision belief (acting =
        ``plan``, by default the plan made now)."""
        plan = self.make_plan() if plan is None else plan
        target, landmark, known = self.target, self.landmark, self.landmark_known
        return Situation(
            self.decision_belief(), Act(Execute()), questions, own=(target,) if known else (target, landmark),
            attempts=self.attempts, first=not self.agent.decided,
            act_value=lambda b, s: move_act_value(b, target, landmark, plan.direct, plan.landmarks, s.act_value),
            act_answers=lambda b, s: move_act_answers(b, target, landmark, s.analysis, s.act_eig, known))

    def make_plan(self) -> Plan:
        return make_plan(self.belief, self.target, self.relation, self.landmark, self.boxes, self.given)

    # ---- the turn loop ------------------------------------------------------------------------------
    def act(self) -> Message | Pick | Place:
        if self.state == "sorry":
            self.state = "decide"
            return Sorry()
        if self.state == "decide":
            agent = self.agent
            questions = self.candidates() if agent.spec.asks_questions and agent.questions.asks else []
            if questions:  # A = {act} otherwise: nothing to decide, nothing computed
                plan = self.make_plan()  # the plan the policy weighs acting by: this decision's prediction
                agent.predictions.append((plan.direct, plan.landmarks))
                said = agent.ask_or(self.situation(questions, plan))
                if isinstance(said, ExplorationQuestion):
                    return said
            self.plan = self.make_plan()
            if not questions:  # a decision without a situation: the plan made to act is its prediction
                agent.predictions.append((self.plan.direct, self.plan.landmarks))
            self.plans += 1
            self._steps = deque(self.plan.steps)
            self.state = "execute"
            return Execute()
        if self.state == "execute" and self._steps:
            return self._steps.popleft()
        raise RuntimeError(f"rearrangement session: nothing to do in state {self.state!r}")

    def see(self, info: Mapping[str, Any]) -> None:
        """What the learner perceives now: the segmentation boxes the plan places by; a known landmark's
        referent, stored once as ξ_sem(r_indirect, L) (certain in b, so it is never uncertain in E[R],
        H or I)."""
        percept = info.get("percept")
        if percept is not None:
            self.boxes = getattr(percept, "boxes", {}) or {}
        known = info.get("known_landmark")
        if known is not None and not self.landmark_known:
            self.know_landmark(known)

    def know_landmark(self, referent: Sequence[str]) -> None:
        """Store that ``referent`` is r_indirect's referent (nothing new if b already entails it)."""
        b = self.belief
        missing = [o for o in referent if o not in b.objects]
        if missing:
            raise SceneDescriptionError(f"known landmark: {', '.join(missing)} not an object of the scene "
                                        f"(objects: {', '.join(b.objects)})")
        fact = referent_formula(self.landmark, sorted(referent, key=b.objects.index), b.objects)
        if fact is None:
            raise SceneDescriptionError(f"known landmark: {', '.join(referent)} cannot be the referent of "
                                        f"{generate(self.landmark)!r}")
        if b.con(fact) < 1.0:
            b.update(fact, source=f"known: {generate(self.landmark)}")
        self.landmark_known = True

    def after(self, said: Message | Pick | Place, reply: Message | None) -> None:
        """The next state after the teacher's reply (the agent has stored what it adds to Δ)."""
        if isinstance(reply, TaskCorrect):
            self.state = "done"
        elif isinstance(reply, ThisIs) and isinstance(said, Pick | Place | Finished):
            self.attempts += 1
            self._steps.clear()
            self.state = "sorry"
