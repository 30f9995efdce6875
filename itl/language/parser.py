"""English -> logical form for referential expressions ``[not] Det Mod* Head [PP]`` (docs/method.md, Semantics).

``PP`` is a spatial preposition followed by a referential expression, which may itself start with
``not``.  ``not`` negates the expression it starts (see :mod:`itl.language.description`); it is
allowed once there and nowhere else ("not not ...", "a not red cube", "a cube not behind a cone"
are errors naming the column of the offending ``not``).

A hand-written recursive-descent parser over :mod:`itl.language.tokens`; every error is a
:class:`~itl.errors.ParseError` naming the 1-based column of the offending word (one past the end
of the text when the expression stops too early).

Number agreement, checked loosely:

* singular determiners — ``a``/``an``, ``every``, bare ``the`` and any count of one (``the one``,
  ``exactly one``, ``one of the one``) — take the head as written, and reject a head that inflect
  reads as a plural ("the one cubes");
* every other determiner (``all``, ``both``, counts other than one, ``n of the m`` with m ≠ 1)
  singularises a plural head and also accepts a singular one ("the two cube").

Multiword nouns of the lexicon are matched greedily before single words, anywhere in ``Mod* Head``.
"""

from __future__ import annotations

from dataclasses import dataclass

from itl.errors import ParseError
from itl.language.description import Description
from itl.language.lexicon import Lexicon
from itl.language.morphology import singular
from itl.language.tokens import Token, tokenize
from itl.language.vocabulary import NEGATION, NUMBER_WORDS, NUMERAL, RELATION_PHRASES, is_content_word
from itl.logic.formula import RefExpr
from itl.logic.quantifiers import Quantifier

_DETERMINERS = "a, an, every, all, the, the n, both, exactly n, at most n, at least n, all but n or n of the m"


def parse_refexpr(text: str, lexicon: Lexicon | None = None) -> RefExpr:
    """The LF ``<Q x.φ>`` of an English referential expression ("the two red cubes")."""
    return parse_description(text, lexicon).to_refexpr()


def parse_description(text: str, lexicon: Lexicon | None = None) -> Description:
    """The surface structure of a referential expression (see :class:`Description`)."""
    return parse_span(text, 0, len(text), lexicon)


def parse_span(text: str, start: int, end: int, lexicon: Lexicon | None = None) -> Description:
    """Parse ``text[start:end]`` as a whole referential expression; columns refer to ``text``."""
    tokens = tokenize(text, start, end)
    if not tokens:
        raise ParseError("empty referential expression", text, start + 1)
    parser = _Parser(text, tokens, Lexicon.default() if lexicon is None else lexicon, start + len(text[start:end].rstrip()))
    description = parser.refexpr()
    if not parser.at_end():
        token = parser.peek()
        if token.word == NEGATION:
            raise parser.misplaced_not(token)
        raise ParseError(f"unexpected {token.word!r} after the referential expression", text, token.column)
    return description


@dataclass
class _Parser:
    text: str
    tokens: list[Token]
    lexicon: Lexicon
    end_index: int  # 0-based index just past the span (its 1-based column is end_index + 1)
    pos: int = 0

    # ---- token helpers --------------------------------------------------------------------
    def at_end(self) -> bool:
        return self.pos >= len(self.tokens)

    def peek(self, ahead: int = 0) -> Token:
        index = self.pos + ahead
        return self.tokens[index] if index < len(self.tokens) else Token("", self.end_index + 1)

    def next(self) -> Token:
        token = self.peek()
        self.pos += 1
        return token

    def error(self, message: str, token: Token) -> ParseError:
        return ParseError(message, self.text, token.column)

    def expect(self, word: str, context: str) -> Token:
        token = self.next()
        if token.word != word:
            got = f"got {token.word!r}" if token.word else "the expression ends"
            raise self.error(f"expected {word!r} {context}, {got}", token)
        return token

    def misplaced_not(self, token: Token) -> ParseError:
        return self.error(f"misplaced {NEGATION!r}: it negates a whole referential expression and goes before "
                          f"its determiner ('not a red cube', 'a cube behind not a cone')", token)

    # ---- grammar ---------------------------------------------------------------------------
    def refexpr(self) -> Description:
        """``[not] Det Mod* Head [PP]``."""
        negated = self.peek().word == NEGATION
        if negated:
            not_token = self.next()
            if self.peek().word == NEGATION:
                raise self.error(f"double negation {NEGATION + ' ' + NEGATION!r}: the English fragment has "
                                 f"{NEGATION!r} once before a referential expression", self.peek())
            if self.at_end():
                raise self.error(f"dangling {NEGATION!r}: expected a referential expression after it", not_token)
        start = self.pos
        quantifier, singular_only = self.determiner()
        det = " ".join(t.word for t in self.tokens[start:self.pos])
        symbols = self.noun_phrase(singular_only, det)
        relation = self.relation()
        if relation is None:
            return Description(quantifier, symbols, negated=negated)
        if self.at_end():
            raise self.error(f"dangling preposition {' '.join(RELATION_PHRASES[relation[0]])!r}: expected a "
                             f"referential expression after it", relation[1])
        return Description(quantifier, symbols, relation[0], self.refexpr(), negated=negated)

    def determiner(self) -> tuple[Quantifier, bool]:
        """The quantifier and whether it takes a singular noun."""
        first = self.next()
        word = first.word
        if word in ("a", "an"):
            return Quantifier("a"), True
        if word == "every":
            return Quantifier("every"), True
        if word == "both":
            return Quantifier("both"), False
        if word == "all":
            if self.peek().word == "but":
                self.next()
                n = self.number("after 'all but'")
                return Quantifier("all_but", n), n == 1
            return Quantifier("every"), False
        if word == "the":
            if self._looks_numeric(self.peek()):
                n = self.number("after 'the'")
                return Quantifier("the", n), n == 1
            return Quantifier("the", 1), True
        if word == "exactly":
            n = self.number("after 'exactly'")
            return Quantifier("exactly", n), n == 1
        if word == "at":
            bound = self.next()
            if bound.word not in ("most", "least"):
                raise self.error("expected 'at most n' or 'at least n'", bound)
            n = self.number(f"after 'at {bound.word}'")
            return Quantifier(f"at_{bound.word}", n), n == 1
        if self._looks_numeric(first):
            self.pos -= 1
            n_token = self.peek()
            n = self.number("")
            if self.peek().word != "of":
                raise self.error(f"a bare number is not a determiner: say 'the {word}', 'exactly {word}' "
                                 f"or '{word} of the m'", n_token)
            self.next()
            self.expect("the", f"in '{word} of the m'")
            m_word = self.peek().word
            m = self.number(f"after '{word} of the'")
            if n > m:
                raise self.error(f"'{word} of the {m_word}': {word} is more than {m_word}", n_token)
            return Quantifier("of_the", n, m), m == 1
        if is_content_word(word):
            raise self.error(f"missing determiner before {word!r}: expected {_DETERMINERS}", first)
        raise self.error(f"unknown determiner {word!r}: expected {_DETERMINERS}", first)

    @staticmethod
    def _looks_numeric(token: Token) -> bool:
        return token.word in NUMBER_WORDS or bool(NUMERAL.fullmatch(token.word))

    def number(self, context: str) -> int:
        token = self.next()
        word = token.word
        if word in NUMBER_WORDS:
            return NUMBER_WORDS[word]
        if word.isdigit():
            return int(word)
        if NUMERAL.fullmatch(word):
            problem = "negative count" if word.startswith("-") else "count that is not a whole number"
            raise self.error(f"{problem} {word!r} {context}".rstrip(), token)
        got = repr(word) if word else "the end of the expression"
        raise self.error(f"expected a number (one..ten or digits) {context}, got {got}", token)

    def noun_phrase(self, singular_only: bool, det: str) -> tuple[str, ...]:
        """``Mod* Head`` -> symbols, head last, multiword nouns grouped greedily."""
        start = self.pos
        while not self.at_end() and is_content_word(self.peek().word):
            self.pos += 1
        words = [t.word for t in self.tokens[start:self.pos]]
        if not self.at_end() and self.peek().word == NEGATION:
            raise self.misplaced_not(self.peek())
        if not words:
            token = self.peek()
            got = f"got {token.word!r}" if token.word else "the expression ends"
            raise self.error(f"missing head noun after {det!r}: {got}", token)
        groups: list[tuple[str, bool | None, Token]] = []  # symbol, declared plural (None: plain word), token
        i = 0
        while i < len(words):
            hit = self.lexicon.match(words, i)
            if hit is None:
                groups.append((words[i], None, self.tokens[start + i]))
                i += 1
            else:
                groups.append((hit.symbol, hit.plural, self.tokens[start + i]))
                i += hit.length
        head, declared_plural, head_token = groups[-1]
        if declared_plural is None:
            sg = singular(head)
            is_plural, head = sg is not None, sg or head
        else:
            is_plural = declared_plural
        if singular_only and is_plural:
            raise self.error(f"{det!r} takes a singular noun, got the plural {head_token.word!r}", head_token)
        return (*(g[0] for g in groups[:-1]), head)

    def relation(self) -> tuple[str, Token] | None:
        """A spatial preposition, if one starts here."""
        first = self.peek()
        for relation, phrase in RELATION_PHRASES.items():
            if first.word == phrase[0] and all(self.peek(k).word == w for k, w in enumerate(phrase)):
                self.pos += len(phrase)
                return relation, first
        if first.word in ("to", "in"):
            raise self.error("incomplete preposition: expected 'to the left of', 'to the right of' or 'in front of'",
                             first)
        return None

