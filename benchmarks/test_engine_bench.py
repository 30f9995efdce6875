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
