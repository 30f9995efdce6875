"""One rollout: every protocol and the chat play a task through this loop (docs/method.md, Protocols).

    episode = Episode(agent, env, hooks=[trace])
    turns = episode.play()                # the simulated teacher: start, then move / step until it ends

A person drives the same episode one reply at a time (the chat): :meth:`Episode.start`, then
:meth:`Episode.move` for what the learner says next, and :meth:`Episode.step` once the person has replied.
Each step goes through the environment (the task kind's turn rules, :mod:`itl.interaction.turns`) and then
:meth:`Agent.observe <itl.interaction.agent.Agent.observe>`; what differs between protocols is
only what they record, through :class:`Hook` methods — the trace, an episode recorder, a SARSA trainer —
as Gymnasium's wrappers record episode statistics.  Limits on attempts and turns are environment wrappers
(:func:`itl.interaction.env.make_env`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from itl.dialogue.policy import Decision
from itl.dialogue.sarsa import Trainer
from itl.interaction.actions import Pick, Place
from itl.language.messages import Message, render

Said = Message | Pick | Place
Source = Callable[["Episode", Said, "Message | None"], "str | None"]


@dataclass(frozen=True)
class Turn:
    """One learner turn: what it said, the teacher's reply, the reward, the step's info and the question
    policy's decision behind it (None when none was computed)."""

    index: int
    said: Said
    reply: Message | None
    reward: float
    info: dict
    decision: Decision | None = None
    terminated: bool = False
    truncated: bool = False

    @property
    def ends(self) -> bool:
        return self.terminated or self.truncated


class Hook:
    """What a protocol records of an episode; every method is optional."""

    def on_begin(self, episode: Episode, instruction: Message, info: dict) -> None:
        """The task has started (the agent has begun it)."""

    def on_move(self, episode: Episode, said: Said, decision: Decision | None) -> None:
        """The learner is about to say ``said`` (``decision``: its question policy's, if one was computed)."""

    def on_turn(self, episode: Episode, turn: Turn) -> None:
        """The teacher has replied and the agent has observed the reply."""


def task_text(episode: Episode, said: Said, reply: Message | None) -> str | None:
    """The source of what a reply adds to Δ: the task's text (the protocols' default)."""
    return episode.task.text if episode.task is not None else None


def exchange_text(episode: Episode, said: Said, reply: Message | None) -> str:
    """The source as the exchange itself: "what the learner said / what the teacher replied"."""
    return f"{render(said)} / {render(reply) if reply else 'silence'}"  # type: ignore[arg-type]


@dataclass
class Episode:
    """One task of ``env`` played by ``agent`` (see the module docstring)."""

    agent: Any
    env: Any
    hooks: Sequence[Hook] = ()
    source: Source = task_text
    turns: list[Turn] = field(default_factory=list)
    instruction: Message | None = None
    info: dict = field(default_factory=dict)
    _decision: Decision | None = field(default=None, repr=False)

    @property
    def task(self) -> Any:
        return self.info.get("task")

    @property
    def done(self) -> bool:
        return bool(self.turns) and self.turns[-1].ends

    @property
    def reward(self) -> float:
        return sum(t.reward for t in self.turns)

    def start(self, *, seed: int | None = None, options: dict[str, Any] | None = None, new_scene: bool | None = None,
              source: str | None = None) -> Message:
        """Reset the environment to its next task (``options``: another one) and let the agent begin it
        (``new_scene``: override whether Δ resets; ``source``: the instruction's text in Δ)."""
        instruction, info = self.env.reset(seed=seed, options=options)
        self.instruction, self.info, self.turns = instruction, info, []
        begin = info if new_scene is None else {**info, "new_scene": new_scene}
        self.agent.begin(instruction, begin, source=source)
        for h in self.hooks:
            h.on_begin(self, instruction, info)
        return instruction

    def move(self) -> Said:
        """What the learner says or does next (its question policy may ask first)."""
        policy = self.agent.questions
        before = policy.decisions
        said = self.agent.act()
        self._decision = policy.last if policy.decisions != before else None
        for h in self.hooks:
            h.on_move(self, said, self._decision)
        return said

    def step(self, said: Said) -> Turn:
        """The teacher replies to ``said`` (through the environment); the agent observes the reply."""
        reply, reward, terminated, truncated, info = self.env.step(said)
        self.agent.observe(said, reply, info, source=self.source(self, said, reply))
        turn = Turn(len(self.turns), said, reply, float(reward), info, self._decision, terminated, truncated)
        self.turns.append(turn)
        self.info = {**self.info, **info}
        for h in self.hooks:
            h.on_turn(self, turn)
        return turn

    def play(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> list[Turn]:
        """The whole task with the environment's own teacher: start, then move and step until it ends."""
        self.start(seed=seed, options=options)
        while not self.done:
            self.step(self.move())
        return self.turns


class Sarsa(Hook):
    """Learn θ while playing (Algorithm 2): each turn's decision is updated towards the next one's, the
    last towards the episode's end."""

    def __init__(self, trainer: Trainer):
        self.trainer = trainer
        self._pending: tuple[Decision, float] | None = None

    def on_move(self, episode: Episode, said: Said, decision: Decision | None) -> None:
        if self._pending is not None:
            self.trainer.update(*self._pending, decision)
            self._pending = None

    def on_turn(self, episode: Episode, turn: Turn) -> None:
        if turn.decision is None:
            return
        if turn.ends:
            self.trainer.update(turn.decision, turn.reward, None)
        else:
            self._pending = (turn.decision, turn.reward)
