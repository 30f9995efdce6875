"""Keeping a script in step with the learner: a line that answers the wrong move stops the script.

A script is written for the moves the author expected: with the dialogue policy on (``--question-policy
eig``) the learner may ask where the script expected it to act, or act where the script answers a
question.  The chat itself is lenient (a new task drops the unfinished one; "Here it is. o3" also
corrects an answer), so a script out of step would drift silently, every later line answering the
wrong move.  :func:`out_of_step` names the mismatch instead, before the line is used.  In a script
the replies are read strictly: "Here it is. o3" answers "Before that, show me R."; "No. Here it is.
o3" corrects an answer; "Yes." / "No." answer "Before that, is this R?" only.
"""

from __future__ import annotations

import re

from itl.chat.reading import ChatInputError, read_message
from itl.chat.session import Session
from itl.chat.typos import yes_or_no
from itl.interaction.actions import Pick, Place
from itl.language.messages import (
    Answer,
    ClarificationQuestion,
    Correct,
    ExplorationQuestion,
    Finished,
    Message,
    Move,
    NoHereItIs,
    PointAnswer,
    Put,
    ShowMe,
    Shown,
    TaskCorrect,
    ThisIs,
)

_SAYS_NO = re.compile(r"^\s*no\b", re.IGNORECASE)
QUESTIONS_HINT = "a script of fixed replies needs --question-policy never (the learner then never asks)"


def _line_kind(message: Message, line: str) -> str:
    if isinstance(message, ShowMe | Move | Put):
        return "task"
    if isinstance(message, NoHereItIs | Shown):
        return "correction" if _SAYS_NO.match(line) else "shown"
    if isinstance(message, Answer):
        return "yes/no"
    if isinstance(message, Correct):
        return "correct"
    if isinstance(message, TaskCorrect):
        return "task correct"
    if isinstance(message, ThisIs):
        return "this is"
    return "other"


_DOES = {"task": "gives a new task", "shown": "answers a question ('Here it is.')",
         "correction": "corrects an answer ('No. Here it is.')", "yes/no": "answers a yes/no question",
         "correct": "judges an answer correct", "task correct": "judges a finished move",
         "this is": "corrects the learner ('No. This is …')", "other": "says something else"}


def _allowed(said: object) -> tuple[str, set[str]]:
    """(what the learner did, the line kinds that reply to it)."""
    if isinstance(said, PointAnswer):
        return "acted", {"correct", "correction", "this is"}
    if isinstance(said, ExplorationQuestion):
        return "asked a question", {"shown"}
    if isinstance(said, ClarificationQuestion):
        return "asked a yes/no question", {"yes/no"}
    if isinstance(said, Pick):
        return f"picked up {said.object}", {"this is"}
    if isinstance(said, Place):
        return "put the object down", {"this is"}
    if isinstance(said, Finished):
        return "finished the move", {"task correct", "correct", "this is"}
    return "spoke", set()


def out_of_step(session: Session, line: str, where: str) -> str | None:
    """Why the script line ``where`` ("script lesson.txt line 4") does not answer what the learner (or the chat) last said, or None
    when it does or when it is not a reply at all (the session then judges it as usual)."""
    text = line.strip()
    if text.startswith(":"):
        return None
    if session.typo is not None:
        if yes_or_no(text) is None:
            return (f"{where} does not answer the chat's question about '{session.typo.line}': "
                    f"{session.typo.question}; the next line of a script answers it with yes or no")
        return None
    said = session.pending
    if said is None or not text:
        return None
    try:
        message = read_message(text, session.objects, session.lexicon)
    except ChatInputError:
        return None  # unreadable: refused by the session as bad input, the script goes on
    kind = _line_kind(message, text)
    did, replies = _allowed(said)
    if kind in replies:
        return None
    about_questions = kind in ("shown", "yes/no") or isinstance(said, ExplorationQuestion | ClarificationQuestion)
    hint = f"; {QUESTIONS_HINT}" if about_questions else ""
    return (f"{where} {_DOES[kind]} but the learner {did}: '{session.say_text(said)}' "
            f"(expected {session.conversation.expected(said)}){hint}")
