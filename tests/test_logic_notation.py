"""LF notation: exact round trip in both spellings, the thesis-style examples, and positioned errors."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from itl.errors import ArityError, ParseError
from itl.logic.formula import FALSE, TRUE, And, Atom, Const, Count, Implies, Not, Or, Quantified, RefExpr, Var
from itl.logic.notation import parse_formula, parse_lf_refexpr, to_string
from itl.logic.quantifiers import Quantifier
from tests.test_logic_strategies import formulas, quantifiers

x, x1 = Var("x"), Var("x1")


def atom(p: str, *args: Var | Const) -> Atom:
    return Atom(p, args)


@settings(max_examples=200, deadline=None)
@given(formulas(depth=4, free=("x", "z3")), st.booleans())
def test_formula_round_trip(f, ascii_) -> None:
    text = to_string(f, ascii=ascii_)
    assert parse_formula(text) == f
    if ascii_:
        assert text.isascii()


@settings(max_examples=200, deadline=None)
@given(quantifiers(), formulas(scope=("x",), depth=3), st.booleans())
def test_refexpr_round_trip(q, rstr, ascii_) -> None:
    ref = RefExpr(q, x, rstr)
    assert parse_lf_refexpr(to_string(ref, ascii=ascii_)) == ref


def test_refexpr_shows_its_logical_form() -> None:
    from IPython.lib.pretty import pretty

    ref = RefExpr(Quantifier("the", 1), x, And((atom("red", x), atom("cube", x))))
    text = "<_the_1_q x. red(x) ∧ cube(x)>"
    assert repr(ref) == text and pretty(ref) == text
    assert repr([ref]) == f"[{text}]"  # inside containers too
    assert parse_lf_refexpr(repr(ref)) == ref


def test_thesis_examples_parse_to_the_intended_trees() -> None:
    the_red_cube = RefExpr(Quantifier("the", 1), x, And((atom("red", x), atom("cube", x))))
    assert parse_lf_refexpr("<_the_1_q x. red(x) ∧ cube(x)>") == the_red_cube
    assert str(the_red_cube) == "<_the_1_q x. red(x) ∧ cube(x)>"
    nested = RefExpr(Quantifier("a"), x, Quantified(
        Quantifier("every"), x1, And((atom("green", x1), atom("cone", x1))),
        And((atom("sphere", x), atom("left", x, x1)))))
    text = "<_a_q x. _every_q x1.(green(x1) ∧ cone(x1), sphere(x) ∧ left(x, x1))>"
    assert parse_lf_refexpr(text) == nested
    assert to_string(nested) == text


def test_ascii_spellings_and_precedence() -> None:
    f = parse_formula("neg(a(o1)) & ~b(o1) | c(o1) -> d(o1) <-> true")
    a, b, c, d = (atom(p, Const("o1")) for p in "abcd")
    from itl.logic.formula import Iff

    assert f == Iff(Implies(Or((And((Not(a), Not(b))), c)), d), TRUE)
    assert parse_formula("⊥") == FALSE and parse_formula("false") == FALSE


def test_count_notation() -> None:
    f = Count((atom("red", Const("o1")), atom("red", Const("o2"))), ">=", 1)
    assert to_string(f) == "#[red(o1), red(o2)] ≥ 1"
    assert to_string(f, ascii=True) == "#[red(o1), red(o2)] >= 1"
    assert parse_formula("#[red(o1), red(o2)] == 1") == Count(f.args, "==", 1)
    assert parse_formula("#[] <= 0") == Count((), "<=", 0)


def test_nested_same_operator_keeps_grouping() -> None:
    a, b, c = (atom(p, x) for p in "abc")
    nested = And((And((a, b)), c))
    assert to_string(nested) == "(a(x) ∧ b(x)) ∧ c(x)"
    assert parse_formula(to_string(nested)) == nested
    assert parse_formula("a(x) ∧ b(x) ∧ c(x)") == And((a, b, c))


@pytest.mark.parametrize(
    ("text", "marker", "fragment"),
    [
        ("red(x) ∧ ∧ cube(x)", "∧ cube", "expected a formula"),
        ("red(x", None, "')'"),
        ("red(x) @ cube(x)", "@", "unexpected character"),
        ("_foo_q x.(red(x), cube(x))", "_foo_q", "unknown quantifier"),
        ("_the_-2_q x.(red(x), cube(x))", "_the_-2_q", "negative count"),
        ("_the_q x.(red(x), cube(x))", "_the_q", "unknown quantifier"),
        ("_a_q o1.(red(x), cube(x))", "o1", "variable"),
        ("_a_q x.(red(x) cube(x))", "cube", "','"),
        ("#[red(o1)] = many", "many", "integer"),
        ("a(x) -> b(x) -> c(x)", "-> c", "chained"),
        ("red(x) red(y)", "red(y)", "after the end"),
    ],
)
def test_errors_name_the_column(text: str, marker: str | None, fragment: str) -> None:
    with pytest.raises(ParseError) as info:
        parse_formula(text)
    expected = len(text) + 1 if marker is None else text.index(marker) + 1
    assert info.value.column == expected
    assert fragment in str(info.value)
    assert f"column {expected}" in str(info.value)


def test_refexpr_errors() -> None:
    with pytest.raises(ParseError) as info:
        parse_lf_refexpr("<_a_q x. left(x, y)>")
    assert info.value.column == "<_a_q x. left(x, y)>".index("y") + 1
    with pytest.raises(ParseError) as info:
        parse_lf_refexpr("<_a_q x. red(x)")
    assert info.value.column == len("<_a_q x. red(x)") + 1
    with pytest.raises(ParseError) as info:
        parse_lf_refexpr("<_few_q x. red(x)>")
    assert info.value.column == 2
    with pytest.raises(ParseError):
        parse_lf_refexpr("")


def test_arity_clash_in_a_formula() -> None:
    with pytest.raises(ArityError, match="red"):
        parse_formula("red(x) ∧ red(x, y)")
    with pytest.raises(ArityError, match="object"):
        parse_lf_refexpr("<_a_q x. object(x, x)>")
