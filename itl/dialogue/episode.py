"""One "Show me r." task played through a :class:`~itl.interaction.env.ConversationEnv` by an agent
with a :class:`~itl.dialogue.learner.DialogueLearner`, turn by turn, optionally learning θ (SARSA).

The same loop serves training (a :class:`~itl.dialogue.sarsa.SarsaTrainer`) and evaluation (none), so
what is learned is exactly what is played.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from itl.dialogue.policy import Decision
from itl.dialogue.sarsa import SarsaTrainer
from itl.language.messages import Message, render


@dataclass(frozen=True)
class Turn:
    """One learner turn: the decision, what was said, the teacher's reply and the reward."""

    index: int
    decision: Decision
    said: Message
    reply: Message | None
    reward: float


def play_task(agent: Any, env: Any, *, seed: int | None = None, trainer: SarsaTrainer | None = None
              ) -> tuple[list[Turn], dict]:
    """Play the env's next task; returns the turns and the last step's info (truth, correct, f1)."""
    instruction, info = env.reset(seed=seed)
    agent.begin(instruction, info)
    said = agent.act()
    decision = agent.dialogue.last
    turns: list[Turn] = []
    while True:
        reply, reward, terminated, truncated, step = env.step(said)
        agent.observe(said, reply, step, source=f"{render(said)} / {render(reply) if reply else 'silence'}")
        turns.append(Turn(len(turns), decision, said, reply, float(reward)))
        if terminated or truncated:
            if trainer is not None:
                trainer.update(decision, reward, None)
            return turns, step
        said = agent.act()
        following = agent.dialogue.last
        if trainer is not None:
            trainer.update(decision, reward, following)
        decision = following
