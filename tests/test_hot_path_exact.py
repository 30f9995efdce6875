"""The decision's fast paths compute the very floats of the plain computations they stand in for.

Each fast path skips work (a WMC pass, a traversal, a numpy call) or fuses loops; the plain computation
is written out here as the reference, and results are compared bit for bit (``float.hex`` / array bytes),
not within a tolerance.
"""

from __future__ import annotations

from dataclasses import fields

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from itl.belief import Belief
from itl.belief.state import _Snapshot
from itl.dialogue.referents import satisfier_sets
from itl.errors import InconsistentEvidence
from itl.language import parse_refexpr
from itl.logic.formula import Atom, Const, Not, Var, conj
from itl.reasoning import Theory
from itl.reasoning.circuit import Wmc
from itl.reasoning.entropy import binary_entropy
from itl.ties import ATOL, RTOL, tied_with_best_columns
from tests.test_reasoning_engine import formulas, programs


def A(p: str, *args: str) -> Atom:
    return Atom(p, tuple(Const(a) for a in args))


def hexes(values) -> list[str]:
    return [float(v).hex() for v in values]


# ---- the conjunction chain: probabilities read lazily, inner WMC passes skipped ---------------------------

def eager_chain(th: Theory, conjuncts) -> list[float]:
    """The chain's probabilities as computed before it was lazy: each step's own CON of the conjunction,
    0 from the first step whose probability is 0 on."""
    out, dead = [], False
    for k in range(1, len(conjuncts) + 1):
        p = 0.0 if dead else th.probability(conj(*conjuncts[:k]))
        dead = dead or p == 0.0  # exact: mirrors the chain's own test for a zero prefix
        out.append(p)
    return out


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_a_lazy_chain_reads_the_eager_chains_floats(data):
    text, atoms, derived, objs = data.draw(programs())
    try:
        th = Theory.from_problog(text)
        th.refinement()
    except InconsistentEvidence:  # no model, or probability zero under the weights
        return
    conjuncts = [formulas(atoms, derived, objs, data.draw) for _ in range(data.draw(st.integers(1, 4)))]
    # read the probability at a drawn subset of the steps only, as the search reads only its leaves
    read = data.draw(st.lists(st.booleans(), min_size=len(conjuncts), max_size=len(conjuncts)))
    chain, got = th.refinement(), []
    for f, now in zip(conjuncts, read, strict=True):
        chain = chain.conjoin(f)
        got.append(chain if not now else chain.probability)
        if now:
            assert chain.excluded == (chain.probability == 0.0)  # exact: excluded means exactly 0 (a false circuit or an underflow)
    got = [g if isinstance(g, float) else g.probability for g in got]
    assert hexes(got) == hexes(eager_chain(th, conjuncts))


def test_an_underflowing_prefix_makes_every_extension_zero():
    """Three facts of weight 1e-200: the second prefix's probability underflows to 0 although its circuit
    is not false; the chain stays 0 from there, read lazily or not."""
    th = Theory.from_problog("0.1::a. 0.1::b. 0.1::c. 0.5::d.\n").with_weights({"a": 1e-200, "b": 1e-200,
                                                                                  "c": 1e-200})
    steps = [A("a"), A("b"), A("c"), A("d")]
    eager = eager_chain(th, steps)
    assert eager[0] == pytest.approx(1e-200, rel=1e-12) and eager[1:] == [0.0, 0.0, 0.0]  # exact: 1e-400 underflows to 0 in every IEEE double arithmetic
    chain = th.refinement()
    for f in steps:
        chain = chain.conjoin(f)
    assert chain.probability == 0.0  # exact: 1e-400 underflows to 0 in every IEEE double arithmetic
    assert not chain.node.is_false()  # zero by underflow, not by the circuit
    assert chain.excluded  # read: known now


def test_excluded_needs_no_pass_only_under_weights_without_zeros():
    th = Theory.from_problog("0.3::a. 0.6::b. 0::z.\n")
    ok = th.refinement().conjoin(A("a"))
    assert not ok._lw.all_finite  # z has weight 0: log 0 = -inf
    assert not ok.excluded and ok.probability == pytest.approx(0.3)
    zero = th.refinement().conjoin(A("z"))
    assert not zero.node.is_false() and zero.excluded  # the pass decides: weight 0
    assert th.refinement().conjoin(conj(A("a"), Not(A("a")))).excluded  # a false circuit: no pass
    free = Theory.from_problog("0.3::a. 0.6::b.\n").refinement().conjoin(A("b"))
    assert free._lw.all_finite and not free.excluded and free._p is None  # decided without a WMC pass


def brute_satisfier_sets(b: Belief, ref, kind: str) -> dict[tuple[str, ...], float]:
    from itl.logic.propositional import instantiate_ref
    from itl.logic.simplify import mk_not

    objs = b.objects
    phis = [instantiate_ref(ref, o, objs) for o in objs]
    out = {}
    for mask in range(1 << len(objs)):
        chosen = tuple(o for i, o in enumerate(objs) if mask >> i & 1)
        f = conj(*(phis[i] if mask >> i & 1 else mk_not(phis[i]) for i in range(len(objs))))
        p = b.con(f, kind)
        if p > 0.0 and (ref.quantifier.kind != "the" or len(chosen) == ref.quantifier.n):
            out[chosen] = p
    return out


@pytest.mark.parametrize("prior", [0.0, 1.0, 0.5])
def test_the_referent_search_under_weights_with_zeros_and_ones_is_the_enumeration(prior):
    """Base weights with a prior of exactly 0 or 1 for a symbol (some literal weights are 0, so inner
    nodes take their WMC pass) and without: the leaves are exactly the subsets of non-zero CON."""
    objs = ["o1", "o2", "o3", "o4"]
    b = Belief(objs, np.random.default_rng(3).normal(size=(4, 3)), vocabulary=["red", "cube"])
    b.set_prior("cube", prior)
    b.update(A("red", "o2"))
    for text in ("the two red cubes", "every red cube", "the one cube"):
        ref = parse_refexpr(text)
        for kind in ("base", "grounded"):
            got = {c.objects: c.probability for c in satisfier_sets(b, ref, kind=kind)}
            want = brute_satisfier_sets(b, ref, kind)
            if ref.quantifier.kind == "every":
                want = {d: p for d, p in want.items() if d}
            assert got.keys() == want.keys()
            assert all(got[d] == pytest.approx(p, abs=1e-12) for d, p in want.items())


# ---- marginals: one comprehension when every atom is its fact -------------------------------------------

def test_marginals_are_each_literals_own_marginal_bit_for_bit():
    th = Theory.from_problog("0.3::a. 0.6::b. 0.25::c. 0.9::d.\n").conjoin(conj(A("a"), Not(A("c"))) | A("d"))
    weights = {"b": 0.125, "d": 0.7}
    got = th.marginals(weights=weights)
    lw = th._comp.log_weights(weights)
    wmc = Wmc(th._delta, lw)
    want = {at.name: min(wmc.marginal(v), 1.0) for v, at in enumerate(th._comp.atomics, start=1)}
    assert list(got) == list(want) and hexes(got.values()) == hexes(want.values())
    assert th.marginals(weights=weights, atoms=("d", "a")) == {"d": got["d"], "a": got["a"]}
    assert hexes(th.marginal_values(weights, ("d", "a"))) == hexes([got["d"], got["a"]])


def test_marginal_values_take_the_general_path_where_an_atom_is_no_fact():
    """An atom with clauses of its own, or a query with its own grounding, is read as marginals reads it."""
    th = Theory.from_problog("0.3::a. 0.6::b.\na :- b.\nquery(a).\n")
    got = th.marginals()
    assert th._core.fact_variables(th._comp, ("a", "b")) is None
    assert hexes(th.marginal_values(None, ("a", "b"))) == hexes([got["a"], got["b"]])
    assert got["a"] == pytest.approx(1 - 0.7 * 0.4, abs=1e-15)


# ---- the tie mask and the entropy: the general formula where every value is finite -------------------

def general_tie_mask(vals: np.ndarray, lowest: bool) -> np.ndarray:
    m = vals.min(axis=0) if lowest else vals.max(axis=0)
    with np.errstate(invalid="ignore"):
        close = np.abs(vals - m) <= np.maximum(RTOL * np.maximum(np.abs(vals), np.abs(m)), ATOL)
    return (vals == m) | (close & np.isfinite(vals) & np.isfinite(m))


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 6), st.integers(1, 5), st.integers(0, 2**32 - 1), st.booleans())
def test_the_finite_tie_mask_is_the_general_one(rows, cols, seed, lowest):
    rng = np.random.default_rng(seed)
    vals = rng.choice([0.0, -0.0, 0.25, 1.0, 1.0 + 1e-13, 1.0 - 1e-13, 0.5], size=(rows, cols))
    vals = np.where(rng.random((rows, cols)) < 0.3, rng.normal(size=(rows, cols)), vals)
    assert np.array_equal(tied_with_best_columns(vals, lowest=lowest), general_tie_mask(vals, lowest))
    vals[0, 0] = np.inf  # not finite: the general path
    assert np.array_equal(tied_with_best_columns(vals, lowest=lowest), general_tie_mask(vals, lowest))
    vals[0, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        tied_with_best_columns(vals)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(0.0, 1.0) | st.sampled_from([0.0, 1.0, 1e-300, 1 - 2**-53]), min_size=1, max_size=40))
def test_the_entropy_inside_zero_one_is_the_guarded_formula(ys):
    y = np.array(ys)
    inside = (y > 0.0) & (y < 1.0)
    safe = np.where(inside, y, 0.5)
    want = np.where(inside, -safe * np.log(safe) + -(1.0 - safe) * np.log(1.0 - safe), 0.0)
    assert binary_entropy(y).tobytes() == want.tobytes()
    assert binary_entropy(ys[0]).shape == ()  # a scalar gives a 0-d array either way


# ---- the belief's own shortcuts -------------------------------------------------------------------------

def test_a_non_ground_formula_is_refused_every_time():
    th = Theory.from_problog("0.3::red(a).\n")
    f = Atom("red", (Var("X"),))
    for _ in range(2):  # the second time the answer is remembered
        with pytest.raises(ValueError, match="ground formula"):
            th.conjoin(f)


def test_the_snapshot_fields_are_in_the_order_the_update_builds_them():
    """Update builds its snapshots positionally (no dataclasses.replace on the hot path): a field added
    or moved must be placed there too."""
    assert [f.name for f in fields(_Snapshot)] == [
        "config", "scene", "vocabulary", "rules", "derived", "delta", "theory", "memory", "prototypes",
        "base_weights", "grounded_weights", "cache"]
    b = Belief(["o1", "o2"], np.eye(2), vocabulary=["red"])
    h = b.hypothetical(A("red", "o1"), source="hypothetical")
    assert h._s.config is b._s.config and h._s.scene is b._s.scene and h._s.rules is b._s.rules
    assert h.delta[-1][0] == A("red", "o1") and h._s.memory.scene_y[0, 0] == pytest.approx(1.0, rel=1e-9, abs=1e-12)


# ---- log weights: the comprehension without AD members ----------------------------------------------------

EDGES = [0.0, 5e-324, 1e-300, 0.25, 0.5, 0.5 + 2.0**-53, 1.0 - 2.0**-53, 1.0]


@given(st.lists(st.one_of(st.sampled_from(EDGES), st.floats(0.0, 1.0)), min_size=1, max_size=12))
def test_log_weights_without_ads_are_the_general_formulas(ps: list[float]) -> None:
    """Without AD members every ¬x weighs 1 − p: the shorter test q < 1 selects exactly the values the
    general formula's 1 − q > 0 does, and the logs are the same calls."""
    import math

    names = [f"a{i}" for i in range(len(ps))]
    th = Theory.from_problog("".join(f"0.5::{n}.\n" for n in names))
    comp = th._comp
    assert not comp.ad_groups
    pos, neg = comp.log_weights(dict(zip(names, ps, strict=True)))
    p = [0.0] * len(pos)
    for n, q in zip(names, ps, strict=True):
        p[comp.var_of_name[n]] = q
    want_pos = [0.0] + [math.log(q) if q > 0.0 else -math.inf for q in p[1:]]
    want_neg = [0.0] + [math.log(1.0 - q) if 1.0 - q > 0.0 else -math.inf for q in p[1:]]
    assert hexes(pos) == hexes(want_pos) and hexes(neg) == hexes(want_neg)


def test_log_weights_of_ad_members_keep_their_unit_negation() -> None:
    import math

    th = Theory.from_problog("0.2::red(a); 0.3::blue(a).\n0.4::cube(a).\n")
    comp = th._comp
    pos, neg = comp.log_weights({"cube(a)": 1.0})
    v = comp.var_of_name
    assert neg[v["red(a)"]] == 0.0 and neg[v["blue(a)"]] == 0.0 and neg[v["cube(a)"]] == -np.inf  # exact: the literal log weights 0.0 (an AD member's ¬x weighs 1) and -inf (log 0)
    assert pos[v["red(a)"]] == math.log(0.2)  # exact: the same math.log call on the same weight
