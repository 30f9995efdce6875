"""Exactness of the inference engine: every number against the brute-force oracle and ProbLog."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from problog import get_evaluatable
from problog.logic import Term
from problog.program import PrologString

from itl.errors import InconsistentEvidence, ItlError, ParseError
from itl.logic.enumeration import probability
from itl.logic.formula import Atom, Const, Count, Iff, Implies, Not, conj, disj
from itl.reasoning import Theory, formula_to_problog
from itl.reasoning.oracle import Oracle
from itl.reasoning.render import render_program

TOL = 1e-9


def A(p: str, *args: str) -> Atom:
    return Atom(p, tuple(Const(a) for a in args))


def problog_marginals(text: str, atoms) -> dict[str, float]:
    text += "".join(f"query({a}).\n" for a in atoms)
    res = get_evaluatable("sdd").create_from(PrologString(text), sdd_auto_gc=True).evaluate()
    return {str(k): v for k, v in res.items()}


# -- random programs ------------------------------------------------------------------------------
weights = st.one_of(st.sampled_from([0.0, 1.0, 0.5]), st.floats(0.05, 0.95)).map(lambda w: round(w, 3))


@st.composite
def programs(draw):
    objs = [f"o{i}" for i in range(1, draw(st.integers(2, 3)) + 1)]
    lines, atoms = [], []
    for o in objs:
        if draw(st.booleans()):  # colour as an annotated disjunction
            wr = draw(st.floats(0.05, 0.6).map(lambda w: round(w, 3)))
            wb = draw(st.floats(0.05, 0.95 - wr).map(lambda w: round(w, 3)))
            lines.append(f"{wr}::red({o}); {wb}::blue({o}).")
        else:
            lines.append(f"{draw(weights)}::red({o}).")
            lines.append(f"{draw(weights)}::blue({o}).")
        lines.append(f"{draw(weights)}::cube({o}).")
        atoms += [A("red", o), A("blue", o), A("cube", o)]
    lines.append("rc(X) :- red(X), \\+ cube(X).")
    lines.append("any_blue :- blue(X).")
    lines.append("0.4::lucky(X) :- cube(X).")
    derived = [A("rc", o) for o in objs] + [A("any_blue"), A("lucky", objs[0])]
    lines.append(f"query(rc({objs[0]})). query(any_blue). query(lucky({objs[0]})).")
    if draw(st.booleans()):
        a = draw(st.sampled_from(atoms + derived[:1]))
        lines.append(f"evidence({a.key}, {draw(st.sampled_from(['true', 'false']))}).")
    return "\n".join(lines) + "\n", atoms, derived, objs


def formulas(atoms, derived, objs, draw):
    lits = st.sampled_from(atoms + derived).flatmap(lambda a: st.sampled_from([a, Not(a)]))
    small = st.lists(lits, min_size=1, max_size=3)
    kind = draw(st.sampled_from(["count", "and", "or", "imp", "iff"]))
    if kind == "count":
        pred = draw(st.sampled_from(["red", "blue", "cube"]))
        args = tuple(conj(A(pred, o), A("cube", o)) if draw(st.booleans()) else A(pred, o) for o in objs)
        return Count(args, draw(st.sampled_from(["==", ">=", "<="])), draw(st.integers(0, len(objs))))
    xs = draw(small)
    if kind == "and":
        return conj(*xs)
    if kind == "or":
        return disj(*xs)
    if kind == "imp":
        return Implies(xs[0], disj(*xs[1:]) if len(xs) > 1 else A("cube", objs[0]))
    return Iff(xs[0], xs[-1])


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_random_programs_match_oracle_and_problog(data):
    text, atoms, derived, objs = data.draw(programs())
    deltas = [formulas(atoms, derived, objs, data.draw) for _ in range(data.draw(st.integers(0, 2)))]
    oracle = Oracle(text, deltas)
    try:
        th = Theory.from_problog(text)
        for i, f in enumerate(deltas):
            th = th.conjoin(f, source=f"msg{i}")
        got = th.marginals()
    except InconsistentEvidence:
        assert oracle.z == 0
        return
    assert oracle.z > 0
    want = oracle.marginals()
    for k, v in got.items():
        if k in want:
            assert abs(v - float(want[k])) <= TOL, (k, v, want[k])
    assert set(th.queries) <= set(got)
    # the marginals of some atoms only, in a drawn order: the very same numbers
    some = data.draw(st.permutations(th.atoms)).copy()[: data.draw(st.integers(0, len(th.atoms)))]
    assert th.marginals(atoms=some) == {a: got[a] for a in some}
    for _ in range(2):  # the list a belief reads (remembered for a tuple the second time): the same bits
        assert [v.hex() for v in th.marginal_values(None, tuple(some))] == [got[a].hex() for a in some]
    # CON of a random formula
    q = formulas(atoms, derived, objs, data.draw)
    assert abs(th.probability(q) - float(oracle.probability(q))) <= TOL
    # MPE: the value is the oracle's maximum, and the assignment is a model with that weight
    world = th.mpe()
    assign, p = world.assignment, world.conditional
    assert abs(p - float(oracle.mpe_value())) <= TOL
    assert world.probability == pytest.approx(p * th.evidence_probability(), rel=1e-9, abs=1e-12)
    assert not any(k.startswith("choice(") for k in assign)  # internal atoms are never in the world
    named = assign
    fixed = conj(*[A(*_split(k)) if v else Not(A(*_split(k))) for k, v in named.items()])
    assert float(oracle.probability(fixed)) >= p - TOL
    # entropy
    ent = sum(_h(float(want[a])) for a in th.atoms)
    assert abs(th.entropy() - ent) <= 1e-8
    # ProbLog's own SDD evaluation of the rendered text
    named = [a for a in th.atoms if not a.startswith("choice(")]
    pl = problog_marginals(th.program_text, named)
    for k in named:
        assert abs(pl[k] - got[k]) <= TOL, (k, pl[k], got[k])


def test_marginals_of_atoms_refuses_a_name_that_is_no_probabilistic_atom():
    th = Theory.from_problog("0.3::red(a).\nrc(X) :- red(X).\nquery(rc(a)).\n")
    assert th.marginals(atoms=["red(a)"]) == {"red(a)": th.marginals()["red(a)"]}
    with pytest.raises(KeyError, match=r"not probabilistic atoms of the theory: rc\(a\), blue\(a\)"):
        th.marginals(atoms=["rc(a)", "blue(a)"])
    with pytest.raises(TypeError, match="not the string 'red"):
        th.marginals(atoms="red(a)")


def test_a_rule_head_is_not_reweighted_as_a_fact():
    """A probabilistic rule's grounding is an atom of the circuit, but its weight is the rule's: the program
    text could not say another weight for one grounding, so with_weights refuses it (and reweights facts)."""
    th = Theory.from_problog("0.3::cube(o1).\n0.4::lucky(X) :- cube(X).\nevidence(cube(o1), true).\nquery(lucky(o1)).\n")
    assert "lucky(o1)" in th.atoms and th.fact_atoms == ["cube(o1)"]
    with pytest.raises(ItlError, match="head of a probabilistic rule"):
        th.with_weights({"lucky(o1)": 0.5})
    fresh = Theory.from_problog(th.with_weights({"cube(o1)": 0.9}).program_text)
    assert abs(fresh.marginals()["lucky(o1)"] - 0.4) <= TOL


def _split(key: str) -> tuple[str, ...]:
    pred, _, rest = key.partition("(")
    return (pred, *rest.rstrip(")").split(",")) if rest else (pred,)


def _h(y: float) -> float:
    return 0.0 if y <= 0 or y >= 1 else -y * math.log(y) - (1 - y) * math.log(1 - y)


@settings(max_examples=50, deadline=None)
@given(st.data())
def test_weight_swaps_and_incremental_equal_fresh_compile(data):
    text, atoms, derived, objs = data.draw(programs())
    deltas = [formulas(atoms, derived, objs, data.draw) for _ in range(2)]
    try:
        th = Theory.from_problog(text)
        inc = th.conjoin(deltas[0]).conjoin(deltas[1])
        new_w = {a: data.draw(st.floats(0.05, 0.95)) for a in th.fact_atoms if not a.startswith(("red", "blue"))}
        got = inc.with_weights(new_w).marginals()
        once = inc.marginals(new_w)
    except InconsistentEvidence:
        return
    fresh = Theory.from_problog(inc.with_weights(new_w).program_text)
    want = fresh.marginals()
    for k in th.atoms:
        if k.startswith("choice(") and k not in want:
            # the rendered Δ is evidence, which ProbLog propagates before grounding the queries: the
            # choice of a probabilistic rule whose body the evidence decides is never grounded (body
            # false) or is the head's own node (body true, named by the head); the head (a query)
            # has the same marginal
            head = str(Term.from_string(k).args[2])
            assert abs(got[head] - want[head]) <= TOL
            continue
        assert abs(got[k] - want[k]) <= TOL
        assert abs(once[k] - want[k]) <= TOL
    # the original theory is untouched by all of this
    fresh0 = Theory.from_problog(text)
    try:
        before = th.marginals()
    except InconsistentEvidence:  # zero-probability evidence under the original weights
        with pytest.raises(InconsistentEvidence):
            fresh0.marginals()
        return
    assert before == fresh0.marginals()


# -- fixed cases ----------------------------------------------------------------------------------
def test_worked_example_b23():
    objs = ["o1", "o2", "o3", "o4"]
    text = "".join(f"0.5::{p}({o}).\n" for o in objs for p in ("red", "cube", "blue"))
    rc = lambda o: conj(A("red", o), A("cube", o))  # noqa: E731
    bc = lambda o: conj(A("blue", o), A("cube", o))  # noqa: E731
    b2 = Theory.from_problog(text).conjoin(conj(rc("o2"), *[Not(rc(o)) for o in objs if o != "o2"]))
    m = b2.marginals()
    assert abs(m["red(o1)"] - 1 / 3) < 1e-12 and abs(m["cube(o4)"] - 1 / 3) < 1e-12
    b23 = b2.conjoin(conj(bc("o4"), *[Not(bc(o)) for o in objs if o != "o4"]))
    m = b23.marginals()
    assert abs(m["red(o1)"] - 0.4) < 1e-12 and abs(m["cube(o1)"] - 0.2) < 1e-12
    assert abs(m["blue(o1)"] - 0.4) < 1e-12 and m["red(o4)"] == 0 and abs(m["cube(o4)"] - 1) < 1e-12  # exact: Δ excludes red(o4): the engine's 0


def test_inconsistent_conjoin_names_source_and_leaves_state():
    th = Theory.from_problog("0.3::red(o1).\n0.6::red(o2).\n")
    th2 = th.conjoin(Count((A("red", "o1"), A("red", "o2")), "==", 1), source="the one red")
    before = th2.marginals()
    with pytest.raises(InconsistentEvidence) as err:
        th2.conjoin(conj(A("red", "o1"), A("red", "o2")), source="No. This is red.")
    assert "No. This is red." in str(err.value) and err.value.culprit == "No. This is red."
    assert th2.marginals() == before and len(th2.formulas) == 1


def test_inconsistent_program_evidence():
    with pytest.raises(InconsistentEvidence):
        Theory.from_problog("a :- fail.\nevidence(a).\n")
    # the error names the first evidence after which no model is left
    with pytest.raises(InconsistentEvidence, match=r"evidence\(c, false\)") as err:
        Theory.from_problog("0.5::a. 0.5::b.\nc :- a, b.\nevidence(a).\nevidence(b).\nevidence(c, false).\n")
    assert err.value.culprit == "evidence(c, false)"


def test_syntax_error_names_line_and_column():
    with pytest.raises(ParseError) as err:
        Theory.from_problog("0.5::red(o1).\n0.5::red(o2.\n")
    assert err.value.line == 2 and err.value.column is not None


def test_closed_world_and_deterministic_atoms():
    th = Theory.from_problog("0.5::red(o1).\ncube(o1).\nrc(X) :- red(X), cube(X).\n")
    assert th.probability(A("blue", "o1")) == 0.0  # exact: unknown predicate: false, the engine's 0
    assert th.probability(A("cube", "o1")) == 1.0  # exact: a certain fact: the engine's 1.0 (φ ∧ Δ is Δ)
    assert abs(th.probability(A("rc", "o1")) - 0.5) < 1e-12
    th2 = th.conjoin(Not(A("rc", "o1")))
    assert th2.marginals()["red(o1)"] == 0.0  # exact: Δ excludes red(o1): the engine's 0
    assert abs(Theory.from_problog(th2.program_text).marginals()["red(o1)"]) < 1e-12


def test_cyclic_program():
    text = "0.5::e(a,b). 0.5::e(b,a). 0.5::e(b,c).\np(X,Y) :- e(X,Y).\np(X,Y) :- e(X,Z), p(Z,Y).\nquery(p(a,c)).\n"
    th = Theory.from_problog(text)
    want = Oracle(text).marginals()
    got = th.marginals()
    assert abs(got["p(a,c)"] - float(want["p(a,c)"])) < TOL
    th2 = th.conjoin(A("p", "b", "a"))
    assert abs(th2.marginals()["e(b,a)"] - 1.0) < TOL


def test_zero_one_weights_and_mpe():
    th = Theory.from_problog("1.0::a. 0.0::b. 0.7::c.\nd :- a, c.\nquery(d).\n")
    m = th.marginals()
    assert m["a"] == pytest.approx(1.0, rel=1e-9, abs=1e-12) and m["b"] == 0.0 and abs(m["d"] - 0.7) < 1e-12  # exact: b weighs 0, log 0 = -inf: the engine's 0
    world = th.mpe()
    assert world.assignment == {"a": True, "b": False, "c": True} and abs(world.conditional - 0.7) < 1e-12
    assert world.derived == {"d": True} and abs(world.probability - 0.7) < 1e-12
    with pytest.raises(InconsistentEvidence):
        th.conjoin(A("b")).marginals()


def test_render_counting_is_compact_and_exact():
    objs = [f"o{i}" for i in range(1, 9)]
    f = Count(tuple(conj(A("red", o), A("cube", o)) for o in objs), "==", 2)
    text = formula_to_problog(f, "u1")
    assert text.count("\n") < 20 and "count_eq" in text
    prog = "".join(f"0.5::red({o}). 0.4::cube({o}).\n" for o in objs)
    full = render_program(prog, [("u1", f)])
    pl = problog_marginals(full, ["red(o1)"])
    th = Theory.from_problog(prog).conjoin(f)
    assert abs(pl["red(o1)"] - th.marginals()["red(o1)"]) < TOL


def test_enumerate_formula():
    f = Count((A("a"), A("b"), A("c")), ">=", 2)
    p = probability(f, {"a": 0.5, "b": 0.5, "c": 0.5})
    assert p == Fraction(1, 2)
    th = Theory.from_problog("0.5::a. 0.5::b. 0.5::c.\n")
    assert abs(th.probability(f) - 0.5) < 1e-12
