"""English fragment: parser (English -> LF), generator (labels/LF -> English), conversation messages.

Data flow: text --tokens--> :class:`Description` (Det Mod* Head [PP]) --> :class:`RefExpr` LF, and
back.  Closed-class words live in :mod:`.vocabulary`; multiword nouns and modifier order in the
domain lexicon (``kb/lexicon_<domain>.pl``, :mod:`.lexicon`).
"""

from itl.language.description import Description
from itl.language.generator import GenerationError, describe, generate, generate_labels, order_labels
from itl.language.lexicon import Lexicon
from itl.language.messages import (
    Answer,
    ClarificationQuestion,
    Correct,
    Execute,
    ExplorationQuestion,
    Finished,
    Message,
    Move,
    NoHereItIs,
    PointAnswer,
    Put,
    ShowMe,
    Shown,
    Sorry,
    TaskCorrect,
    ThisIs,
    parse_message,
    render,
)
from itl.language.parser import parse_description, parse_refexpr

__all__ = [
    "Answer", "ClarificationQuestion", "Correct", "Description", "Execute", "ExplorationQuestion", "Finished",
    "GenerationError", "Lexicon", "Message", "Move", "NoHereItIs", "PointAnswer", "Put", "ShowMe", "Shown", "Sorry",
    "TaskCorrect", "ThisIs", "describe", "generate", "generate_labels", "order_labels", "parse_description",
    "parse_message", "parse_refexpr", "render",
]
