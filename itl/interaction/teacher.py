"""The teacher: a protocol any teacher implements, and the simulated teacher who knows the ground truth (docs/method.md, Protocols).

A :class:`Teacher` is told the task (``begin``) and replies to each learner message or action
(``respond``); ``None`` is silence.  The conversation loop (:class:`itl.interaction.env.ConversationEnv`)
only talks to this protocol, so a human at the keyboard can replace :class:`SimulatedTeacher`.

The simulated teacher knows the ground truth (:mod:`~itl.interaction.ground_truth`) of the (possibly changing) world, answers
truthfully, and checks each reply against the turn rules of the task kind (:mod:`~itl.interaction.turns`):
- "Show me r." → "Correct." iff the pointing is r's true referent, else "No. Here it is." pointing at
  it.  For `a` that depends on the task's ``a_referent`` reading (docs/method.md, Readings): ``"set"`` (the
  thesis) compares sets of sets, R̂ = Φ(r)^M, so the pointing must be *all* true satisfiers and the
  teacher points at all of them; ``"member"`` accepts any one true satisfier and points at the first
  in object order.  Other quantifiers: the pointing must be one of the true referent sets, and the
  teacher points at the first in object order;
- "Before that, show me r." → "Here it is." pointing at Φ(r)^M (for `a`: one true satisfier drawn by
  the task's seeded RNG); "Before that, is this r?" → "Yes." / "No.";
- rearrangement monitoring: after a pick, silence if the object is a true direct object, else
  "No. This is r_corr." pointing at it; after a place, silence if the landmark is a true indirect object,
  else the correction pointing at the landmark; after "I have finished the task." "You have executed
  the task correctly." or a correction pointing at a direct object still to be moved.  r_corr is `a` +
  the object's full true description.
The exploration answer is the language layer's :class:`Shown` ("Here it is.", pointing); "No. Here it
is." (:class:`NoHereItIs`) is only the correction of a wrong answer.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from itl.interaction.actions import Pick, Place
from itl.interaction.ground_truth import GroundTruth, still_to_move
from itl.interaction.tasks import RearrangementTask, ReferenceTask, Task
from itl.interaction.turns import TaskRules, rules_for
from itl.interaction.world import World
from itl.language.messages import (
    Answer,
    ClarificationQuestion,
    Execute,
    ExplorationQuestion,
    Finished,
    Message,
    PointAnswer,
    Shown,
    Sorry,
    TaskCorrect,
    ThisIs,
)
from itl.logic.formula import RefExpr


@runtime_checkable
class Teacher(Protocol):
    """Anything that can teach: told the task, it replies to each learner message (None = silence)."""

    def begin(self, world: World, task: Task, *, seed: int | None = None) -> Message:
        """Start a task in ``world``; returns the instruction the teacher says."""
        ...

    def respond(self, message: Message | Pick | Place) -> Message | None:
        """The reply to the learner's message or action."""
        ...


class SimulatedTeacher:
    """The truthful simulated teacher (docs/method.md, Protocols), judging against the world's *current* ground truth."""

    def __init__(self) -> None:
        self.world: World | None = None
        self.task: Task | None = None
        self._rng = np.random.default_rng(0)

    @property
    def ground_truth(self) -> GroundTruth:
        if self.world is None:
            raise RuntimeError("SimulatedTeacher: begin() a task first")
        return GroundTruth(self.world.model)

    def begin(self, world: World, task: Task, *, seed: int | None = None) -> Message:
        self.world, self.task = world, task
        self.rules: TaskRules = rules_for(task.instruction)
        self._rng = np.random.default_rng(task.index if seed is None else seed)
        return task.instruction

    def respond(self, message: Message | Pick | Place) -> Message | None:
        reply = self._reply(message)
        self.rules.check_reply(message, reply)  # the turn rules of the task kind hold for the oracle too
        return reply

    def _reply(self, message: Message | Pick | Place) -> Message | None:
        truth, task = self.ground_truth, self.task
        match message:
            case PointAnswer() if isinstance(task, ReferenceTask):
                return truth.feedback(task.ref, message.pointing, task.a_referent)
            case ExplorationQuestion():
                return Shown(pointing=self._exploration_answer(message.ref))
            case ClarificationQuestion():
                (obj,) = message.pointing
                return Answer(yes=obj in truth.satisfiers(message.ref))
            case Pick() if isinstance(task, RearrangementTask):
                ok = message.object in truth.satisfiers(task.target)
                return None if ok else self._correction(message.object)
            case Place() if isinstance(task, RearrangementTask):
                ok = message.landmark in truth.satisfiers(task.landmark)
                return None if ok else self._correction(message.landmark)
            case Execute() | Sorry():
                return None  # the learner announcing what it does next: nothing to judge
            case Finished() if isinstance(task, RearrangementTask):
                left = still_to_move(task, truth)
                return TaskCorrect() if left is None else self._correction(left)
        raise ValueError(f"the teacher cannot answer {message!r} during {type(task).__name__}")

    def _exploration_answer(self, ref: RefExpr) -> tuple[str, ...]:
        truth = self.ground_truth
        if ref.quantifier.kind == "a":
            sat = truth.ordered(truth.satisfiers(ref))
            if not sat:
                raise ValueError(f"'{ref}' does not refer in the ground-truth scene")
            return (sat[int(self._rng.integers(len(sat)))],)
        return truth.ordered(truth.designation(ref))

    def _correction(self, obj: str) -> ThisIs:
        return ThisIs(self.ground_truth.full_description(obj), pointing=(obj,))
