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
