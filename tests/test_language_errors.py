"""Bad English: a ParseError naming the 1-based column of the offending word."""

import pytest

from itl.errors import ParseError
from itl.language import Lexicon, parse_message, parse_refexpr

CASES = [
    ("", 1, "empty"),
    ("   ", 1, "empty"),
    (".", 1, "empty"),
    ("red cube", 1, "missing determiner"),
    ("some red cube", 1, "unknown determiner"),
    ("to the left of a cube", 1, "determiner"),
    ("the one", 8, "missing head noun"),
    ("the two to the left of a cube", 9, "missing head noun"),
    ("every", 6, "missing head noun"),
    ("the red cube to the left of", 14, "dangling preposition"),
    ("a cube behind", 8, "dangling preposition"),
    ("the red cube in front of.", 14, "dangling preposition"),
    ("the cube to the left", 10, "incomplete preposition"),
    ("the cube in front the cone", 10, "incomplete preposition"),
    ("the -2 cubes", 5, "negative"),
    ("exactly -1 cubes", 9, "negative"),
    ("the 2.5 cubes", 5, "whole number"),
    ("exactly many cubes", 9, "expected a number"),
    ("at least cubes", 10, "expected a number"),
    ("all but", 8, "expected a number"),
    ("at cubes", 4, "at most"),
    ("three of the two cubes", 1, "more than"),
    ("two cubes", 1, "bare number"),
    ("two of three cubes", 8, "'the'"),
    ("the one cubes", 9, "singular"),
    ("a cubes", 3, "singular"),
    ("the cubes", 5, "singular"),
    ("every red cubes", 11, "singular"),
    ("the cube the cone", 10, "unexpected 'the'"),
    ("the red and blue cube", 9, "unexpected 'and'"),
    ("the cube's top", 9, "unexpected character"),
    ("a cube, a cone", 7, "unexpected character"),
    ("not not a cube", 5, "double negation"),
    ("a cube above not not a cone", 18, "double negation"),
    ("a not red cube", 3, "misplaced 'not'"),
    ("a red not cube", 7, "misplaced 'not'"),
    ("the cube not behind a cone", 10, "misplaced 'not'"),
    ("the cube not", 10, "misplaced 'not'"),
    ("every cube to the left of a cone not", 34, "misplaced 'not'"),
    ("not", 1, "dangling 'not'"),
    ("a cube below not", 14, "dangling 'not'"),
    ("not red cube", 5, "missing determiner"),
    ("not above a cube", 5, "unknown determiner"),
    ("a cube above", 8, "dangling preposition 'above'"),
    ("a cube to not the left of a cone", 8, "incomplete preposition"),
]


@pytest.mark.parametrize("text, column, words", CASES)
def test_error_column(text, column, words):
    with pytest.raises(ParseError) as info:
        parse_refexpr(text)
    assert info.value.column == column
    assert words in str(info.value)
    assert info.value.text == text


def test_multiword_plural_after_singular_determiner():
    with pytest.raises(ParseError) as info:
        parse_refexpr("the one granny smiths", Lexicon.default("fruit"))
    assert info.value.column == 9


@pytest.mark.parametrize("text, column", [
    ("Show me the red cube to the left of.", 22),
    ("Before that, is this a cubes? (points to o1)", 24),
    ("Move the cube to the left of the -3 cones.", 34),
    ("No. This is exactly many cubes.", 21),
])
def test_columns_inside_messages_refer_to_the_message(text, column):
    with pytest.raises(ParseError) as info:
        parse_message(text)
    assert info.value.column == column
    assert info.value.text == text


@pytest.mark.parametrize("text", ["Hello.", "", "Show me.", "Before that, is this a cube?", "Yes. (points to o1,)"])
def test_bad_messages(text):
    with pytest.raises(ParseError):
        parse_message(text)


def test_pointing_disagreement():
    with pytest.raises(ParseError):
        parse_message("No. Here it is. (points to o1)", pointing=("o2",))


@pytest.mark.parametrize("text, column, shown", [
    ("the one r\u0435d cube", 10, "'\u0435' (U+0435 CYRILLIC SMALL LETTER IE) in 'r\u0435d'"),  # a look-alike e
    ("the one red cub\u0435", 16, "'\u0435' (U+0435 CYRILLIC SMALL LETTER IE) in 'cub\u0435'"),
    ("\u0430 red cube", 1, "'\u0430' (U+0430 CYRILLIC SMALL LETTER A) in '\u0430'"),
    ("a red caf\u00e9", 10, "'\u00e9' (U+00E9 LATIN SMALL LETTER E WITH ACUTE) in 'caf\u00e9'"),
])
def test_non_ascii_letters_are_named_where_they_are(text, column, shown):
    with pytest.raises(ParseError) as info:
        parse_refexpr(text)
    assert info.value.column == column and not text[column - 1].isascii()
    assert f"unexpected character {shown}" in str(info.value)


@pytest.mark.parametrize("lf", [False, True])
def test_expressions_above_the_length_limit_are_refused(capsys, lf):
    """English is held to the same limit as LF (checked in itl.inputs), and the error states it."""
    from itl.cli import main
    from itl.inputs import MAX_EXPRESSION_CHARS

    text = "<_the_1_q x. red(x)" + " & red(x)" * 12_000 + ">" if lf else "the one red cube " + "very " * 24_000
    assert len(text) > MAX_EXPRESSION_CHARS
    assert main(["parse", text]) == 1
    err = capsys.readouterr().err.strip()
    assert err.endswith(f"column 100001: expression of {len(text):,} characters is longer than the limit of 100,000")
    short = "the one red cube " + "very " * 19_000  # below the limit: parsed
    assert main(["parse", short]) == 0
    capsys.readouterr()
