"""The person's line → a message: pointing by object ids, then the same parser the oracle's words use.

A person points by writing object ids after the sentence — "Here it is. o3 o5", "No. This is a red
cube. o4" — or with the rendered suffix "(points to o3, o5)".  The rest goes through
:func:`itl.language.messages.parse_message` (English fragment → LF), so a person's message is exactly
the message the simulated teacher would have produced.  "Here it is." (the answer to "Before that,
show me R.") is read as the language layer's :class:`NoHereItIs`.

Everything that cannot be read raises :class:`ChatInputError`, whose text is one line: what is wrong
and the accepted forms.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from itl.errors import ItlError, ParseError
from itl.language.lexicon import Lexicon
from itl.language.messages import (
    ClarificationQuestion,
    ExplorationQuestion,
    Finished,
    Message,
    PointAnswer,
    parse_message,
)

FORMS = "'Show me the two dotted cubes.' (:help lists everything you can say)"

_ID_LIKE = re.compile(r"^[A-Za-z]+[0-9]+$")  # o3, a12: an object id even if the scene has no such object
_HERE = re.compile(r"^\s*here\s+it\s+is\s*[.!]?\s*$", re.IGNORECASE)
_TOKEN = re.compile(r"[^\s,]+")
# a person's punctuation between the sentences of a reply: "No, here it is: o3" reads as "No. Here it is. o3"
_LOOSE = [(re.compile(r"^\s*(no|yes|correct)\s*[,!;:]\s*", re.IGNORECASE), r"\1. "),
          (re.compile(r"(here\s+it\s+is|this\s+is\s+[^,:;]+?)\s*[:;,]\s*$", re.IGNORECASE), r"\1.")]


class ChatInputError(ItlError):
    """A line the chat cannot use; its text is the one line shown to the person."""


def split_pointing(text: str, objects: Sequence[str]) -> tuple[str, tuple[str, ...]]:
    """(the sentence, the object ids written after it): trailing tokens that are object ids of the
    scene or look like one (letters then digits, e.g. ``o3``), separated by spaces or commas."""
    known = set(objects)
    tokens = list(_TOKEN.finditer(text))
    cut = len(text)
    ids: list[str] = []
    for m in reversed(tokens):
        word = m.group().rstrip(".;")
        if word and (word in known or _ID_LIKE.match(word)) and m.start() > 0:
            ids.append(word)
            cut = m.start()
        else:
            break
    body = text[:cut].rstrip(" ,:")
    if ids and not body.strip():  # only ids: that is not a sentence with pointing
        return text, ()
    return body, tuple(reversed(ids))


def read_message(text: str, objects: Sequence[str], lexicon: Lexicon | None = None, hint: str = FORMS) -> Message:
    """The teacher message ``text`` says, its pointing checked against the scene's ``objects``;
    ``hint`` is the accepted forms named when the line cannot be read."""
    body, pointing = split_pointing(text, objects)
    for pattern, repl in _LOOSE:
        body = pattern.sub(repl, body)
    unknown = [o for o in pointing if o not in objects]
    if unknown:
        raise ChatInputError(f"unknown object {unknown[0]!r}: the scene has {', '.join(objects)}")
    if len(set(pointing)) != len(pointing):
        dup = next(o for i, o in enumerate(pointing) if o in pointing[:i])
        raise ChatInputError(f"{dup} is pointed at twice")
    if _HERE.match(body):
        body = "No. Here it is."  # the one pointing answer the language layer has
    try:
        message = parse_message(body, pointing, lexicon)
    except ParseError as exc:
        reason = exc.reason
        if "needs pointing" in reason:
            raise ChatInputError(f"that needs pointing: write the object ids after it, e.g. '{_example(body)}'") from None
        where = f" (column {exc.column})" if exc.column and "unrecognised" not in reason else ""
        raise ChatInputError(f"cannot read {text.strip()!r}{where}: {_short(reason)}; say e.g. {hint}") from None
    for o in message.pointing:  # "(points to o9)" suffix
        if o not in objects:
            raise ChatInputError(f"unknown object {o!r}: the scene has {', '.join(objects)}")
    if isinstance(message, PointAnswer | ExplorationQuestion | ClarificationQuestion | Finished):
        raise ChatInputError("that is the learner's line, not the teacher's; say e.g. " + hint)
    return message


def _example(body: str) -> str:
    return f"{body.strip()} o2"


def _short(reason: str) -> str:
    return reason.split(": expected e.g.", 1)[0]
