"""The teacher: a protocol any teacher implements, and the simulated teacher who knows the ground truth (docs/method.md, Protocols).

A :class:`Teacher` is told the task (``begin``) and replies to each learner message or action
(``respond``); ``None`` is silence.  The conversation loop (:class:`itl.interaction.env.ConversationEnv`)
only talks to this protocol, so a human at the keyboard can replace :class:`SimulatedTeacher`.

The simulated teacher knows the ground-truth model of the (possibly changing) world and answers
truthfully:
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

from collections.abc import Iterable
from typing import Protocol, runtime_checkable

import numpy as np

from itl.analysis.readings import check_a_referent
from itl.interaction.actions import Pick, Place
from itl.interaction.tasks import RearrangementTask, ReferenceTask, Task
from itl.interaction.world import World
from itl.language.generator import describe
from itl.language.messages import (
    Answer,
    ClarificationQuestion,
    Correct,
    Execute,
    ExplorationQuestion,
    Finished,
    Message,
    NoHereItIs,
    PointAnswer,
    Shown,
    Sorry,
    TaskCorrect,
    ThisIs,
)
from itl.logic.formula import RefExpr
from itl.logic.model import Model
from itl.logic.quantifiers import Quantifier
from itl.logic.semantics import candidates, first_referent_set, is_referent_set, referents


@runtime_checkable
class Teacher(Protocol):
    """Anything that can teach: told the task, it replies to each learner message (None = silence)."""

    def begin(self, world: World, task: Task, *, seed: int | None = None) -> Message:
        """Start a task in ``world``; returns the instruction the teacher says."""
        ...

    def respond(self, message: Message | Pick | Place) -> Message | None:
        """The reply to the learner's message or action."""
        ...


class GroundTruth:
    """Ground-truth readings of referential expressions in a model (what the simulated teacher knows)."""

    def __init__(self, model: Model):
        self.model = model
        self._order = {o: i for i, o in enumerate(model.objects)}

    def referent(self, ref: RefExpr) -> frozenset[frozenset[str]]:
        return referents(ref, self.model)

    def satisfiers(self, ref: RefExpr) -> frozenset[str]:
        """O': the objects that truly satisfy the restrictor."""
        return candidates(ref, self.model)

    def designation(self, ref: RefExpr) -> frozenset[str]:
        """What the teacher points at: the first referent set in object order.

        For `the n` / `every` that is the whole (unique) referent; for `a` the first true satisfier.
        """
        first = first_referent_set(ref.quantifier, self.satisfiers(ref), self.model.objects)
        if first is None:
            raise ValueError(f"'{ref}' does not refer in the ground-truth scene")
        return first

    def shown(self, ref: RefExpr, a_referent: str = "set") -> frozenset[str]:
        """What the answer to "Show me r." designates: for `a` under ``"set"`` every true satisfier
        (R = {{o} : o satisfies φ}, pointed at together), otherwise :meth:`designation`."""
        check_a_referent(a_referent)
        if ref.quantifier.kind == "a" and a_referent == "set":
            sat = self.satisfiers(ref)
            if not sat:
                raise ValueError(f"'{ref}' does not refer in the ground-truth scene")
            return sat
        return self.designation(ref)

    def is_correct(self, ref: RefExpr, pointed: Iterable[str], a_referent: str = "set") -> bool:
        """The pointing is r's referent: for `a` under ``"set"`` R̂ = Φ(r)^M as sets of sets, i.e. the
        pointed objects are exactly the true satisfiers (and there is one); otherwise the pointing is
        one of the true referent sets (for `a`: one true satisfier)."""
        check_a_referent(a_referent)
        p = frozenset(pointed)
        if ref.quantifier.kind == "a" and a_referent == "set":
            sat = self.satisfiers(ref)
            return bool(sat) and p == sat
        return is_referent_set(ref.quantifier, self.satisfiers(ref), p)

    def ordered(self, objects: Iterable[str]) -> tuple[str, ...]:
        return tuple(sorted(objects, key=self._order.__getitem__))

    def feedback(self, ref: RefExpr, pointed: Iterable[str], a_referent: str = "set") -> Message:
        """"Correct." or "No. Here it is." pointing at what the answer should have shown."""
        if self.is_correct(ref, pointed, a_referent):
            return Correct()
        return NoHereItIs(pointing=self.ordered(self.shown(ref, a_referent)))

    def full_description(self, obj: str) -> RefExpr:
        """`a` + every true label of ``obj`` ("a dotted red cube")."""
        labels = [p for p, ext in self.model.unary.items() if obj in ext]
        return describe(Quantifier("a"), labels).to_refexpr()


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
        self._rng = np.random.default_rng(task.index if seed is None else seed)
        return task.instruction

    def respond(self, message: Message | Pick | Place) -> Message | None:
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


def in_place(task: RearrangementTask, obj: str, truth: GroundTruth) -> bool:
    """``obj`` stands in the task's relation to every member of some true referent set of the landmark."""
    rel = truth.model.binary.get(task.relation, frozenset())
    return any(all((obj, lm) in rel for lm in s) for s in truth.referent(task.landmark))


def still_to_move(task: RearrangementTask, truth: GroundTruth) -> str | None:
    """None if the task is done (some true referent set of the target is wholly in place), else the
    first true direct object (object order) that is not yet in place."""
    sets = truth.referent(task.target)
    if any(all(in_place(task, o, truth) for o in s) for s in sets):
        return None
    pending = [o for o in truth.ordered(truth.satisfiers(task.target)) if not in_place(task, o, truth)]
    return pending[0] if pending else truth.ordered(truth.satisfiers(task.target))[0]
