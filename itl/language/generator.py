"""Logical form / labels -> English referential expressions (inverse of :mod:`itl.language.parser`).

Two entry points:

* :func:`generate` realises a :class:`~itl.logic.formula.RefExpr` (or a :class:`Description`)
  *literally*: symbols in the order of the LF, the last unary atom as the head noun, "not" before a
  negated restrictor (``<Q x. neg(φ)>`` -> "not Q φ").  This is the
  exact inverse of the parser: ``parse_refexpr(generate(r)) == r`` for every LF the parser makes.
* :func:`describe` / :func:`generate_labels` start from a quantifier and a *set* of symbols and put
  them in canonical order: textures, unknown symbols (alphabetical), colours, other nouns, head.
  The head is a noun of the lexicon (a shape in the blocks domain, "granny smith" in the fruit
  domain), else ``object`` ("the one red object").  ``object`` among other symbols is dropped.

Number agreement: the head is plural unless the quantifier is ``a``, ``every`` or counts exactly one
(for "n of the m": m = 1).  ``a``/``an`` follows inflect.  Counts one..ten are words, others digits.
Every output is read back by the parser; text that would read differently (a symbol that inflect
takes for a plural, words that collide with a multiword noun) raises :class:`GenerationError`.
"""

from __future__ import annotations

from collections.abc import Iterable

from itl.language.description import Description
from itl.language.lexicon import Lexicon
from itl.language.morphology import article, plural, singular
from itl.language.parser import parse_description
from itl.language.vocabulary import NEGATION, RELATION_PHRASES, is_content_word, number_word
from itl.logic.formula import OBJECT, RefExpr
from itl.logic.quantifiers import Quantifier

_RANK = {"texture": 0, None: 1, "colour": 2, "shape": 3, "noun": 3}


class GenerationError(ValueError):
    """A logical form that the English fragment cannot express exactly."""


def generate(expr: RefExpr | Description, lexicon: Lexicon | None = None) -> str:
    """English for a referential expression, e.g. "the two red cubes to the left of a cone"."""
    lexicon = Lexicon.default() if lexicon is None else lexicon
    if isinstance(expr, RefExpr):
        try:
            description = Description.from_refexpr(expr)
        except ValueError as err:
            raise GenerationError(str(err)) from err
    else:
        description = expr
    text = " ".join(_realise(description, lexicon))
    try:
        back = parse_description(text, lexicon)
    except ValueError as err:
        raise GenerationError(f"cannot express {description} in English: {text!r} does not parse ({err})") from err
    if back != description:
        raise GenerationError(f"cannot express {description} in English: {text!r} reads back as {back}")
    return text


def describe(quantifier: Quantifier | str, symbols: Iterable[str], relation: str | None = None,
             landmark: Description | None = None, lexicon: Lexicon | None = None,
             negated: bool = False) -> Description:
    """A description in canonical modifier order from a set of labels (see module docstring);
    ``negated`` puts "not" before it."""
    lexicon = Lexicon.default() if lexicon is None else lexicon
    if isinstance(quantifier, str):
        quantifier = Quantifier.from_symbol(quantifier)
    ordered = order_labels(symbols, lexicon)
    if not ordered or not lexicon.is_noun(ordered[-1]):
        ordered = (*ordered, OBJECT)
    return Description(quantifier, ordered, relation, landmark, negated)


def order_labels(symbols: Iterable[str], lexicon: Lexicon | None = None) -> tuple[str, ...]:
    """Labels in the canonical modifier order: textures, unknown symbols (alphabetical), colours,
    then the nouns (shapes, ...); ``object`` is dropped.  E.g. {cube, red, dotted} -> dotted, red, cube."""
    lexicon = Lexicon.default() if lexicon is None else lexicon
    labels = set(symbols) - {OBJECT}
    nouns = sorted((s for s in labels if lexicon.is_noun(s)), key=lambda s: (lexicon.rank(s), s))
    modifiers = sorted(labels - set(nouns), key=lambda s: (_RANK[lexicon.word_class(s)], lexicon.rank(s), s))
    return (*modifiers, *nouns)


def generate_labels(quantifier: Quantifier | str, symbols: Iterable[str], relation: str | None = None,
                    landmark: Description | None = None, lexicon: Lexicon | None = None,
                    negated: bool = False) -> str:
    """English for ``quantifier`` + labels, e.g. (_the_2_q, {cube, red, dotted}) -> "the two dotted red cubes"."""
    return generate(describe(quantifier, symbols, relation, landmark, lexicon, negated), lexicon)


def is_plural(quantifier: Quantifier) -> bool:
    """Whether the head noun after this quantifier is plural."""
    if quantifier.kind in ("a", "every"):
        return False
    count = quantifier.m if quantifier.kind == "of_the" else quantifier.n
    return count != 1


def determiner(quantifier: Quantifier) -> str:
    """The determiner words; for ``a`` the article is chosen later from the next word."""
    kind, n, m = quantifier.kind, quantifier.n, quantifier.m
    if kind in ("a", "every", "both"):
        return kind
    if kind == "of_the":
        return f"{number_word(n or 0)} of the {number_word(m or 0)}"
    return f"{kind.replace('_', ' ')} {number_word(n or 0)}"


def _realise(description: Description, lexicon: Lexicon) -> list[str]:
    many = is_plural(description.quantifier)
    words = [w for s in description.symbols[:-1] for w in _spell(s, lexicon, False, modifier=True)]
    words += _spell(description.symbols[-1], lexicon, many, modifier=False)
    det = determiner(description.quantifier)
    if det == "a":
        det = article(" ".join(words))
    out = [NEGATION, det, *words] if description.negated else [det, *words]
    if description.relation is not None:
        assert description.landmark is not None
        out += [*RELATION_PHRASES[description.relation], *_realise(description.landmark, lexicon)]
    return out


def _spell(symbol: str, lexicon: Lexicon, many: bool, modifier: bool) -> list[str]:
    declared = lexicon.spelling(symbol, many)
    if declared is not None:
        return list(declared)
    if not is_content_word(symbol):
        raise GenerationError(f"symbol {symbol!r} has no English spelling: it is not a content word; declare "
                              f"multiword symbols in the domain lexicon")
    if modifier:
        return [symbol]
    if singular(symbol) is not None:
        raise GenerationError(f"noun {symbol!r} reads as a plural; declare it with noun/1 in the domain lexicon")
    return [plural(symbol) if many else symbol]
