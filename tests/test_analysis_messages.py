"""Task theory, clarification answers and corrections, checked against their meaning by enumeration.

Each analysis is compared with the set of models docs/method.md, Analyses describes, stated directly in terms of
the restrictor extensions O'(M) and referents in each model M of a three-object scene.
"""

from __future__ import annotations

from itertools import product

from hypothesis import given, settings
from hypothesis import strategies as st

from itl.analysis import (
    clarification_answer,
    correction,
    task_sentence,
    task_theory,
)
from itl.logic.model import Model
from itl.logic.notation import parse_lf_refexpr
from itl.logic.propositional import holds
from itl.logic.semantics import candidates, evaluate, referents
from tests.test_logic_strategies import OBJECTS, quantifiers

ATOMS = [f"{p}({o})" for p in ("p", "q", "s") for o in OBJECTS]
RESTRICTORS = ["p(x)", "p(x) ∧ q(x)", "q(x) ∨ s(x)", "¬p(x)", "s(x) ∧ _a_q y.(p(y), r(x, y))"]
RELATION = [("o1", "o2"), ("o2", "o3")]


def every_model():
    for bits in product((False, True), repeat=len(ATOMS)):
        true = [a for a, b in zip(ATOMS, bits, strict=True) if b]
        model = Model.from_atoms(OBJECTS, true + [f"r({a},{b})" for a, b in RELATION])
        yield model, model.true_atoms()


refs = st.builds(lambda q, r: parse_lf_refexpr(f"<{q.symbol} x. {r}>"), quantifiers(2), st.sampled_from(RESTRICTORS))
objects = st.sampled_from(OBJECTS)


@settings(max_examples=40, deadline=None)
@given(refs)
def test_task_theory_is_the_instruction_sentence(ref) -> None:
    theory = task_theory(ref, OBJECTS)
    sentence = task_sentence(ref)
    for model, true in every_model():
        assert holds(theory, true) == evaluate(sentence, model)


@settings(max_examples=40, deadline=None)
@given(refs, refs)
def test_rearrangement_adds_nonempty_and_disjoint(direct, indirect) -> None:
    theory = task_theory(direct, OBJECTS, indirect)
    for model, true in every_model():
        od, oi = candidates(direct, model), candidates(indirect, model)
        expected = (evaluate(task_sentence(direct), model) and evaluate(task_sentence(indirect), model)
                    and bool(od) and bool(oi) and not (od & oi))
        assert holds(theory, true) == expected


def test_show_me_the_two_red_cubes_means_exactly_two() -> None:
    ref = parse_lf_refexpr("<_the_2_q x. p(x) ∧ q(x)>")
    theory = task_theory(ref, OBJECTS)
    for model, true in every_model():
        assert holds(theory, true) == (len(candidates(ref, model)) == 2)


@settings(max_examples=40, deadline=None)
@given(refs, objects, st.booleans())
def test_clarification_answer(ref, obj, answer) -> None:
    f = clarification_answer(ref, obj, answer, OBJECTS)
    for model, true in every_model():
        assert holds(f, true) == ((obj in candidates(ref, model)) == answer)


def said(corr, obj, model, semantic: bool) -> bool:
    """What "No. This is r_corr." at obj means by itself: obj is (a) referent / satisfies φ_corr."""
    if semantic:
        return frozenset({obj}) in referents(corr, model)
    return obj in candidates(corr, model)


singular = st.builds(lambda q, r: parse_lf_refexpr(f"<{q}x. {r}>"), st.sampled_from(["_the_1_q ", "_a_q ", "_exactly_1_q "]),
                     st.sampled_from(RESTRICTORS))


@settings(max_examples=40, deadline=None)
@given(singular, objects, refs, st.booleans())
def test_correction_after_pick_excludes_models_where_the_pick_was_right(corr, obj, direct, semantic) -> None:
    full = correction(corr, obj, OBJECTS, direct, semantic=semantic)
    plain = correction(corr, obj, OBJECTS, direct, semantic=semantic, with_coherence=False)
    for model, true in every_model():
        picked_right = obj in candidates(direct, model)
        assert holds(plain, true) == said(corr, obj, model, semantic)
        assert holds(full, true) == (said(corr, obj, model, semantic) and not picked_right)


@settings(max_examples=40, deadline=None)
@given(singular, objects, refs, st.booleans())
def test_correction_after_place_excludes_models_where_o_is_the_landmark(corr, obj, indirect, semantic) -> None:
    full = correction(corr, obj, OBJECTS, indirect, semantic=semantic)
    plain = correction(corr, obj, OBJECTS, indirect, semantic=semantic, with_coherence=False)
    for model, true in every_model():
        assert holds(plain, true) == said(corr, obj, model, semantic)
        assert holds(full, true) == (said(corr, obj, model, semantic) and obj not in candidates(indirect, model))


@settings(max_examples=30, deadline=None)
@given(singular, objects, st.booleans())
def test_correction_after_finish_is_just_the_reference(corr, obj, semantic) -> None:
    f = correction(corr, obj, OBJECTS, semantic=semantic)
    for model, true in every_model():
        assert holds(f, true) == said(corr, obj, model, semantic)
