"""The vtree's predicate order changes the circuit, never the numbers: every order against brute force."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from itl.errors import InconsistentEvidence, UnknownVtreeOrder
from itl.logic.formula import Atom, Const, Count, Not, conj
from itl.reasoning import Theory
from itl.reasoning.oracle import Oracle
from itl.reasoning.vtree import VTREE_ORDERS, components_key, first_use_key, order_key, predicate_groups

TOL = 1e-9
PREDS = ("blue", "cube", "red", "small")


def A(p: str, o: str) -> Atom:
    return Atom(p, (Const(o),))


@st.composite
def cases(draw):
    """A program of independent facts (one AD per object sometimes) and a Δ of counted conjuncts plus literals,
    shaped like the benchmark workload; the predicates of the counts are drawn so first use differs from
    alphabetical."""
    objs = [f"o{i}" for i in range(1, draw(st.integers(2, 3)) + 1)]
    w = st.floats(0.05, 0.95).map(lambda x: round(x, 3))
    lines = []
    for o in objs:
        if draw(st.booleans()):
            wr = draw(st.floats(0.05, 0.6).map(lambda x: round(x, 3)))
            lines.append(f"{wr}::red({o}); {round(0.9 - wr, 3)}::blue({o}).")
        else:
            lines += [f"{draw(w)}::red({o}).", f"{draw(w)}::blue({o})."]
        lines += [f"{draw(w)}::cube({o}).", f"{draw(w)}::small({o})."]
    atoms = [A(p, o) for o in objs for p in PREDS]
    lit = st.sampled_from(atoms).flatmap(lambda a: st.sampled_from([a, Not(a)]))

    def constraint():
        p, q = draw(st.permutations(PREDS))[:2]
        cnt = Count(tuple(conj(A(p, o), A(q, o)) for o in objs), draw(st.sampled_from(["==", ">=", "<="])),
                    draw(st.integers(0, len(objs))))
        return conj(cnt, *draw(st.lists(lit, max_size=2)))

    deltas = [constraint() for _ in range(draw(st.integers(1, 3)))]
    query = constraint() if draw(st.booleans()) else draw(lit)
    return "\n".join(lines) + "\n", deltas, query


def _theory(text, deltas, order):
    th = Theory.from_problog(text, order_key=order_key(order, deltas))
    for f in deltas:
        th = th.conjoin(f)
    return th


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cases())
def test_both_orders_match_the_enumerator(case):
    text, deltas, query = case
    oracle = Oracle(text, deltas)
    if oracle.z == 0:
        for order in VTREE_ORDERS:
            with pytest.raises(InconsistentEvidence):
                _theory(text, deltas, order)
        return
    want = oracle.marginals()
    for order in VTREE_ORDERS:
        th = _theory(text, deltas, order)
        got = th.marginals()
        assert set(got) == set(want)
        for k, v in got.items():
            assert abs(v - float(want[k])) <= TOL, (order, k, v, want[k])
        assert abs(th.mpe().conditional - float(oracle.mpe_value())) <= TOL, order
        assert abs(th.probability(query) - float(oracle.probability(query))) <= TOL, order


def test_first_use_ranks_counted_predicates_first_and_keeps_objects_major():
    objs = ["o1", "o2", "o10"]
    delta = [conj(Not(A("white", "o1")), Count(tuple(conj(A("small", o), A("red", o)) for o in objs), "==", 1)),
             Count(tuple(conj(A("green", o), A("small", o)) for o in objs), "==", 1)]
    key = first_use_key(delta)
    names = [f"{p}({o})" for o in objs for p in ("red", "white", "cube", "green", "small")]
    # per object: small, red, green (counted, in first use), white (a literal), cube (unused); o10 after o2
    assert sorted(names, key=key) == [f"{p}({o})" for o in ("o1", "o2", "o10")
                                      for p in ("small", "red", "green", "white", "cube")]
    assert order_key("alphabetical", delta) is None  # the default object-major key


def test_first_use_changes_the_variable_order():
    text = "".join(f"0.5::{p}(o{i}).\n" for i in (1, 2) for p in PREDS)
    delta = [Count(tuple(conj(A("small", o), A("blue", o)) for o in ("o1", "o2")), "==", 1)]
    alpha = _theory(text, delta, "alphabetical")._comp
    first = _theory(text, delta, "first-use")._comp
    name = {v: a.name for v, a in enumerate(alpha.atomics, start=1)}
    assert [name[v] for v in alpha.var_order[:4]] == ["blue(o1)", "cube(o1)", "red(o1)", "small(o1)"]
    assert [name[v] for v in first.var_order[:4]] == ["small(o1)", "blue(o1)", "cube(o1)", "red(o1)"]


def test_unknown_order_is_one_clear_error():
    with pytest.raises(UnknownVtreeOrder, match="vtree order: expected one of alphabetical, first-use, components, fitted, got 'size'"):
        order_key("size")


def test_engine_rows_of_every_order_side_by_side():
    from itl.benchmarking import engine as bench

    rows = [bench.bench_one(4, n_constraints=3, problog=False, vtree_order=o) for o in VTREE_ORDERS]
    lines = bench.format_table(rows, 60, show_order=True).splitlines()
    assert [ln.split()[0] for ln in lines[2:]] == list(VTREE_ORDERS)
    assert all(len(ln) < 120 for ln in lines)
    assert [r.vtree_order for r in rows] == list(VTREE_ORDERS)


def _exactly(p: str, q: str, objs, c: int):
    return Count(tuple(conj(A(p, o), A(q, o)) for o in objs), "==", c)


def test_groups_are_what_non_literal_conjuncts_relate():
    objs = ["o1", "o2"]
    delta = [conj(_exactly("red", "cube", objs, 1), Not(A("small", "o1")), A("blue", "o2")),
             _exactly("blue", "small", objs, 1)]
    assert sorted(map(sorted, predicate_groups(delta))) == [["blue", "small"], ["cube", "red"]]  # literals relate nothing
    from itl.logic.formula import Or
    linked = [*delta, Or((A("cube", "o1"), A("small", "o2")))]  # a disjunction relates its predicates
    assert sorted(map(sorted, predicate_groups(linked))) == [["blue", "cube", "red", "small"]]


def test_components_give_each_group_its_own_stretch_object_major_within_it():
    objs = ["o1", "o2", "o10"]
    delta = [_exactly("small", "red", objs, 1), _exactly("green", "cube", objs, 1)]
    names = [f"{p}({o})" for o in objs for p in ("red", "white", "cube", "green", "small")]
    assert sorted(names, key=components_key(delta)) == [
        *(f"{p}({o})" for o in ("o1", "o2", "o10") for p in ("small", "red")),
        *(f"{p}({o})" for o in ("o1", "o2", "o10") for p in ("green", "cube")),
        *(f"white({o})" for o in ("o1", "o2", "o10")),  # in no formula: last, object-major
    ]


def test_independent_constraints_add_their_circuit_sizes_under_components():
    """Object-major orders track the product of the counts of independent constraints; grouped, the
    circuit holds one group after the other, so its size is about the sum of the groups' sizes."""
    objs = [f"o{i}" for i in range(1, 13)]
    text = "".join(f"0.5::{p}({o}).\n" for o in objs for p in PREDS)
    a, b = _exactly("red", "cube", objs, 3), _exactly("blue", "small", objs, 3)
    both = {o: _theory(text, [a, b], o).size for o in VTREE_ORDERS}
    alone = sum(_theory(text, [f], "components").size for f in (a, b))
    assert both["components"] <= alone + 4  # joining two groups adds a node or two
    assert both["alphabetical"] > 3 * both["components"] and both["first-use"] > 3 * both["components"]
    small = objs[:4]  # the numbers are the same in every order: brute force on 4 objects (2^16 worlds)
    text4 = "".join(f"0.5::{p}({o}).\n" for o in small for p in PREDS)
    delta4 = [_exactly("red", "cube", small, 1), _exactly("blue", "small", small, 2)]
    want = Oracle(text4, delta4).marginals()
    for order in VTREE_ORDERS:
        got = _theory(text4, delta4, order).marginals()
        assert max(abs(got[k] - float(want[k])) for k in want) <= TOL


def test_the_fitted_row_counts_and_times_its_refits():
    """The default engine path is a belief's: fitted to the base Δ, refitted inside the update for each
    utterance that joins two groups; the refits are counted and timed, and the numbers agree with ProbLog."""
    from itl.benchmarking import engine as bench
    from itl.benchmarking import workloads
    from itl.reasoning.vtree import order_key

    row = bench.bench_one(6, n_constraints=3, cap=60, seed=1)
    assert row.vtree_order == "fitted"
    w = workloads.make(6, 3, 13, seed=1)
    fit = order_key("fitted", w.base)
    joining = sum(not fit.fits([*w.base, u]) for u in w.utterances)
    assert row.refits == joining == 5
    assert row.itl_refit_ms is not None and row.itl_refit_ms > 0
    assert row.max_abs_diff is not None and row.max_abs_diff <= 1e-9
