"""Negated referential expressions ("not R") and above / below, against set-theoretic definitions.

The reading of every expression is computed here from sets alone — the quantifier table of docs/method.md, Semantics
written as set comparisons, relations from the boxes by its inequalities / itl_sims.relations,
"not R" as the complement (within the scene) of R's satisfiers — and compared with the library's
truth-conditional semantics, reference semantics, ξ_sem, the formula the belief stores and its CON
(SDD engine), which are also checked against the brute-force enumerators.
"""

from __future__ import annotations

from fractions import Fraction
from itertools import chain, combinations, product

import numpy as np
import pytest
from hypothesis import assume, event, given, settings
from hypothesis import strategies as st

from itl.analysis.reference import xi_sem
from itl.belief import Belief
from itl.errors import InconsistentEvidence
from itl.interaction.world import relations_from_boxes
from itl.language import describe, generate, parse_refexpr
from itl.logic.enumeration import weighted_marginals
from itl.logic.formula import OBJECT, Atom, Quantified, Var
from itl.logic.model import SPATIAL_RELATIONS, Model
from itl.logic.propositional import condition, holds
from itl.logic.quantifiers import Quantifier as Q
from itl.logic.semantics import candidates, evaluate, referents
from itl.reasoning.oracle import Oracle

# ---- the set-theoretic reading, independent of itl.logic.semantics ----------------------------


def gq(q: Q, r: frozenset[str], b: frozenset[str]) -> bool:
    """The quantifiers' truth conditions as set comparisons."""
    return {
        "a": lambda: bool(r & b),
        "every": lambda: bool(r) and r <= b,
        "the": lambda: len(r) == q.n and r <= b,
        "both": lambda: len(r) == 2 and r <= b,
        "exactly": lambda: len(r & b) == q.n,
        "at_most": lambda: len(r & b) <= q.n,
        "at_least": lambda: len(r & b) >= q.n,
        "all_but": lambda: len(r) > q.n and len(r - b) == q.n,
        "of_the": lambda: len(r) == q.m and len(r & b) == q.n,
    }[q.kind]()


def is_referent(q: Q, sat: frozenset[str], a: frozenset[str]) -> bool:
    """The quantifiers' referent constructor: is A (⊆ O') one of the referent's sets?"""
    return a <= sat and {
        "a": lambda: len(a) == 1,
        "every": lambda: a == sat and bool(sat),
        "the": lambda: a == sat and len(sat) == q.n,
        "both": lambda: a == sat and len(sat) == 2,
        "exactly": lambda: len(a) == q.n,
        "at_most": lambda: len(a) <= q.n,
        "at_least": lambda: len(a) >= q.n,
        "all_but": lambda: len(sat) > q.n and len(a) == len(sat) - q.n,
        "of_the": lambda: len(sat) == q.m and len(a) == q.n,
    }[q.kind]()


def box_relation(rel: str, a, b) -> bool:
    """The relations of docs/method.md, Semantics on pixel boxes (y down); above/below are the image-plane relations (as behind/front)."""
    return {"left": a[2] < b[0], "right": a[0] > b[2], "behind": a[3] < b[1], "front": a[1] > b[3],
            "above": a[3] < b[1], "below": a[1] > b[3]}[rel]


def satisfiers(d, objects, unary, relation) -> frozenset[str]:
    """⟦d⟧: the objects the description d (nested tuples, see ``specs``) is true of.

    With a PP, the LF puts the head's atoms in the landmark quantifier's body,
    Q' x1.(φ'(x1), φ(x) ∧ rel(x, x1)), so x satisfies it iff Q'(⟦φ'⟧, {y : φ(x) ∧ rel(x, y)}) — for a
    landmark quantifier true of an empty body ("the 0", "at most n") that holds even where φ(x) does not."""
    q, symbols, pp, negated = d
    head = frozenset(o for o in objects if all(s == OBJECT or o in unary.get(s, ()) for s in symbols))
    if pp is None:
        out = head
    else:
        rel, landmark = pp
        lm = satisfiers(landmark, objects, unary, relation)
        out = frozenset(x for x in objects
                        if gq(landmark[0], lm, frozenset(y for y in objects if x in head and relation(rel, x, y))))
    return frozenset(objects) - out if negated else out


def subsets(items):
    items = sorted(items)
    return (frozenset(c) for c in chain.from_iterable(combinations(items, k) for k in range(len(items) + 1)))


# ---- strategies ---------------------------------------------------------------------------------

SYMBOLS = ["red", "cube", "dax"]
counts = st.integers(0, 3)
quantifiers = st.one_of(
    st.sampled_from([Q("a"), Q("every"), Q("both")]),
    st.builds(lambda k, n: Q(k, n), st.sampled_from(["the", "exactly", "at_most", "at_least", "all_but"]), counts),
    st.integers(0, 3).flatmap(lambda m: st.builds(lambda n: Q("of_the", n, m), st.integers(0, m))),
)
labels = st.sets(st.sampled_from(SYMBOLS), min_size=1, max_size=2).map(lambda s: tuple(sorted(s)))


def specs(depth: int = 2):
    leaf = st.tuples(quantifiers, labels, st.none(), st.booleans())
    return st.recursive(leaf, lambda inner: st.tuples(quantifiers, labels,
                                                      st.tuples(st.sampled_from(SPATIAL_RELATIONS), inner),
                                                      st.booleans()), max_leaves=depth)


def description(d):
    q, symbols, pp, negated = d
    landmark = None if pp is None else description(pp[1])
    return describe(q, symbols, None if pp is None else pp[0], landmark, negated=negated)


coords = st.integers(0, 200)
boxes4 = st.lists(st.tuples(coords, coords, st.integers(5, 60), st.integers(5, 60)), min_size=4, max_size=4)
OBJECTS = ("o1", "o2", "o3", "o4")


def scene(raw, label_sets):
    boxes = {o: (x, y, x + w, y + h) for o, (x, y, w, h) in zip(OBJECTS, raw, strict=True)}
    unary = {s: frozenset(o for o, ls in zip(OBJECTS, label_sets, strict=True) if s in ls) for s in SYMBOLS}
    model = Model(OBJECTS, {s: v for s, v in unary.items() if v}, relations_from_boxes(OBJECTS, boxes))
    return model, boxes, unary


# ---- truth and reference ------------------------------------------------------------------------


@settings(max_examples=300, deadline=None)
@given(specs(), boxes4, st.lists(st.sets(st.sampled_from(SYMBOLS)), min_size=4, max_size=4))
def test_truth_and_reference_of_english_expressions_with_not(d, raw, label_sets):
    model, boxes, unary = scene(raw, label_sets)
    ref = parse_refexpr(generate(description(d)))  # through the English fragment
    sat = satisfiers(d, OBJECTS, unary, lambda rel, x, y: x != y and box_relation(rel, boxes[x], boxes[y]))
    assert candidates(ref, model) == sat
    assert referents(ref, model) == frozenset(a for a in subsets(sat) if is_referent(ref.quantifier, sat, a))
    # the task sentence Q x.(φ, object(x)) and the restrictor at each object
    x = ref.var
    everything = frozenset(OBJECTS)
    assert evaluate(Quantified(ref.quantifier, x, ref.rstr, Atom(OBJECT, (x,))), model) == gq(ref.quantifier, sat,
                                                                                                everything)
    for o in OBJECTS:
        assert evaluate(ref.rstr, model, {x: o}) == (o in sat)


def test_the_thesis_example_by_hand():
    """"not a block above a sphere": o1 is a block above the sphere o3; o2 is a block below it; o4 a sphere."""
    boxes = {"o1": (0, 0, 10, 10), "o2": (0, 100, 10, 110), "o3": (0, 50, 10, 60), "o4": (50, 50, 60, 60)}
    objs = tuple(boxes)
    model = Model(objs, {"block": frozenset({"o1", "o2"}), "sphere": frozenset({"o3", "o4"})},
                  relations_from_boxes(objs, boxes))
    ref = parse_refexpr("not a block above a sphere.")
    assert str(ref) == "<_a_q x. neg(_a_q x1.(sphere(x1), block(x) ∧ above(x, x1)))>"
    assert candidates(ref, model) == {"o2", "o3", "o4"}
    assert referents(ref, model) == {frozenset({o}) for o in ("o2", "o3", "o4")}
    assert candidates(parse_refexpr("a block below not a block"), model) == {"o2"}  # o2 is below o3 (a sphere)
    assert model.binary["above"] == model.binary["behind"] and model.binary["below"] == model.binary["front"]


# ---- analyses: exact against brute force --------------------------------------------------------

OBJ3 = ("o1", "o2", "o3")
ANALYSED = ["red", "cube"]
boxes3 = st.lists(st.tuples(coords, coords, st.integers(5, 60), st.integers(5, 60)), min_size=3, max_size=3)
analysed_labels = st.sets(st.sampled_from(ANALYSED), min_size=1).map(lambda s: tuple(sorted(s)))


def negated_somewhere(d) -> bool:
    return d[3] or (d[2] is not None and negated_somewhere(d[2][1]))


analysed_specs = st.recursive(
    st.tuples(quantifiers, analysed_labels, st.none(), st.booleans()),
    lambda inner: st.tuples(quantifiers, analysed_labels, st.tuples(st.sampled_from(SPATIAL_RELATIONS), inner),
                            st.booleans()),
    max_leaves=2).filter(negated_somewhere)


def unary_worlds():
    atoms = [f"{p}({o})" for o in OBJ3 for p in ANALYSED]
    for bits in product((False, True), repeat=len(atoms)):
        true = {a for a, b in zip(atoms, bits, strict=True) if b}
        yield true, {p: frozenset(o for o in OBJ3 if f"{p}({o})" in true) for p in ANALYSED}


@settings(max_examples=150, deadline=None)
@given(analysed_specs, boxes3, st.sets(st.sampled_from(OBJ3), min_size=1),
       st.lists(st.sampled_from([Fraction(1, 4), Fraction(1, 2), Fraction(3, 4)]), min_size=2, max_size=2))
def test_analysis_of_negated_expressions_is_exact(d, raw, designated, priors):
    """Models of the stored ξ_sem = worlds where D is a referent (sets); CON = brute force = oracle."""
    boxes = {o: (x, y, x + w, y + h) for o, (x, y, w, h) in zip(OBJ3, raw, strict=True)}
    relations = relations_from_boxes(OBJ3, boxes)
    observed = sorted(f"{r}({a},{b})" for r, ext in relations.items() for a, b in ext)
    ref = parse_refexpr(generate(description(d)))
    # the claim of docs/method.md, Analyses is for designations the quantifier can make (some O' has D as a referent set)
    assume(any(is_referent(ref.quantifier, sat, frozenset(designated)) for sat in subsets(OBJ3)))
    formula = xi_sem(ref, designated, OBJ3)
    related = lambda rel, x, y: x != y and box_relation(rel, boxes[x], boxes[y])  # noqa: E731
    weight = dict(zip(ANALYSED, priors, strict=True))

    # the set-theoretic posterior: worlds (unary labels) in which D is one of the referent's sets
    z, true_mass = Fraction(0), {f"{p}({o})": Fraction(0) for o in OBJ3 for p in ANALYSED}
    consistent = set()
    for true, unary in unary_worlds():
        if not is_referent(ref.quantifier, satisfiers(d, OBJ3, unary, related), frozenset(designated)):
            continue
        consistent.add(frozenset(true))
        mass = Fraction(1)
        for key in true_mass:
            w = weight[key.partition("(")[0]]
            mass *= w if key in true else 1 - w
        z += mass
        for key in true:
            true_mass[key] += mass
    grounded = condition(formula, lambda a: (a.key in observed) if len(a.args) == 2 else None)
    for true, _ in unary_worlds():
        assert holds(grounded, frozenset(true)) == (frozenset(true) in consistent)
    event("D is a referent in some world" if z else "D is a referent in no world")
    if z == 0:
        with pytest.raises(InconsistentEvidence):
            Belief(OBJ3, np.eye(3), vocabulary=ANALYSED, relations=observed).update(formula)
        return
    expected = {k: v / z for k, v in true_mass.items()}

    priors_f = {p: float(w) for p, w in weight.items()}
    b = Belief(OBJ3, np.eye(3), vocabulary=ANALYSED, priors=priors_f, relations=observed)
    b.update(formula, source=generate(ref))
    stored = b.delta_formula()
    assert stored.free_vars() == frozenset() and not any(len(a.args) == 2 for a in stored.atoms())
    base = b.base_weights
    _, enumerated = weighted_marginals(stored, list(expected), {k: Fraction(base[k]) for k in expected})
    assert enumerated == expected  # exact: the priors are binary fractions
    oracle = Oracle(b.to_problog(kind="base")).marginals()
    engine = b.marginals("base")
    for key, p in expected.items():
        assert float(oracle[key]) == pytest.approx(float(p), abs=1e-12)
        assert engine[key] == pytest.approx(float(p), abs=1e-12)


def test_a_negated_pp_analysis_by_hand():
    """D = {o1} for "not the one red cube": O' (the objects that are not red cubes) is exactly {o1}, so o2 and
    o3 are red cubes and o1 is one of the three other label pairs."""
    ref = parse_refexpr("not the one red cube")
    formula = xi_sem(ref, ["o1"], OBJ3)
    b = Belief(OBJ3, np.eye(3), vocabulary=ANALYSED, relations=[])
    b.update(formula)
    m = b.marginals("base")
    assert m["red(o2)"] == pytest.approx(1) and m["cube(o3)"] == pytest.approx(1)
    assert m["red(o1)"] == pytest.approx(1 / 3, abs=1e-12) and m["cube(o1)"] == pytest.approx(1 / 3, abs=1e-12)


def test_variable_of_negated_landmark_is_bound():
    ref = parse_refexpr("a cube below not every red cylinder")
    assert ref.rstr.free_vars() == {Var("x")}
    assert str(ref) == "<_a_q x. _every_q x1.(¬(red(x1) ∧ cylinder(x1)), cube(x) ∧ below(x, x1))>"
