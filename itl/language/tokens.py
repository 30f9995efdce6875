"""Tokenizer: lowercase words with their 1-based column in the original text."""

from __future__ import annotations

import re
from dataclasses import dataclass

from itl.errors import ParseError
from itl.inputs import check_length, describe_char
from itl.language.vocabulary import NUMERAL, WORD

_TOKEN = re.compile(r"\S+")


@dataclass(frozen=True, slots=True)
class Token:
    word: str  # lowercased
    column: int  # 1-based column in the full text


def tokenize(text: str, start: int = 0, end: int | None = None) -> list[Token]:
    """Split ``text[start:end]`` into tokens, ignoring one final period.

    Columns are relative to the whole ``text`` so that errors inside a message point at the
    right character.  Punctuation other than the final period, and letters outside ASCII, are errors;
    so is a text longer than :data:`itl.inputs.MAX_EXPRESSION_CHARS`.
    """
    check_length(text)
    end = len(text) if end is None else end
    span = text[start:end].rstrip()
    if span.endswith("."):
        span = span[:-1]
    tokens: list[Token] = []
    for match in _TOKEN.finditer(span):
        word = match.group().lower()
        column = start + match.start() + 1
        if not (WORD.fullmatch(word) or NUMERAL.fullmatch(word)):
            raw = match.group()  # words are ASCII: a look-alike letter (Cyrillic е) is the bad one
            bad = next((i for i, ch in enumerate(raw) if not (ch.isascii() and ch.isalnum())), 0)
            raise ParseError(f"unexpected character {describe_char(raw[bad])} in {raw!r}", text, column + bad)
        tokens.append(Token(word, column))
    return tokens
