"""What a chat session answers to one line of the person, and the error of a closed session."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from itl.errors import ItlError
from itl.interaction.actions import Pick, Place
from itl.language.messages import Message


@dataclass
class Reply:
    """What the session answers to one line: the text lines, the learner's message (if it spoke), the
    picture of its pointing (if any), whether the line was accepted, and whether the person left."""

    lines: list[str] = field(default_factory=list)
    said: Message | Pick | Place | None = None
    picture: Path | None = None
    accepted: bool = True
    quit: bool = False

    @property
    def text(self) -> str:
        return "\n".join(self.lines)

    def __str__(self) -> str:
        return self.text

    def __repr__(self) -> str:
        return self.text

    def _repr_pretty_(self, p: Any, cycle: bool) -> None:
        p.text(self.text)


class SessionClosed(ItlError):
    """``say`` on a session that was closed (its simulator is released, its memory saved)."""


def refused(line: str) -> Reply:
    """A line the session cannot use: one line saying why, and nothing changed."""
    return Reply([line], accepted=False)


def first_line(exc: Exception) -> str:
    """The first line of an error's message (a contradiction's explanation can run over several)."""
    return (str(exc).strip().splitlines() or [""])[0]
