"""Closed-class words of the English fragment (docs/method.md, Semantics).

Everything here is grammar: determiners, number words, negation and spatial prepositions.  Any other word
is a content word and becomes a predicate symbol, so there is deliberately no list of nouns or
adjectives in this module.
"""

from __future__ import annotations

import re

from itl.logic.model import SPATIAL_RELATIONS

NUMBER_WORDS: dict[str, int] = {
    "one": 1, "two": 2, "three": 3, "four": 4, "five": 5,
    "six": 6, "seven": 7, "eight": 8, "nine": 9, "ten": 10,
}
WORD_FOR_NUMBER: dict[int, str] = {n: w for w, n in NUMBER_WORDS.items()}

#: spatial relation symbol -> the words that express it before a landmark
_PHRASES = {"left": ("to", "the", "left", "of"), "right": ("to", "the", "right", "of"),
            "front": ("in", "front", "of"), "behind": ("behind",), "above": ("above",), "below": ("below",)}
RELATION_PHRASES: dict[str, tuple[str, ...]] = {r: _PHRASES[r] for r in SPATIAL_RELATIONS}
RELATIONS = frozenset(SPATIAL_RELATIONS)

#: "not R" negates the referential expression R (its restrictor: <Q x. neg(φ)>)
NEGATION = "not"

DETERMINER_WORDS = frozenset({"a", "an", "every", "all", "the", "both", "exactly", "at", "most", "least", "but"})
PREPOSITION_WORDS = frozenset({"to", "of", "left", "right", "in", "front", "behind", "above", "below", "inside"})
#: function words outside the fragment; reserved so they are never mistaken for content words
OTHER_FUNCTION_WORDS = frozenset({"and", "or", "no", "this", "that", "these", "those", "some", "any"})

CLOSED_CLASS = (DETERMINER_WORDS | PREPOSITION_WORDS | OTHER_FUNCTION_WORDS | frozenset(NUMBER_WORDS)
                | frozenset({NEGATION}))

#: shape of a content word; symbols must also be valid ProbLog atoms
WORD = re.compile(r"[a-z][a-z0-9]*")
#: anything that looks like an attempt at a numeral (digits, signed, decimal)
NUMERAL = re.compile(r"[+-]?\d+(?:\.\d+)?")


def is_content_word(word: str) -> bool:
    """Whether ``word`` (lowercase) is an open-class word, i.e. a predicate symbol."""
    return bool(WORD.fullmatch(word)) and word not in CLOSED_CLASS


def number_word(n: int) -> str:
    """English for a count: a word for one..ten, digits otherwise."""
    return WORD_FOR_NUMBER.get(n, str(n))
