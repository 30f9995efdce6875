"""Domain lexicon: multiword nouns, irregular plurals and modifier classes, read from ``kb/``.

A lexicon never restricts what can be said (every non-closed-class word is a content word); it only
says how some symbols are *spelt* ("granny smith" -> ``granny_smith``) and, for generation, in which
order modifiers go (texture, colour, noun).  The file format is ProbLog facts, see
``kb/lexicon_fruit.pl``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import itl_kb

from itl.errors import ParseError
from itl.language.morphology import plural
from itl.language.vocabulary import WORD, is_content_word

#: modifier classes in generation order; unknown symbols go after textures, before colours
CLASSES = ("texture", "colour", "shape", "noun")
NOUN_CLASSES = frozenset({"shape", "noun"})

Words = tuple[str, ...]


@dataclass(frozen=True, slots=True)
class Match:
    """A lexicon phrase found in a word sequence."""

    symbol: str
    length: int
    plural: bool


@dataclass(frozen=True)
class Lexicon:
    """Spellings (symbol -> singular and plural words) and classes (symbol -> (class, rank))."""

    spellings: Mapping[str, tuple[Words, Words]] = field(default_factory=dict)
    classes: Mapping[str, tuple[str, int]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        phrases: dict[Words, tuple[str, bool]] = {}
        for symbol, (sg, pl) in self.spellings.items():
            for words, is_plural in ((sg, False), (pl, True)):
                if not words or not all(is_content_word(w) for w in words):
                    raise ValueError(f"lexicon: {symbol!r} is spelt {' '.join(words)!r}, which is not all content words")
                old = phrases.get(words)
                if old is not None and old[0] != symbol:
                    raise ValueError(f"lexicon: {' '.join(words)!r} spells both {old[0]!r} and {symbol!r}")
                if old is None or not is_plural:  # invariant plurals ("red delicious") read as singular
                    phrases[words] = (symbol, is_plural and words != sg)
        for symbol, (cls, _) in self.classes.items():
            if cls not in CLASSES:
                raise ValueError(f"lexicon: unknown class {cls!r} of {symbol!r}")
        object.__setattr__(self, "_phrases", phrases)
        object.__setattr__(self, "_longest", max((len(p) for p in phrases), default=0))

    # ---- construction -------------------------------------------------------------------
    @classmethod
    def from_file(cls, path: str | Path) -> Lexicon:
        """Read ``noun/1``, ``noun/2``, ``plural/2``, ``texture/1``, ``colour/1``, ``shape/1`` facts."""
        from problog.errors import ProbLogError
        from problog.program import PrologFile

        path = Path(path)
        try:
            clauses = list(PrologFile(str(path)))
        except ProbLogError as err:
            raise ParseError(f"{path}: {err}", "", None) from err
        nouns: dict[str, Words] = {}
        plurals: dict[str, Words] = {}
        classes: dict[str, tuple[str, int]] = {}
        for clause in clauses:
            name, args = clause.functor, [_atom_or_string(a, path, clause) for a in clause.args]
            symbol = args[0] if args else ""
            if not WORD.fullmatch(symbol.replace("_", "a")):
                raise ParseError(f"{path}: {clause}: {symbol!r} is not a predicate symbol", "", None)
            if name == "noun" and len(args) in (1, 2):
                nouns[symbol] = tuple((args[1] if len(args) == 2 else symbol.replace("_", " ")).split())
                classes[symbol] = ("noun", len(classes))
            elif name == "plural" and len(args) == 2:
                plurals[symbol] = tuple(args[1].split())
            elif name in CLASSES and len(args) == 1:
                classes[symbol] = (name, len(classes))
            else:
                raise ParseError(f"{path}: unknown lexicon fact {clause}", "", None)
        for symbol in plurals:
            if symbol not in nouns:
                raise ParseError(f"{path}: plural/2 for {symbol!r}, which has no noun/1 or noun/2 fact", "", None)
        spellings = {s: (sg, plurals.get(s, (*sg[:-1], plural(sg[-1])))) for s, sg in nouns.items()}
        try:
            return cls(spellings, classes)
        except ValueError as err:
            raise ParseError(f"{path}: {err}", "", None) from err

    @classmethod
    def default(cls, domain: str = "blocks") -> Lexicon:
        """The lexicon ``kb/lexicon_<domain>.pl`` (cached)."""
        return _default(domain)

    def merge(self, *others: Lexicon) -> Lexicon:
        """A lexicon with the entries of all (later ones win on conflicts of class)."""
        spellings, classes = dict(self.spellings), dict(self.classes)
        for other in others:
            spellings.update(other.spellings)
            classes.update(other.classes)
        return Lexicon(spellings, classes)

    # ---- queries ------------------------------------------------------------------------
    def match(self, words: Sequence[str], start: int) -> Match | None:
        """The longest declared phrase at ``words[start:]`` (greedy), if any."""
        phrases: dict[Words, tuple[str, bool]] = self._phrases  # type: ignore[attr-defined]
        for length in range(min(self._longest, len(words) - start), 0, -1):  # type: ignore[attr-defined]
            hit = phrases.get(tuple(words[start:start + length]))
            if hit is not None:
                return Match(hit[0], length, hit[1])
        return None

    def spelling(self, symbol: str, plural: bool = False) -> Words | None:
        """The declared words of ``symbol``, or None if it is spelt as itself."""
        entry = self.spellings.get(symbol)
        return None if entry is None else entry[1 if plural else 0]

    def word_class(self, symbol: str) -> str | None:
        entry = self.classes.get(symbol)
        return None if entry is None else entry[0]

    def rank(self, symbol: str) -> int:
        """Position of the symbol in its lexicon file (orders symbols within a class)."""
        entry = self.classes.get(symbol)
        return -1 if entry is None else entry[1]

    def is_noun(self, symbol: str) -> bool:
        return self.word_class(symbol) in NOUN_CLASSES

    def symbols(self) -> Iterable[str]:
        return set(self.spellings) | set(self.classes)


def _atom_or_string(term: object, path: Path, clause: object) -> str:
    text = str(term)
    if text.startswith('"') and text.endswith('"') and len(text) >= 2:
        return text[1:-1].lower()
    if getattr(term, "args", ()):
        raise ParseError(f"{path}: {clause}: expected an atom or a string, got {text}", "", None)
    return text


@cache
def _default(domain: str) -> Lexicon:
    return Lexicon.from_file(itl_kb.path(f"lexicon_{domain}.pl"))
