"""The agent's side of a dialogue task: which actions it may take now, and the choice among them.

:class:`DialogueLearner` is attached to an :class:`~itl.interaction.agent.Agent` (``agent.dialogue``);
the agent delegates its turn to :meth:`DialogueLearner.act` when its switches say it asks questions.
The candidates are the act — "I think you are asking for this." pointing at R̂, the referent of r in
MAP_{w_g}(b) — first, then every question of :func:`~itl.dialogue.questions.candidate_questions` not yet
asked in this task.  The first decision of a task is greedy, later ones ε-greedy with ``epsilon``
(0 outside training: Algorithm 2).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from itl.dialogue.actions import Act, Action, is_question, message_of
from itl.dialogue.policy import Decision, Policy
from itl.dialogue.questions import candidate_questions, check_questions
from itl.errors import ItlError
from itl.language.messages import Message, ShowMe


@dataclass
class DialogueLearner:
    policy: Policy
    questions: str = "code"
    epsilon: float = 0.0
    asked: list[Action] = field(default_factory=list)
    decisions: list[Decision] = field(default_factory=list)

    def __post_init__(self) -> None:
        check_questions(self.questions)

    def begin_task(self) -> None:
        self.asked.clear()
        self.decisions.clear()

    @property
    def last(self) -> Decision | None:
        return self.decisions[-1] if self.decisions else None

    def candidates(self, agent: Any) -> list[Action]:
        """The act on the agent's current "Show me r." and, if it asks questions, the questions left."""
        if not isinstance(agent.instruction, ShowMe):
            raise ItlError(f"agent {agent.name}: no 'Show me r.' task to decide on")
        ref = agent.instruction.ref
        act: Action = Act(agent.answer(ref), ref)
        if not agent.spec.asks_questions:
            return [act]
        return [act, *candidate_questions(ref, agent.belief.objects, self.asked, self.questions)]

    def act(self, agent: Any) -> Message:
        """Decide (greedy first, then ε-greedy), remember a question as asked, return what to say."""
        epsilon = self.epsilon if self.decisions else 0.0
        decision = self.policy.decide(agent.belief, self.candidates(agent), epsilon=epsilon)
        self.decisions.append(decision)
        if is_question(decision.action):
            self.asked.append(decision.action)
        return message_of(decision.action)
