"""Truth conditions and referent constructors against direct set-theoretic definitions (docs/method.md, Semantics)."""

from __future__ import annotations

from itertools import chain, combinations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from itl.errors import ArityError, ItlError, SceneDescriptionError
from itl.logic.formula import Atom, Quantified, Var
from itl.logic.model import Model
from itl.logic.notation import parse_formula, parse_lf_refexpr
from itl.logic.quantifiers import Quantifier
from itl.logic.semantics import admits_size, evaluate, referent_sets, referents, truth_condition
from tests.test_logic_strategies import quantifiers

UNIVERSE = ("a", "b", "c", "d", "e")


def powerset(items):
    items = sorted(items)
    return [frozenset(c) for c in chain.from_iterable(combinations(items, k) for k in range(len(items) + 1))]


def truth_by_definition(q: Quantifier, r: frozenset, b: frozenset) -> bool:
    """The truth-condition column of the quantifier table, transcribed."""
    rb, n, m = len(r & b), q.n, q.m
    return {
        "a": lambda: rb >= 1,
        "every": lambda: rb == len(r) and len(r) >= 1,
        "the": lambda: rb == n and len(r) == n,
        "both": lambda: rb == 2 and len(r) == 2,
        "exactly": lambda: rb == n,
        "at_most": lambda: rb <= n,
        "at_least": lambda: rb >= n,
        "all_but": lambda: rb == len(r) - n and len(r) > n,
        "of_the": lambda: rb == n and len(r) == m,
    }[q.kind]()


def is_referent_by_definition(q: Quantifier, a: frozenset, o: frozenset) -> bool:
    """The referent column of the quantifier table: does A ⊆ O' belong to the referent?"""
    n, m = q.n, q.m
    if not a <= o:
        return False
    return {
        "a": lambda: len(a) == 1,
        "every": lambda: a == o and len(o) >= 1,
        "the": lambda: a == o and len(o) == n,
        "both": lambda: a == o and len(o) == 2,
        "exactly": lambda: len(a) == n,
        "at_most": lambda: len(a) <= n,
        "at_least": lambda: len(a) >= n,
        "all_but": lambda: len(a) == len(o) - n and len(o) > n,
        "of_the": lambda: len(a) == n and len(o) == m,
    }[q.kind]()


Q = Quantifier
TABLE = [
    # quantifier, RSTR, BODY, expected truth (worked out by hand from the table)
    (Q("a"), "ab", "b", True), (Q("a"), "ab", "c", False), (Q("a"), "", "abc", False),
    (Q("every"), "ab", "abc", True), (Q("every"), "ab", "a", False), (Q("every"), "", "abc", False),
    (Q("the", 1), "a", "ab", True), (Q("the", 1), "ab", "ab", False), (Q("the", 1), "a", "b", False),
    (Q("the", 2), "ab", "abc", True), (Q("both"), "ab", "ab", True), (Q("both"), "abc", "abc", False),
    (Q("exactly", 2), "abc", "ab", True), (Q("exactly", 2), "abc", "abc", False),
    (Q("at_most", 1), "abc", "a", True), (Q("at_most", 1), "abc", "ab", False), (Q("at_most", 0), "ab", "c", True),
    (Q("at_least", 2), "abc", "bc", True), (Q("at_least", 2), "abc", "c", False),
    (Q("all_but", 1), "abc", "ab", True), (Q("all_but", 1), "abc", "a", False), (Q("all_but", 1), "a", "", False),
    (Q("of_the", 2, 3), "abc", "bc", True), (Q("of_the", 2, 3), "abcd", "bc", False),
    (Q("of_the", 2, 3), "abc", "c", False),
]


@pytest.mark.parametrize(("q", "r", "b", "expected"), TABLE)
def test_truth_condition_table(q, r, b, expected) -> None:
    assert truth_condition(q, frozenset(r), frozenset(b)) is expected


@settings(max_examples=400, deadline=None)
@given(quantifiers(4), st.frozensets(st.sampled_from(UNIVERSE)), st.frozensets(st.sampled_from(UNIVERSE)))
def test_truth_condition_matches_definition(q, r, b) -> None:
    assert truth_condition(q, r, b) == truth_by_definition(q, r, b)


@settings(max_examples=300, deadline=None)
@given(quantifiers(4), st.frozensets(st.sampled_from(UNIVERSE)))
def test_referent_sets_are_exactly_the_defined_subsets(q, o) -> None:
    got = referent_sets(q, o)
    for a in powerset(UNIVERSE):
        assert (a in got) == is_referent_by_definition(q, a, o), (q.symbol, sorted(a), sorted(o))


@settings(max_examples=300, deadline=None)
@given(quantifiers(4), st.frozensets(st.sampled_from(UNIVERSE[:3])))
def test_admits_size_is_whether_some_candidate_set_allows_it(q, a) -> None:
    big = UNIVERSE + ("f", "g", "h")  # room for |O'| = |A| + n
    possible = any(is_referent_by_definition(q, a, o) for o in powerset(big) if a <= o)
    assert admits_size(q, len(a)) == possible


@settings(max_examples=200, deadline=None)
@given(quantifiers(3), st.frozensets(st.sampled_from(UNIVERSE)), st.frozensets(st.sampled_from(UNIVERSE)))
def test_evaluate_quantified_uses_the_extensions(q, r, b) -> None:
    model = Model(UNIVERSE, {"p": r, "q": b})
    x = Var("x")
    sentence = Quantified(q, x, Atom("p", (x,)), Atom("q", (x,)))
    assert evaluate(sentence, model) == truth_by_definition(q, r, b)


def scene() -> Model:
    return Model(("o1", "o2", "o3", "o4"),
                 {"red": frozenset({"o1", "o3"}), "cube": frozenset({"o1", "o2"}), "sphere": frozenset({"o3"}),
                  "green": frozenset({"o4"}), "cone": frozenset({"o4"})},
                 {"left": frozenset({("o1", "o3"), ("o2", "o3"), ("o1", "o4"), ("o3", "o4")})})


def test_referents_examples() -> None:
    m = scene()
    assert referents(parse_lf_refexpr("<_the_1_q x. red(x) ∧ cube(x)>"), m) == {frozenset({"o1"})}
    assert referents(parse_lf_refexpr("<_the_1_q x. cube(x)>"), m) == frozenset()  # Russellian failure
    assert referents(parse_lf_refexpr("<_the_2_q x. cube(x)>"), m) == {frozenset({"o1", "o2"})}
    # "a cube to the left of every sphere": o1 and o2 are both left of the only sphere o3
    nested = parse_lf_refexpr("<_a_q x. _every_q x1.(sphere(x1), cube(x) ∧ left(x, x1))>")
    assert referents(nested, m) == {frozenset({"o1"}), frozenset({"o2"})}
    # "a cube to the left of every green cone": only o1 is left of o4
    nested = parse_lf_refexpr("<_a_q x. _every_q x1.(green(x1) ∧ cone(x1), cube(x) ∧ left(x, x1))>")
    assert referents(nested, m) == {frozenset({"o1"})}


def test_evaluation_errors() -> None:
    m = scene()
    with pytest.raises(ArityError, match="left"):
        evaluate(parse_formula("left(o1)"), m)
    with pytest.raises(ArityError, match="red"):
        evaluate(parse_formula("red(o1, o2)"), m)
    with pytest.raises(ItlError, match="free variable"):
        evaluate(parse_formula("red(x)"), m)
    with pytest.raises(SceneDescriptionError, match="o9"):
        evaluate(parse_formula("red(o9)"), m)
    assert evaluate(parse_formula("red(x)"), m, {Var("x"): "o1"})
    assert not evaluate(parse_formula("purple(o1)"), m)  # closed world for unseen predicates
    assert evaluate(parse_formula("_every_q x.(object(x), object(x))"), m)
