"""A person behind the Teacher protocol: the human (or a script of their words) replaces the oracle.

:class:`HumanTeacher` implements :class:`itl.interaction.teacher.Teacher`, so
:class:`~itl.interaction.env.ConversationEnv` runs unchanged with a person teaching.  The conversation
is driven from the keyboard, so the teacher does not block for input: the chat session hands it the
person's next words (:meth:`HumanTeacher.hear`, already parsed by the same English fragment and
message parser the simulated teacher's words go through) and then steps the environment, whose call
to :meth:`respond` returns them.  Given a list of replies up front it is a scripted teacher.

A person has no ground-truth model the environment could score against: a :class:`HumanTask`
carries no truth, so the environment reports no F1 and takes the person's "Correct." as the
judgement (reward +1, ``info["correct"]``).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass

from itl.interaction.actions import Pick, Place
from itl.interaction.turns import TaskRules, rules_for
from itl.interaction.world import World
from itl.language.messages import (
    Message,
    ShowMe,
)
from itl.logic.formula import RefExpr


@dataclass(frozen=True)
class HumanTask:
    """A task the person gave: its instruction and text, and no ground truth (the person judges)."""

    index: int
    scene_id: int
    message: Message
    text: str

    @property
    def instruction(self) -> Message:
        return self.message

    @property
    def ref(self) -> RefExpr | None:
        """r of a "Show me r." task."""
        return self.message.ref if isinstance(self.message, ShowMe) else None


class HumanTeacher:
    """The Teacher protocol for a person: :meth:`hear` their next words, then the env asks :meth:`respond`.

    ``replies`` (optional) queues a script of replies up front.  ``begin`` returns the task's
    instruction, which the person gave (the task is made from their words)."""

    def __init__(self, replies: Iterable[Message | None] = ()):
        self._queue: deque[Message | None] = deque(replies)
        self.world: World | None = None
        self.task: object | None = None
        self.rules: TaskRules | None = None

    def hear(self, reply: Message | None) -> None:
        """The person's next reply (None: they stay silent)."""
        self._queue.append(reply)

    @property
    def waiting(self) -> int:
        """Replies heard and not yet given."""
        return len(self._queue)

    def begin(self, world: World, task: object, *, seed: int | None = None) -> Message:
        self.world, self.task = world, task
        self.rules = rules_for(task.instruction)  # type: ignore[attr-defined]
        return task.instruction  # type: ignore[attr-defined]

    def respond(self, message: Message | Pick | Place) -> Message | None:
        if not self._queue:
            raise RuntimeError("HumanTeacher: the person has not replied yet (hear() their words first)")
        reply = self._queue[0]
        if self.rules is not None:
            self.rules.check_reply(message, reply)
        self._queue.popleft()
        return reply
