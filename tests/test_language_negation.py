"""'not' and 'above'/'below' in the English fragment: exemplars, `itl parse`, messages, LF text.

One exemplar is the thesis's Appendix A verbatim ("not a block above a sphere.");
the others below are written in the same style (the NAACL 2022 expression shapes) with their LFs in
thesis notation, typed by hand.
"""

from __future__ import annotations

import pytest

from itl.cli import main
from itl.errors import ParseError
from itl.language import Description, GenerationError, Move, ShowMe, ThisIs, generate, parse_message, parse_refexpr
from itl.language import render as render_message
from itl.logic.formula import Atom, Not, Var
from itl.logic.notation import parse_lf_refexpr, to_string
from itl.logic.quantifiers import Quantifier as Q

EXEMPLARS = [
    ("not a block above a sphere.", "<_a_q x. neg(_a_q x1.(sphere(x1), block(x) ∧ above(x, x1)))>"),  # thesis Appendix A
    ("the one red cube.", "<_the_1_q x. red(x) ∧ cube(x)>"),
    ("a semicircle below both blue pentagons.",
     "<_a_q x. _both_q x1.(blue(x1) ∧ pentagon(x1), semicircle(x) ∧ below(x, x1))>"),
    ("the one blue circle above the one red object.",
     "<_the_1_q x. _the_1_q x1.(red(x1) ∧ object(x1), blue(x) ∧ circle(x) ∧ above(x, x1))>"),
    ("a circle to the left of the four pentagons.", "<_a_q x. _the_4_q x1.(pentagon(x1), circle(x) ∧ left(x, x1))>"),
    ("exactly one magenta semicircle to the right of a blue pentagon.",
     "<_exactly_1_q x. _a_q x1.(blue(x1) ∧ pentagon(x1), magenta(x) ∧ semicircle(x) ∧ right(x, x1))>"),
    ("every green square in front of at least two ellipses.",
     "<_every_q x. _at_least_2_q x1.(ellipse(x1), green(x) ∧ square(x) ∧ front(x, x1))>"),
    ("two of the three yellow triangles behind all but one pentagon.",
     "<_2_of_the_3_q x. _all_but_1_q x1.(pentagon(x1), yellow(x) ∧ triangle(x) ∧ behind(x, x1))>"),
    ("not the one red square above every magenta star.",
     "<_the_1_q x. neg(_every_q x1.(magenta(x1) ∧ star(x1), red(x) ∧ square(x) ∧ above(x, x1)))>"),
    ("at most two circles below not a grey square.",
     "<_at_most_2_q x. _a_q x1.(¬(grey(x1) ∧ square(x1)), circle(x) ∧ below(x, x1))>"),
]


@pytest.mark.parametrize("text, lf", EXEMPLARS)
def test_itl_parse_gives_the_thesis_logical_form(capsys, text, lf):
    assert main(["parse", text]) == 0
    assert capsys.readouterr().out.strip() == lf
    assert parse_refexpr(text) == parse_lf_refexpr(lf)


@pytest.mark.parametrize("text, lf", EXEMPLARS)
def test_exemplars_generate_back(text, lf):
    assert generate(parse_lf_refexpr(lf)) + "." == text


def test_ascii_spelling_and_lf_round_trip(capsys):
    assert main(["parse", "--ascii", "not a block above a sphere"]) == 0
    ascii_lf = capsys.readouterr().out.strip()
    assert ascii_lf == "<_a_q x. neg(_a_q x1.(sphere(x1), block(x) & above(x, x1)))>"
    assert parse_lf_refexpr(ascii_lf) == parse_refexpr("not a block above a sphere")
    # the ¬ spelling of the same LF reads the same and prints as neg(...)
    same = parse_lf_refexpr("<_a_q x. ¬_a_q x1.(sphere(x1), block(x) ∧ above(x, x1))>")
    assert same == parse_lf_refexpr(ascii_lf) and to_string(same) == EXEMPLARS[0][1]


def test_negation_without_pp_negates_the_restrictor():
    x = Var("x")
    assert parse_refexpr("not a cube").rstr == Not(Atom("cube", (x,)))
    assert parse_refexpr("Not every red cube").rstr == Not(parse_refexpr("every red cube").rstr)
    assert parse_refexpr("not the two red cubes").quantifier == Q("the", 2)


def test_description_of_negated_lf():
    d = Description.from_refexpr(parse_refexpr("not a cube above not the one sphere"))
    assert d.negated and d.relation == "above" and d.landmark is not None and d.landmark.negated
    assert d.to_refexpr() == parse_refexpr("not a cube above not the one sphere")


@pytest.mark.parametrize("lf", ["<_a_q x. ¬¬cube(x)>", "<_a_q x. neg(neg(red(x) ∧ cube(x)))>",
                                "<_a_q x. ¬red(x) ∧ cube(x)>", "<_a_q x. _a_q x1.(¬¬cube(x1), cube(x) ∧ above(x, x1))>"])
def test_lfs_outside_the_fragment_do_not_generate(lf):
    with pytest.raises(GenerationError):
        generate(parse_lf_refexpr(lf))


def test_messages_with_not_and_above():
    ref = parse_refexpr("not a block above a sphere")
    text = render_message(ShowMe(ref))
    assert text == "Show me not a block above a sphere."
    assert parse_message(text) == ShowMe(ref)
    this = ThisIs(parse_refexpr("the one cube below not a sphere"), pointing=("o2",))
    assert parse_message(render_message(this)) == this
    move = Move(parse_refexpr("the one red cube"), "below", parse_refexpr("not a cylinder"))
    assert render_message(move) == "Move the one red cube below not a cylinder."
    assert parse_message(render_message(move)) == move


@pytest.mark.parametrize("text, column", [
    ("Show me not not a cube.", 13),
    ("Show me a not red cube.", 11),
    ("No. This is the cube not above a cone.", 22),
])
def test_bad_not_in_messages_names_the_column(text, column):
    with pytest.raises(ParseError) as info:
        parse_message(text)
    assert info.value.column == column and "not" in str(info.value)


@pytest.mark.parametrize("text", ["not not a cube", "a not cube", "a cube not above a cone", "not"])
def test_itl_parse_bad_not_is_one_line(capsys, text):
    assert main(["parse", text]) == 1
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1 and "column" in err and "Traceback" not in err
