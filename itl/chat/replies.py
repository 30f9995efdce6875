"""The person's replies as the turn rules read them: what "Yes." and "Correct." mean after each learner move,
and the pointing checks that make a reply usable before anything changes (one line saying why, otherwise)."""

from __future__ import annotations

from itl.chat.reading import ChatInputError
from itl.interaction.actions import Pick, Place
from itl.language.generator import generate
from itl.language.lexicon import Lexicon
from itl.language.messages import (
    Answer,
    Correct,
    ExplorationQuestion,
    Finished,
    Message,
    NoHereItIs,
    PointAnswer,
    Shown,
    TaskCorrect,
    ThisIs,
)
from itl.logic.formula import RefExpr
from itl.logic.semantics import is_referent_set


def as_reply(message: Message, said: Message | Pick | Place) -> Message:
    """What the person's words mean as a reply to ``said``: "Here it is." answers "Before that, show me r.";
    "Yes." to the learner's answer is "Correct.", and "Yes." / "Correct." to "I have finished the task." is
    "You have executed the task correctly."."""
    if isinstance(message, NoHereItIs) and isinstance(said, ExplorationQuestion):
        return Shown(pointing=message.pointing)  # the simulated teacher's answer to "show me r"
    if isinstance(message, Answer) and message.yes and not message.pointing:
        if isinstance(said, PointAnswer):
            return Correct()
        if isinstance(said, Finished):
            return TaskCorrect()
    if isinstance(message, Correct) and isinstance(said, Finished) and not message.pointing:
        return TaskCorrect()
    return message


def check_pointing(said: Message, message: Message, task_ref: RefExpr | None, a_referent: str,
                   lexicon: Lexicon) -> None:
    """ChatInputError unless the reply points where it should: nowhere for "Correct." / "Yes." / "No.", at a
    possible referent for "Here it is." (not at what the learner pointed at), at a possible r_corr."""
    if isinstance(message, Correct | Answer) and message.pointing:
        word = "Correct." if isinstance(message, Correct) else "Yes." if message.yes else "No."
        raise ChatInputError(f"'{word}' does not point; write it without object ids")
    if isinstance(message, NoHereItIs | Shown):
        ref = said.ref if isinstance(said, ExplorationQuestion) else task_ref
        assert ref is not None
        d = set(message.pointing)
        if isinstance(said, PointAnswer) and d == set(said.pointing):
            raise ChatInputError("that is what the learner pointed at; say 'Correct.' if it is right")
        q = ref.quantifier
        if not (q.kind == "a" and a_referent == "set") and not is_referent_set(q, d, d):
            raise ChatInputError(f"{len(d)} object{'s' if len(d) != 1 else ''} cannot be "
                                 f"'{generate(ref, lexicon)}'; point at its referent")
    if isinstance(message, ThisIs) and isinstance(said, PointAnswer) and len(message.pointing) > 1:
        q = message.ref.quantifier
        if not is_referent_set(q, set(message.pointing), set(message.pointing)) and q.kind != "a":
            raise ChatInputError(f"{len(message.pointing)} objects cannot be '{generate(message.ref, lexicon)}'")


def check_move_correction(said: Message | Pick | Place, reply: ThisIs) -> None:
    """A correction during a move points at one object: the one picked, or the landmark used."""
    if len(reply.pointing) != 1:
        raise ChatInputError("a correction during a move points at one object: 'No. This is a red cube. o4'")
    (obj,) = reply.pointing
    if isinstance(said, Pick) and obj != said.object:
        raise ChatInputError(f"after a pick, point at the object it picked ({said.object}): "
                             f"'No. This is R. {said.object}'")
    if isinstance(said, Place) and obj != said.landmark:
        raise ChatInputError(f"after a place, point at the object it used as landmark ({said.landmark}): "
                             f"'No. This is R. {said.landmark}'")
