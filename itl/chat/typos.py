"""Catching a mistyped word before it becomes a new word: "yelow" is one edit from "yellow".

Every content word is a predicate symbol, so a typo would silently teach the learner a new word.
Before a line that brings a new word is used, the chat asks "did you mean 'yellow'?" when the word
is one edit (an insertion, a deletion, a substitution or a transposition of two neighbouring letters)
away from a word it knows: the closed-class words, the domain lexicon's concept words and the words
already learned.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass

from itl.language.lexicon import Lexicon
from itl.language.messages import Message
from itl.language.morphology import plural, singular
from itl.language.vocabulary import CLOSED_CLASS

YES = frozenset({"yes", "y"})
NO = frozenset({"no", "n"})
_WORD = re.compile(r"[A-Za-z][A-Za-z0-9]*")


def one_edit_apart(a: str, b: str) -> bool:
    """Whether ``a`` and ``b`` differ by exactly one insertion, deletion, substitution or
    transposition of adjacent characters (the optimal-string-alignment distance is 1)."""
    if a == b or abs(len(a) - len(b)) > 1:
        return False
    if len(a) == len(b):
        diff = [i for i, (x, y) in enumerate(zip(a, b, strict=True)) if x != y]
        if len(diff) == 1:
            return True
        return len(diff) == 2 and diff[1] == diff[0] + 1 and a[diff[0]] == b[diff[1]] and a[diff[1]] == b[diff[0]]
    short, long = (a, b) if len(a) < len(b) else (b, a)
    i = next((k for k, (x, y) in enumerate(zip(short, long, strict=False)) if x != y), len(short))
    return short[i:] == long[i + 1:]


def known_words(lexicon: Lexicon, learned: Iterable[str]) -> dict[str, int]:
    """Every spelling the chat knows → its preference (0 learned, 1 lexicon, 2 closed-class):
    singular and plural forms, and each word of a multiword noun ("granny smith")."""
    words: dict[str, int] = {}

    def add(word: str, rank: int) -> None:
        if word and rank < words.get(word, 3):
            words[word] = rank

    for symbol in learned:
        for part in symbol.split("_"):
            add(part, 0)
            add(plural(part), 0)
    for symbol in lexicon.symbols():
        spelt = lexicon.spellings.get(symbol)
        forms = [*spelt[0], *spelt[1]] if spelt is not None else [*symbol.split("_"), plural(symbol)]
        for word in forms:
            add(word, 1)
    for word in CLOSED_CLASS:
        add(word, 2)
    return words


def message_symbols(message: Message) -> set[str]:
    """The concept symbols (unary predicates) a message's referring expressions use."""
    symbols: set[str] = set()
    for name in ("ref", "target", "landmark", "container"):
        ref = getattr(message, name, None)
        if ref is not None:
            symbols |= {p for p, arity in ref.rstr.predicates() if arity == 1}
    return symbols


@dataclass(frozen=True)
class Typo:
    """A word of ``line`` that looks mistyped: ``word`` as written, ``suggestion`` the known word."""

    line: str
    word: str
    suggestion: str

    @property
    def question(self) -> str:
        return f"did you mean '{self.suggestion}'? (yes / no: '{self.word}' is a new word)"

    @property
    def corrected(self) -> str:
        """``line`` with the first occurrence of the word (as a whole word) replaced."""
        pattern = re.compile(rf"(?<![A-Za-z0-9]){re.escape(self.word)}(?![A-Za-z0-9])", re.IGNORECASE)
        return pattern.sub(self.suggestion, self.line, count=1)


def find_typo(line: str, body: str, new_symbols: set[str], known: dict[str, int]) -> Typo | None:
    """The first word of ``body`` (the sentence of ``line``, without its pointing) that spells one of
    ``new_symbols`` and is one edit from a ``known`` word; the nearest-ranked suggestion."""
    if not new_symbols:
        return None
    for m in _WORD.finditer(body):
        word = m.group().lower()
        if word in known or (word not in new_symbols and singular(word) not in new_symbols):
            continue
        close = [k for k in known if one_edit_apart(word, k)]
        if close:
            same_number = word.endswith("s")
            best = min(close, key=lambda k: (k.endswith("s") != same_number, known[k], k))
            return Typo(line, m.group(), best)
    return None


def yes_or_no(text: str) -> bool | None:
    """True for a yes, False for a no ("Yes.", "n", …), None for anything else."""
    word = text.strip().rstrip(".!").strip().lower()
    return True if word in YES else False if word in NO else None
