"""pytest-benchmark figures for the inference engine (run: pytest benchmarks --benchmark-enable).

Targets (8 objects × 13 predicates × 4 constraints): marginals after conjoining a new
utterance ≤ 20 ms median, re-evaluation with new weights ≤ 2 ms.  These are figures, not asserts.
"""

from __future__ import annotations

import itertools
import random

import pytest

from itl.benchmarking import workloads
from itl.reasoning import Theory


@pytest.fixture(scope="module", params=[4, 8, 16])
def belief(request):
    w = workloads.make(request.param, 4)
    th = Theory.from_problog(w.program)
    for f in w.base:
        th = th.conjoin(f)
    return w, th


def test_compile(benchmark, belief):
    w, _ = belief

    def build():
        th = Theory.from_problog(w.program)
        for f in w.base:
            th = th.conjoin(f)
        return th

    benchmark(build)


def test_update_marginals(benchmark, belief):
    w, th = belief
    cycle = itertools.cycle(w.utterances)
    benchmark(lambda: th.conjoin(next(cycle)).marginals())


def test_reweight_marginals(benchmark, belief):
    w, th = belief
    hyp = th.conjoin(w.utterances[0])
    rng = random.Random(0)
    weights = [w.reweights(rng) for _ in range(16)]
    cycle = itertools.cycle(weights)
    benchmark(lambda: hyp.marginals(next(cycle)))


def test_mpe(benchmark, belief):
    w, th = belief
    hyp = th.conjoin(w.utterances[0])
    benchmark(hyp.mpe)


@pytest.fixture(scope="module", params=[8, 16, 24, 32])
def nested(request):
    """The nested workload (the same 6 constraints at every size) in the components order fitted to its
    base Δ and first utterance; targets at 32 objects: update ≤ 50 ms, MPE ≤ 100 ms."""
    from itl.reasoning.vtree import order_key

    w = workloads.make_nested(request.param, 6)
    key = order_key("components", [*w.base, w.utterances[0]])

    def compiled() -> Theory:
        th = Theory.from_problog(w.program, order_key=key)
        for f in w.base:
            th = th.conjoin(f)
        return th

    return w, compiled


def test_nested_update_marginals(benchmark, nested):
    w, compiled = nested
    # a new compilation before each round (not timed): the SDD manager's apply cache would answer a repeat
    benchmark.pedantic(lambda th: th.conjoin(w.utterances[0]).marginals(), setup=lambda: ((compiled(),), {}),
                       rounds=10)


def test_nested_mpe(benchmark, nested):
    w, compiled = nested
    benchmark.pedantic(lambda hyp: hyp.mpe(), setup=lambda: ((compiled().conjoin(w.utterances[0]),), {}), rounds=10)
