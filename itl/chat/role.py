"""What the ``:commands`` and the session's views need of a session, as a Protocol.

:mod:`~itl.chat.commands` and :mod:`~itl.chat.summary` are called by :class:`~itl.chat.session.Session`;
typing their argument with this Protocol instead of the class keeps the package's imports one-way
(no module of :mod:`itl.chat` imports one that imports it back, not even for annotations).
"""

from __future__ import annotations

from pathlib import Path
from typing import Protocol

from itl.belief.state import Belief
from itl.chat.conversation import Conversation
from itl.chat.memory import Memory
from itl.chat.reply import Reply
from itl.chat.stage import Stage
from itl.chat.teacher import HumanTask
from itl.chat.typos import Typo
from itl.interaction.actions import Pick, Place
from itl.interaction.agent import Agent
from itl.interaction.world import World
from itl.language.messages import Message


class ChatSession(Protocol):
    """The parts of :class:`~itl.chat.session.Session` its commands and views read or change."""

    agent: Agent
    stage: Stage
    memory: Memory
    conversation: Conversation
    typo: Typo | None
    closed: bool
    _said: list[str]
    _memory_at_start: bytes | None

    @property
    def belief(self) -> Belief: ...

    @property
    def objects(self) -> tuple[str, ...]: ...

    @property
    def world(self) -> World | None: ...

    @property
    def last_picture(self) -> Path | None: ...

    @property
    def memory_path(self) -> Path | None: ...

    @property
    def pending(self) -> Message | Pick | Place | None: ...

    @property
    def judged(self) -> int: ...

    @property
    def correct(self) -> int: ...

    @property
    def reward(self) -> float: ...

    @property
    def _tasks(self) -> list[HumanTask]: ...

    def say_text(self, said: Message | Pick | Place) -> str: ...

    def undo(self) -> Reply: ...

    def say(self, text: str) -> Reply: ...

    def _begin(self, memory: Path | None) -> list[str]: ...
