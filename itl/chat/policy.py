"""Where the learner's dialogue policy plugs into the chat: ask a question before acting, or act.

The chat calls ``policy.question(agent, instruction, asked)`` after every task instruction and after
every answer; a message ("Before that, show me R." / "Before that, is this R?" pointing at an object)
is said to the person, None means act now.  :class:`ActDirectly` (the default, used while no dialogue
policy exists) always acts.  The dialogue package (``itl/dialogue/``, DESIGN §10) plugs in by
passing any object with this ``question`` method to :class:`itl.chat.Session` (``policy=``); the
default is chosen in :func:`default_policy`.

The answers are stored with the same analyses the simulated teacher's answers get (DESIGN §4):
"Yes." / "No." to "is this r?" pointing at o ⇒ φ[x/o] / ¬φ[x/o]; "Here it is." pointing at D to
"show me r" ⇒ ξ(r, D) (ξ_sem or ξ_base by the agent's switches).  An agent that has its own
``observe_answer(question, reply, source=...)`` (the dialogue work may add one) is used instead.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

from itl.analysis.clarification import clarification_answer
from itl.analysis.reference import xi
from itl.interaction.agent import Agent
from itl.language.messages import Answer, ClarificationQuestion, ExplorationQuestion, HereItIs, Message
from itl.logic.formula import Formula


class QuestionPolicy(Protocol):
    def question(self, agent: Agent, instruction: Message, asked: Sequence[Message]) -> Message | None:
        """The question to ask before acting on ``instruction`` (``asked``: this task's questions so
        far), or None to act."""
        ...


class ActDirectly:
    """No dialogue policy: the learner never asks and acts at once."""

    def question(self, agent: Agent, instruction: Message, asked: Sequence[Message]) -> Message | None:
        return None


def default_policy() -> QuestionPolicy:
    """The policy a chat uses when none is given.  Plug the dialogue policy in here once it exists."""
    return ActDirectly()


def answer_formula(agent: Agent, question: Message, reply: Message) -> Formula | None:
    """What the answer to the learner's question adds to Δ (None: this agent stores no answers)."""
    b = agent.belief
    if b is None or not agent.spec.stores_answers:
        return None
    if isinstance(question, ClarificationQuestion) and isinstance(reply, Answer):
        (obj,) = question.pointing
        return clarification_answer(question.ref, obj, reply.yes, b.objects)
    if isinstance(question, ExplorationQuestion) and isinstance(reply, HereItIs):
        return xi(question.ref, reply.pointing, b.objects, semantic=agent.spec.semantic)
    raise TypeError(f"{reply!r} does not answer {question!r}")


def observe_answer(agent: Agent, question: Message, reply: Message, source: str | None = None) -> None:
    """Update the agent with the person's answer to its question."""
    own = getattr(agent, "observe_answer", None)
    if callable(own):
        own(question, reply, source=source)
        return
    f = answer_formula(agent, question, reply)
    if f is not None and agent.belief is not None:
        agent.belief.update(f, source=source)
        agent.updates += 1
