"""What the learner can do in a dialogue turn: commit to an answer (:class:`Act`) or ask a question.

Questions are the language layer's messages (:class:`ExplorationQuestion` "Before that, show me r_exp.",
:class:`ClarificationQuestion` "Before that, is this a p?" pointing at o).  An :class:`Act` carries the
message the learner would say — "I think you are asking for this." pointing at R̂ for reference
resolution, or a protocol's own (rearrangement: "Okay. Let's try to execute the task.") — and, when
the act answers "Show me r.", the expression r whose referent the teacher's feedback reveals.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from itl.language.messages import ClarificationQuestion, ExplorationQuestion, Message, render
from itl.logic.formula import RefExpr

Question = ExplorationQuestion | ClarificationQuestion


@dataclass(frozen=True)
class Act:
    """The learner acts on the task: ``message`` is what it says; ``ref`` the task's r (None when the
    protocol supplies the act's value and answers itself)."""

    message: Message
    ref: RefExpr | None = None


Action = Act | ExplorationQuestion | ClarificationQuestion


def is_question(action: Any) -> bool:
    return isinstance(action, ExplorationQuestion | ClarificationQuestion)


def message_of(action: Action) -> Message:
    """What the learner says for ``action``."""
    return action.message if isinstance(action, Act) else action


def action_kind(action: Action) -> str:
    """``act``, ``exploration`` or ``clarification`` (the turns table's ``kind``)."""
    if isinstance(action, Act):
        return "act"
    return "exploration" if isinstance(action, ExplorationQuestion) else "clarification"


def action_text(action: Action) -> str:
    """The English of ``action`` (with its pointing)."""
    return render(message_of(action))
