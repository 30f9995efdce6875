"""The turns of a chat: the experiments' one rollout, driven one reply at a time by a person.

Each task the person gives is an :class:`~itl.interaction.rollout.Episode` of the same environment, agent
and turn rules as the experiments (:mod:`itl.interaction.turns`), with a :class:`~itl.chat.teacher.HumanTeacher`
behind the Teacher protocol: :meth:`Conversation.learner_turn` lets the learner speak until it waits for the
person (announcements need no reply; a pick or place is carried out in the world first, so that the person
sees it), and :meth:`Conversation.reply` hands the person's reply to the episode.  What a reply adds to Δ is
the agent's own analysis (:meth:`~itl.interaction.agent.Agent.analyse`), checked against Δ before anything
changes, so a contradicting reply is refused with the belief, the world and the conversation as they were.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from itl.chat.reading import ChatInputError
from itl.chat.replies import as_reply, check_move_correction, check_pointing
from itl.chat.reply import Reply
from itl.chat.stage import Stage
from itl.chat.teacher import HumanTask, HumanTeacher
from itl.interaction.actions import Pick, Place
from itl.interaction.agent import Agent
from itl.interaction.env import make_env
from itl.interaction.rollout import Episode
from itl.interaction.tasks import Stream
from itl.interaction.turns import REFERENCE, ReplyError, TaskRules
from itl.language.generator import generate
from itl.language.lexicon import Lexicon
from itl.language.messages import (
    Answer,
    Correct,
    Execute,
    Message,
    Move,
    NoHereItIs,
    PointAnswer,
    Put,
    Shown,
    Sorry,
    TaskCorrect,
    ThisIs,
    render,
)
from itl.language.vocabulary import RELATION_PHRASES

Said = Message | Pick | Place


class Conversation:
    """The tasks of a chat and the turn they are at (see the module docstring)."""

    def __init__(self, agent: Agent, stage: Stage, lexicon: Lexicon):
        self.agent, self.stage, self.lexicon = agent, stage, lexicon
        self.teacher = HumanTeacher()
        self.tasks: list[HumanTask] = []
        # a rearranged scene stays as the learner left it: the person sees the result and goes on from there
        self.env = make_env(Stream(stage.worlds, self.tasks), self.teacher, restore=False)
        self.episode: Episode | None = None
        self.task: HumanTask | None = None
        self.pending: Said | None = None  # the learner's last message, awaiting a reply
        self.turn = 0
        self.judged = self.correct = 0
        self.reward = 0.0
        self._hinted = False

    @property
    def rules(self) -> TaskRules:
        return self.env.rules or REFERENCE

    @property
    def moving(self) -> bool:
        return self.task is not None and isinstance(self.task.message, Move)

    def expected(self, said: Said) -> str:
        """How the person may answer ``said``."""
        return self.rules.expected(said)

    def say_text(self, said: Said) -> str:
        """How the chat shows one of the learner's messages or moves."""
        if isinstance(said, Pick):
            return f"(picks up {said.object})"
        if isinstance(said, Place):
            return f"(puts it down {' '.join(RELATION_PHRASES[said.relation])} {said.landmark})"
        return render(said, self.lexicon)

    def status(self, learned: bool, *, done: bool = False) -> str:
        b = self.agent.belief
        assert b is not None
        what = "task over" if done else "belief updated" if learned else "nothing stored: this learner does not analyse that"
        words = ", ".join(b.vocabulary) or "none"
        return (f"({what} · words: {words} · |Δ| = {len(b.delta)} · you judged {self.correct} of "
                f"{self.judged} tasks correct · reward {self.reward:+.1f})")

    # ---- tasks ----------------------------------------------------------------------------------
    def start(self, message: Message) -> Reply:
        """The person gives a task: refused early if its Φ(t) contradicts Δ; an unfinished one is dropped."""
        if isinstance(message, Put):
            raise ChatInputError("'Put …' tasks are not supported in the chat yet (its scenes have no basket the "
                                 "learner can see); give a 'Show me …' or 'Move …' task")
        if message.pointing:
            raise ChatInputError("a task does not point; write it without object ids")
        text = render(message, self.lexicon)
        self.agent.check_task(message, source=text)  # refuse early
        lines = self.drop()
        world = self.stage.world
        assert world is not None
        task = HumanTask(len(self.tasks), world.scene_id, message, text)
        self.tasks.append(task)
        self.task, self.pending = task, None
        self.episode = Episode(self.agent, self.env, source=lambda _e, said, reply: self._source(said, reply))
        self.episode.start(options={"task": task.index}, new_scene=False, source=task.text)  # the session starts scenes
        reply = self.learner_turn()
        reply.lines[:0] = lines
        return reply

    def drop(self) -> list[str]:
        """Drop the task in progress (if any): an object the learner holds is put back where it was."""
        if self.pending is None:
            return []
        world = self.stage.world
        if world is not None and world.holding is not None:
            world.undo()
        self.pending = None
        return [f"(the unfinished task '{self.task.text}' is dropped)"]  # type: ignore[union-attr]

    def leave_scene(self) -> list[str]:
        """A new scene: the task in progress (if any) is left behind."""
        lines = [] if self.pending is None else [f"(the unfinished task '{self.task.text}' is dropped)"]  # type: ignore[union-attr]
        self.task, self.pending, self.episode = None, None, None
        self.agent.asked = []
        return lines

    def _source(self, said: Said, reply: Message | None) -> str:
        """Δ's record of what a reply adds: the reply, then what it answered."""
        if self.moving:
            about = f"{self.say_text(said)} · {self.task.text}"  # type: ignore[union-attr]
        else:
            about = self.task.text if isinstance(said, PointAnswer) else render(said, self.lexicon)  # type: ignore[union-attr]
        return f"{render(reply, self.lexicon) if reply is not None else '(silence)'} [{about}]"

    # ---- the learner's turns ----------------------------------------------------------------------
    def learner_turn(self, lines: Sequence[str] = ()) -> Reply:
        """The learner speaks until it waits for the person: a question, its answer, a pick or place (carried
        out and shown), or "I have finished the task."; announcements need no reply."""
        assert self.task is not None and self.episode is not None
        lines = list(lines)
        while True:
            try:
                said = self.episode.move()
            except ValueError:  # no referent in its MAP model: nothing to point at
                if self.moving:
                    raise
                self.pending = None
                return Reply([f"learner: I cannot find {generate(self.task.ref, self.lexicon)} here."])
            self.turn += 1
            text = self.say_text(said)
            if isinstance(said, Execute | Sorry):
                lines.append(f"learner: {text}")
                self.teacher.hear(None)
                self.episode.step(said)
                continue
            return self._waiting(said, text, lines)

    def _waiting(self, said: Said, text: str, lines: list[str]) -> Reply:
        pointed: tuple[str, ...] = ()
        if isinstance(said, Pick):
            pointed = (said.object,)
        elif isinstance(said, Place):
            pointed = (self.stage.world.holding, said.landmark)  # type: ignore[union-attr,assignment]
        elif isinstance(said, Message):
            pointed = said.pointing
        if isinstance(said, Pick | Place) and "placement_failed" in self.env.perform(said):
            text += " (no collision-free place: put back)"
        self.pending = said
        lines.append(f"learner: {text}")
        picture: Path | None = None
        if self.moving or pointed:
            picture = self.stage.picture(f"turn-{self.turn:03d}.png", pointed, f"learner: {text}")
            lines.append(f"         picture: {picture}")
        if isinstance(said, Pick | Place) and not self._hinted:
            self._hinted = True  # once a session: how to stay silent
            lines.append("         (an empty line if that is right, or 'No. This is R. oN')")
        return Reply(lines, said=said, picture=picture)

    # ---- the person's replies -------------------------------------------------------------------
    def reply(self, message: Message | None) -> Reply:
        """The person replies to the learner's pending message (None: silence after a pick or place)."""
        said, task, episode = self.pending, self.task, self.episode
        assert said is not None and task is not None and episode is not None
        if message is not None:
            message = as_reply(message, said)
        try:
            self.rules.check_reply(said, message)
        except ReplyError:
            if isinstance(said, PointAnswer) and isinstance(message, Answer):
                raise ChatInputError("say which objects it is: 'No. Here it is. o2 o5' (or 'No. This is R. o4')") from None
            raise ChatInputError(f"the learner said '{self.say_text(said)}'; answer with {self.expected(said)}") from None
        if not self.moving:
            check_pointing(said, message, task.ref, self.agent.a_referent, self.lexicon)  # type: ignore[arg-type]
        elif isinstance(message, ThisIs):
            check_move_correction(said, message)
        elif isinstance(message, Shown | NoHereItIs):
            check_pointing(said, message, None, self.agent.a_referent, self.lexicon)  # type: ignore[arg-type]
        elif isinstance(message, Correct | Answer | TaskCorrect) and message.pointing:
            raise ChatInputError(f"'{render(message, self.lexicon)}' does not point; write it without object ids")
        # what the reply adds to Δ, refused now if it contradicts Δ: before the world or the belief moves
        learned = self.agent.check(said, message, source=self._source(said, message)) is not None
        self.teacher.hear(message)
        turn = episode.step(said)
        self.reward += turn.reward
        self.pending = None
        if not self.moving:
            if not isinstance(said, PointAnswer):
                return self.learner_turn()
            self.judged += 1
            self.correct += int(bool(turn.info.get("correct")))
            return Reply([self.status(learned)])
        lines = [self.status(learned)] if isinstance(turn.reply, ThisIs | Shown | NoHereItIs) else []
        if turn.ends:
            self.judged += 1
            self.correct += int(bool(turn.info.get("correct")))
            if turn.truncated:
                lines.append(f"(the learner stops after {turn.info['attempts']} corrections; give another task)")
            lines.append(self.status(False, done=True))
            return Reply(lines)
        return self.learner_turn(lines)
