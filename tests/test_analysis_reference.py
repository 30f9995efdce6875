"""ξ_base / ξ_sem checked by enumerating every model of small scenes (docs/method.md, Analyses).

What is checked, for a scene of three objects with a fixed random relation ``r`` and every one of
the 2^6 assignments to the properties p, q:
  * models(ξ_base(r, D)) == {M : D ⊆ O'(M)}                         (O' = objects satisfying φ)
  * if |D| is a size Q can designate: models(ξ_sem(r, D)) == {M : D ∈ referents(r, M)};
    otherwise no model has D as a referent at all
  * models(ξ_sem) ⊆ models(ξ_base), with equality for a, exactly, at least, at most.
"""

from __future__ import annotations

from itertools import product

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from itl.analysis.reference import xi, xi_base, xi_sem
from itl.errors import SceneDescriptionError
from itl.logic.formula import Formula, RefExpr, Var
from itl.logic.model import Model
from itl.logic.notation import parse_lf_refexpr
from itl.logic.propositional import holds
from itl.logic.quantifiers import Quantifier
from itl.logic.semantics import admits_size, candidates, referents
from tests.test_logic_strategies import OBJECTS, formulas, quantifiers

UNARY_ATOMS = [f"{p}({o})" for p in ("p", "q") for o in OBJECTS]
RESTRICTORS = [
    "p(x)",
    "p(x) ∧ ¬q(x)",
    "p(x) ∨ q(x)",
    "_every_q y.(q(y), r(x, y))",  # "... to the left of every q"
    "p(x) ∧ _a_q y.(q(y), r(x, y))",
    "_the_1_q y.(q(y), r(y, x))",
    "p(x) ∧ _all_but_1_q y.(q(y), r(x, y))",
]


def all_models(relation: frozenset[tuple[str, str]]):
    """Every assignment to the unary atoms, with the relation fixed: (model, its true atom keys)."""
    for bits in product((False, True), repeat=len(UNARY_ATOMS)):
        true = [a for a, b in zip(UNARY_ATOMS, bits, strict=True) if b]
        model = Model.from_atoms(OBJECTS, true + [f"r({a},{b})" for a, b in relation])
        yield model, model.true_atoms()


def check_analysis(ref: RefExpr, designated: frozenset[str], relation) -> None:
    base = xi_base(ref, designated, OBJECTS)
    sem = xi_sem(ref, designated, OBJECTS)
    admissible = admits_size(ref.quantifier, len(designated))
    for model, true in all_models(relation):
        is_ref = designated in referents(ref, model)
        assert holds(base, true) == (designated <= candidates(ref, model))
        if admissible:
            assert holds(sem, true) == is_ref
        else:
            assert not is_ref
        if holds(sem, true):
            assert holds(base, true)
    if not ref.quantifier.has_consequences:
        assert sem == base


relations = st.frozensets(st.tuples(st.sampled_from(OBJECTS), st.sampled_from(OBJECTS)))
designations = st.frozensets(st.sampled_from(OBJECTS))


@settings(max_examples=120, deadline=None)
@given(quantifiers(3), st.sampled_from(RESTRICTORS), designations, relations)
def test_xi_sem_models_are_the_models_where_d_is_a_referent(q: Quantifier, rstr: str, d, relation) -> None:
    ref = parse_lf_refexpr(f"<{q.symbol} x. {rstr}>")
    check_analysis(ref, d, relation)


@settings(max_examples=60, deadline=None)
@given(quantifiers(3), formulas(scope=("x",), depth=2, count=False), designations, relations)
def test_xi_sem_on_random_restrictors(q: Quantifier, rstr: Formula, d, relation) -> None:
    check_analysis(RefExpr(q, Var("x"), rstr), d, relation)


@pytest.mark.parametrize("kind", ["the", "both", "every", "all_but", "of_the"])
def test_every_consequence_bearing_quantifier_adds_facts(kind: str) -> None:
    q = {"the": Quantifier("the", 1), "both": Quantifier("both"), "every": Quantifier("every"),
         "all_but": Quantifier("all_but", 1), "of_the": Quantifier("of_the", 1, 2)}[kind]
    ref = parse_lf_refexpr(f"<{q.symbol} x. p(x)>")
    d = {"o1"} if admits_size(q, 1) else {"o1", "o2"}
    assert xi_sem(ref, d, OBJECTS) != xi_base(ref, d, OBJECTS)


def test_the_one_red_cube_example() -> None:
    ref = parse_lf_refexpr("<_the_1_q x. red(x) ∧ cube(x)>")
    objs = ["o1", "o2", "o3"]
    expected = parse_lf_refexpr("<_a_q x. red(o2) ∧ cube(o2) ∧ ¬(red(o1) ∧ cube(o1)) ∧ ¬(red(o3) ∧ cube(o3))>").rstr
    assert xi_sem(ref, ["o2"], objs) == expected
    assert xi(ref, ["o2"], objs, semantic=False) == parse_lf_refexpr("<_a_q x. red(o2) ∧ cube(o2)>").rstr


def test_nested_quantifier_is_instantiated_not_dropped() -> None:
    ref = parse_lf_refexpr("<_a_q x. cube(x) ∧ _every_q x1.(sphere(x1), left(x, x1))>")
    base = xi_base(ref, ["o1"], ["o1", "o2"])
    keys = {a.key for a in base.atoms()}
    assert {"sphere(o1)", "sphere(o2)", "left(o1,o1)", "left(o1,o2)"} <= keys


def test_designated_object_must_be_in_the_scene() -> None:
    with pytest.raises(SceneDescriptionError, match="o9"):
        xi_sem(parse_lf_refexpr("<_a_q x. p(x)>"), ["o9"], OBJECTS)
