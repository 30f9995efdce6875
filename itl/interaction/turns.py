"""The turn rules of each task kind, stated once (docs/method.md, Protocols).

A task kind owns what may be said in its episodes, as dm_control's ``Task`` owns the reward and the end of
an episode while the environment stays generic: which teacher replies answer each learner move (``None`` is
silence), when the episode ends, the reward of an exchange, and what follows a correction.  The
environment (:class:`~itl.interaction.env.ConversationEnv`), the human teacher
(:class:`~itl.chat.teacher.HumanTeacher`) and the chat read the same table; the simulated teacher's
replies are checked against it too.

- **reference** ("Show me r."): the learner's answer "I think you are asking for this." is judged
  "Correct.", "No. Here it is." (pointing at the referent) or "No. This is R." (naming what it pointed
  at), and the episode ends with the judgement; a question is answered first ("Here it is." / "Yes." /
  "No.") and the learner decides again;
- **rearrangement** ("Move r1 <rel> r2." / "Put r inside the basket."): announcements ("Okay. Let's try to
  execute the task.", "Sorry. Let's try again.") get silence; each pick and place gets silence if it is
  right, else "No. This is R." pointing at the object — a correction: the move is undone, the attempt
  counted, and the learner says sorry and decides again; "I have finished the task." gets "You have
  executed the task correctly." (the episode ends) or a correction pointing at an object still to move.

Rewards are :func:`itl.interaction.scoring.reward`'s, read off what the teacher said.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from itl.dialogue.costs import Costs
from itl.errors import ItlError
from itl.interaction.actions import Pick, Place
from itl.interaction.ground_truth import GroundTruth
from itl.interaction.scoring import reference_f1, reward
from itl.interaction.world import World
from itl.language.messages import (
    Answer,
    ClarificationQuestion,
    Correct,
    Execute,
    ExplorationQuestion,
    Finished,
    Message,
    Move,
    NoHereItIs,
    PointAnswer,
    Put,
    ShowMe,
    Shown,
    Sorry,
    TaskCorrect,
    ThisIs,
)

Said = Message | Pick | Place
SILENCE_OR_CORRECTION = "silence (an empty line) if that is right, or 'No. This is R. o4'"


class ReplyError(ItlError):
    """The teacher's words are not a reply to what the learner last said (one line, nothing updated)."""


@dataclass(frozen=True)
class Exchange:
    """One learner move of a task kind and the teacher replies that answer it (``None``: silence)."""

    said: tuple[type, ...]
    replies: tuple[type | None, ...]
    how: str  # how a person answers it, for one-line hints
    ends_on: tuple[type, ...] = ()  # replies that end the episode
    ends: bool = False  # the episode ends with any reply (the answer to "Show me r.")
    correction: tuple[type, ...] = ()  # replies that correct it: the attempt counts, a move is undone


@dataclass(frozen=True)
class TaskRules:
    """The turn rules of one task kind (see the module docstring)."""

    kind: str
    exchanges: tuple[Exchange, ...]

    def exchange(self, said: Said) -> Exchange | None:
        return next((e for e in self.exchanges if isinstance(said, e.said)), None)

    def expected(self, said: Said) -> str:
        """How the teacher may answer ``said`` (for hints)."""
        e = self.exchange(said)
        return e.how if e is not None else "nothing"

    def allows(self, said: Said, reply: Message | None) -> bool:
        e = self.exchange(said)
        return e is not None and any(reply is None if t is None else isinstance(reply, t) for t in e.replies)

    def check_reply(self, said: Said, reply: Message | None) -> None:
        """ReplyError unless ``reply`` answers ``said`` in this task kind."""
        if not self.allows(said, reply):
            raise ReplyError(f"that does not answer the learner's last message; answer with {self.expected(said)}")

    def ends(self, said: Said, reply: Message | None) -> bool:
        """Whether the exchange ends the episode (terminated)."""
        e = self.exchange(said)
        return e is not None and (e.ends or isinstance(reply, e.ends_on))

    def is_correction(self, said: Said, reply: Message | None) -> bool:
        e = self.exchange(said)
        return e is not None and reply is not None and isinstance(reply, e.correction)

    def reward(self, said: Said, reply: Message | None, costs: Costs) -> float:
        return reward(said, reply, costs)

    def outcome(self, task: Any, world: World, said: Said, reply: Message | None, r: float) -> dict[str, Any]:
        """What the environment reports of an exchange that ends the episode (correct; truth and F1 when
        the task carries the ground truth)."""
        if isinstance(said, PointAnswer):
            ref, a_referent = getattr(task, "ref", None), getattr(task, "a_referent", "set")
            if getattr(task, "satisfiers", None) is None or ref is None:  # a person's task: they judge
                return {"truth": None, "correct": r > 0, "f1": None}
            truth = GroundTruth(world.model).satisfiers(ref)
            return {"truth": truth, "correct": r > 0, "f1": reference_f1(ref, said.pointing, truth, a_referent)}
        if isinstance(reply, TaskCorrect):
            return {"correct": True}
        return {}

    def after_correction(self, world: World, said: Said, failed: str | None) -> None:
        """Undo the corrected move in the world (a place that was put back already has nothing to undo)."""
        if isinstance(said, Pick):
            world.undo()
        elif isinstance(said, Place) and failed is None:
            world.undo_move()


_ANSWERS = (Exchange((ExplorationQuestion,), (Shown, NoHereItIs), "'Here it is. o3 o5'"),
            Exchange((ClarificationQuestion,), (Answer,), "'Yes.' or 'No.'"))

REFERENCE = TaskRules("reference", (
    Exchange((PointAnswer,), (Correct, NoHereItIs, ThisIs),
             "'Correct.', 'No. Here it is. o2 o5' or 'No. This is R. o4'", ends=True, correction=(ThisIs,)),
    *_ANSWERS,
))

REARRANGEMENT = TaskRules("rearrangement", (
    Exchange((Pick, Place), (None, ThisIs), SILENCE_OR_CORRECTION, correction=(ThisIs,)),
    Exchange((Execute, Sorry), (None,), "nothing"),
    Exchange((Finished,), (TaskCorrect, ThisIs),
             "'You have executed the task correctly.' (or 'Correct.') or 'No. This is R. o4'",
             ends_on=(TaskCorrect,), correction=(ThisIs,)),
    *_ANSWERS,
))

KINDS: Mapping[type, TaskRules] = {ShowMe: REFERENCE, Move: REARRANGEMENT, Put: REARRANGEMENT}


def rules_for(instruction: Message) -> TaskRules:
    """The turn rules of the task ``instruction`` starts."""
    for kind, rules in KINDS.items():
        if isinstance(instruction, kind):
            return rules
    raise ItlError(f"no task starts with {type(instruction).__name__}: expected 'Show me …', 'Move …' or 'Put …'")
