"""pytest-benchmark figures for MAP with the tie rule (run: pytest benchmarks --benchmark-enable).

Target (issue 11): ``Belief.map_assignment`` ≤ 10 ms at 8 objects × 13 symbols.  Each round uses a
fresh theory value with the same Δ (``with_weights({})``), so reading the circuit is included;
base weights are all 0.5, so every model of Δ ties.  These are figures, not asserts.
"""

from __future__ import annotations

import pytest

from itl.belief.mpe import canonical_mpe
from itl.benchmarking import workloads


@pytest.fixture(scope="module")
def belief():
    return workloads.belief(8, 4, 13)


@pytest.mark.parametrize("kind", ["grounded", "base"])
def test_map_assignment(benchmark, belief, kind):
    weights, atoms = belief.weights(kind), belief.atoms()
    benchmark(lambda: canonical_mpe(belief.theory.with_weights({}), weights, atoms))
