"""Conversation messages (docs/method.md, Protocols): dataclasses, rendering to English and parsing back.

Each message may carry ``pointing``: a tuple of object ids the speaker points at.  Rendered text
shows it as a suffix, ``"No. This is the one red cube. (points to o3)"``; :func:`parse_message`
accepts that suffix or a ``pointing`` argument.  Referential expressions inside messages are
:class:`~itl.logic.formula.RefExpr` logical forms, realised by :mod:`itl.language.generator`.

``Move`` splits at the *first* spatial preposition, so its moved object R1 cannot itself hold a PP
(the landmark R2 can); rendering such an R1 raises ValueError.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import ClassVar

from itl.errors import ParseError
from itl.language.description import Description
from itl.language.generator import generate
from itl.language.lexicon import Lexicon
from itl.language.parser import parse_span
from itl.language.vocabulary import RELATION_PHRASES
from itl.logic.formula import RefExpr
from itl.logic.quantifiers import Quantifier

_OBJECT_ID = re.compile(r"[A-Za-z0-9_\-]+")


@dataclass(frozen=True, kw_only=True)
class Message:
    """Base class; ``speaker`` is "teacher" or "learner"."""

    pointing: tuple[str, ...] = field(default=())
    speaker: ClassVar[str] = "teacher"
    needs_pointing: ClassVar[bool] = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "pointing", tuple(self.pointing))
        for oid in self.pointing:
            if not isinstance(oid, str) or not _OBJECT_ID.fullmatch(oid):
                raise ValueError(f"{type(self).__name__}: bad object id {oid!r} in pointing")
        if self.needs_pointing and not self.pointing:
            raise ValueError(f"{type(self).__name__} needs pointing at one or more objects")


@dataclass(frozen=True)
class ShowMe(Message):
    """Teacher's reference task: "Show me R."."""

    ref: RefExpr


@dataclass(frozen=True)
class Move(Message):
    """Teacher's rearrangement task: "Move R1 to the left of R2." (or right of / in front of / behind / above / below)."""

    target: RefExpr
    relation: str
    landmark: RefExpr

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.relation not in RELATION_PHRASES:
            raise ValueError(f"Move: unknown relation {self.relation!r}; expected one of {sorted(RELATION_PHRASES)}")


THE_BASKET = Description(Quantifier("the", 1), ("basket",)).to_refexpr()


@dataclass(frozen=True)
class Put(Message):
    """Teacher's fruit task: "Put R inside the basket."."""

    target: RefExpr
    container: RefExpr = THE_BASKET


@dataclass(frozen=True)
class ExplorationQuestion(Message):
    """Learner: "Before that, show me R."."""

    ref: RefExpr
    speaker: ClassVar[str] = "learner"


@dataclass(frozen=True)
class ClarificationQuestion(Message):
    """Learner, pointing: "Before that, is this R?"."""

    ref: RefExpr
    speaker: ClassVar[str] = "learner"
    needs_pointing: ClassVar[bool] = True


@dataclass(frozen=True)
class NoHereItIs(Message):
    """Teacher's correction of a reference, pointing at the true referent: "No. Here it is."."""

    needs_pointing: ClassVar[bool] = True


@dataclass(frozen=True)
class Shown(Message):
    """Teacher's answer to an exploration question, pointing at r_exp's referent: "Here it is."
    (no "No.": nothing was wrong)."""

    needs_pointing: ClassVar[bool] = True


@dataclass(frozen=True)
class ThisIs(Message):
    """Teacher's correction during execution, pointing: "No. This is R."."""

    ref: RefExpr
    needs_pointing: ClassVar[bool] = True


@dataclass(frozen=True)
class Correct(Message):
    """Teacher: "Correct."."""


@dataclass(frozen=True)
class Answer(Message):
    """Teacher's answer to a clarification question: "Yes." / "No."."""

    yes: bool


@dataclass(frozen=True)
class Finished(Message):
    """Learner: "I have finished the task."."""

    speaker: ClassVar[str] = "learner"


@dataclass(frozen=True)
class Execute(Message):
    """Learner, deciding to act on a rearrangement task: "Okay. Let's try to execute the task."."""

    speaker: ClassVar[str] = "learner"


@dataclass(frozen=True)
class Sorry(Message):
    """Learner, after a correction during execution: "Sorry. Let's try again."."""

    speaker: ClassVar[str] = "learner"


@dataclass(frozen=True)
class TaskCorrect(Message):
    """Teacher: "You have executed the task correctly."."""


@dataclass(frozen=True)
class PointAnswer(Message):
    """Learner's answer, pointing: "I think you are asking for this."."""

    speaker: ClassVar[str] = "learner"
    needs_pointing: ClassVar[bool] = True


# ---- rendering ---------------------------------------------------------------------------------

_RELATION_TEXT = {rel: " ".join(words) for rel, words in RELATION_PHRASES.items()}


def render(message: Message, lexicon: Lexicon | None = None) -> str:
    """English text of a message, with a ``(points to o1, o2)`` suffix when it points."""
    def ref(expr: RefExpr) -> str:
        return generate(expr, lexicon)

    match message:
        case ShowMe():
            text = f"Show me {ref(message.ref)}."
        case Move():
            if Description.from_refexpr(message.target).landmark is not None:
                raise ValueError("Move: the moved object cannot have a PP of its own (the text would be ambiguous)")
            text = f"Move {ref(message.target)} {_RELATION_TEXT[message.relation]} {ref(message.landmark)}."
        case Put():
            container = "the basket" if message.container == THE_BASKET else ref(message.container)
            text = f"Put {ref(message.target)} inside {container}."
        case ExplorationQuestion():
            text = f"Before that, show me {ref(message.ref)}."
        case ClarificationQuestion():
            text = f"Before that, is this {ref(message.ref)}?"
        case NoHereItIs():
            text = "No. Here it is."
        case Shown():
            text = "Here it is."
        case ThisIs():
            text = f"No. This is {ref(message.ref)}."
        case Correct():
            text = "Correct."
        case Answer():
            text = "Yes." if message.yes else "No."
        case Finished():
            text = "I have finished the task."
        case Execute():
            text = "Okay. Let's try to execute the task."
        case Sorry():
            text = "Sorry. Let's try again."
        case TaskCorrect():
            text = "You have executed the task correctly."
        case PointAnswer():
            text = "I think you are asking for this."
        case _:
            raise TypeError(f"render: not a message: {message!r}")
    if message.pointing:
        text += f" (points to {', '.join(message.pointing)})"
    return text


# ---- parsing -----------------------------------------------------------------------------------

_REL = "|".join(r"\s+".join(words) for words in RELATION_PHRASES.values())
_POINTING = re.compile(r"\s*\(\s*points\s+to\s+(?P<ids>[^()]*)\)\s*$", re.IGNORECASE)
_RELATION_OF = {tuple(words): rel for rel, words in RELATION_PHRASES.items()}

Builder = Callable[[dict[str, RefExpr], re.Match[str], tuple[str, ...]], Message]


def _frame(template: str) -> re.Pattern[str]:
    """``"show me {r}."`` -> a regex: words separated by whitespace, final punctuation optional."""
    parts = []
    for piece in re.split(r"(\{\w+\}|\s+|[.,?])", template.strip()):
        if not piece or piece.isspace():
            parts.append(r"\s+" if piece else "")
        elif piece == "{rel}":
            parts.append(f"(?P<rel>{_REL})")
        elif piece.startswith("{"):
            parts.append(f"(?P<{piece[1:-1]}>.+?)")
        else:
            parts.append(re.escape(piece))
    pattern = "".join(parts)
    if template.endswith((".", "?")):
        pattern = pattern[: -len(re.escape(template[-1]))] + rf"\s*{re.escape(template[-1])}?"
    return re.compile(rf"^\s*{pattern}\s*$", re.IGNORECASE)


_FRAMES: list[tuple[re.Pattern[str], Builder]] = [
    (_frame("show me {r}."), lambda r, m, p: ShowMe(r["r"], pointing=p)),
    (_frame("move {r1} {rel} {r2}."),
     lambda r, m, p: Move(r["r1"], _RELATION_OF[tuple(m["rel"].lower().split())], r["r2"], pointing=p)),
    (_frame("put {r1} inside {r2}."), lambda r, m, p: Put(r["r1"], r["r2"], pointing=p)),
    (_frame("before that, show me {r}."), lambda r, m, p: ExplorationQuestion(r["r"], pointing=p)),
    (_frame("before that, is this {r}?"), lambda r, m, p: ClarificationQuestion(r["r"], pointing=p)),
    (_frame("no. here it is."), lambda r, m, p: NoHereItIs(pointing=p)),
    (_frame("here it is."), lambda r, m, p: Shown(pointing=p)),
    (_frame("no. this is {r}."), lambda r, m, p: ThisIs(r["r"], pointing=p)),
    (_frame("correct."), lambda r, m, p: Correct(pointing=p)),
    (_frame("yes."), lambda r, m, p: Answer(True, pointing=p)),
    (_frame("no."), lambda r, m, p: Answer(False, pointing=p)),
    (_frame("i have finished the task."), lambda r, m, p: Finished(pointing=p)),
    (_frame("okay. let's try to execute the task."), lambda r, m, p: Execute(pointing=p)),
    (_frame("sorry. let's try again."), lambda r, m, p: Sorry(pointing=p)),
    (_frame("you have executed the task correctly."), lambda r, m, p: TaskCorrect(pointing=p)),
    (_frame("i think you are asking for this."), lambda r, m, p: PointAnswer(pointing=p)),
]


def parse_message(text: str, pointing: tuple[str, ...] = (), lexicon: Lexicon | None = None) -> Message:
    """The message a text expresses; ``pointing`` (or a ``(points to ...)`` suffix) is attached."""
    body_end = len(text)
    suffix = _POINTING.search(text)
    if suffix is not None:
        body_end = suffix.start()
        ids = tuple(i.strip() for i in suffix["ids"].split(","))
        if not all(_OBJECT_ID.fullmatch(i) for i in ids):
            raise ParseError(f"bad object ids in {suffix.group().strip()!r}", text, suffix.start("ids") + 1)
        if pointing and tuple(pointing) != ids:
            raise ParseError(f"pointing {tuple(pointing)} disagrees with the text's {ids}", text, suffix.start() + 1)
        pointing = ids
    body = text[:body_end]
    for pattern, build in _FRAMES:
        match = pattern.match(body)
        if match is None:
            continue
        refs = {name: parse_span(text, match.start(name), match.end(name), lexicon).to_refexpr()
                for name in match.groupdict() if name != "rel"}
        try:
            return build(refs, match, tuple(pointing))
        except ValueError as err:
            raise ParseError(str(err), text, None) from err
    if not body.strip():
        raise ParseError("empty message", text, 1)
    raise ParseError("unrecognised message: expected e.g. 'Show me R.', 'Move R1 to the left of R2.', "
                     "'Before that, is this R?', 'No. This is R.', 'Correct.'", text, 1)
