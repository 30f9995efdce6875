"""The one tie rule of itl.ties: ties within the tolerance, the canonical winner, the hooks.

The perturbation hook must be able to expose a naive float argmax: the exploration questions of the
rearrangement session below have Q values equal in exact arithmetic (equal answers and costs) that
come out of float sums a few ulps apart.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from itl.ties import (
    ATOL,
    RTOL,
    best,
    best_index,
    compared,
    counts,
    perturbed,
    tie,
    tied_with_best,
    tied_with_best_columns,
)

# Q of "every blue rectangle" and "every cyan cube" on another machine: equal in exact arithmetic
ISSUE_QS = [-0.3, 0.04804705386570729, 0.04804705386570762, 0.01]


def naive_argmax(values: list[float]) -> int:
    """A plain float argmax (first maximum) over the values as the rule sees them, scanned in reverse
    under the hook as the rule scans them."""
    seen = compared(values)
    order = list(range(len(seen)))
    if os.environ.get("ITL_TIE_PERTURB"):
        order.reverse()
    return max(order, key=seen.__getitem__)


def test_tie_is_relative_with_an_absolute_floor() -> None:
    assert tie(1.0, 1.0 + 0.9e-9) and not tie(1.0, 1.0 + 1.1e-9)
    assert tie(1e6, 1e6 + 900.0 * 1e-6) and not tie(1e6, 1e6 + 1.1e-3)
    assert tie(0.0, 0.9e-12) and not tie(0.0, 1.1e-12)
    assert tie(5e-13, -4e-13) and not tie(1e-20, 2e-20, atol=0.0)  # relative only: a factor 2 apart
    assert tie(float("-inf"), float("-inf")) and not tie(float("-inf"), -1e300)
    assert RTOL == 1e-9 and ATOL == 1e-12  # exact: the module's constants


def test_the_winner_is_the_first_candidate_tying_with_the_best() -> None:
    assert best_index(ISSUE_QS, context="t") == 1  # the float argmax is 2
    assert best_index([1.0, 3.0, 3.0 + 1e-12, 2.0], context="t") == 1
    assert best_index([3.0, 1.0, 3.0 + 1e-12], context="t", lowest=True) == 1
    assert best_index([2.0, 1.0, 1.0 + 1e-15], context="t", lowest=True) == 1
    # not transitive: a ≈ b ≈ c but a and c differ by more than the tolerance; anchored at the best (c)
    a, b, c = 1.0, 1.0 + 0.8e-9, 1.0 + 1.6e-9
    assert tie(a, b) and tie(b, c) and not tie(a, c)
    assert best_index([a, b, c], context="t") == 1 and best_index([c, b, a], context="t") == 0
    assert best(["x", "y", "z"], {"x": 0.1, "y": 0.3, "z": 0.3}.__getitem__, context="t") == "y"
    assert tied_with_best([0.3, 0.1, 0.3 + 1e-16, 0.2]).tolist() == [0, 2]
    assert tied_with_best([0.0, 1e-13, 2e-12, 0.5], lowest=True).tolist() == [0, 1]
    assert tied_with_best([float("inf"), 1e308, float("inf")]).tolist() == [0, 2]


def test_bad_scores_are_refused_naming_the_decision() -> None:
    with pytest.raises(ValueError, match="policy: no candidate"):
        best_index([], context="policy")
    with pytest.raises(ValueError, match="planner: a candidate's score is NaN"):
        best_index([1.0, float("nan")], context="planner")


def test_the_hook_exposes_a_naive_argmax_but_not_the_rule() -> None:
    naive, rule = set(), set()
    for seed in range(12):
        with perturbed(seed, 1e-13):
            naive.add(naive_argmax(ISSUE_QS))
            rule.add(best_index(ISSUE_QS, context="t"))
    assert naive == {1, 2} and rule == {1}
    exact = [0.5, 0.5, 0.25]  # an exact float tie: the reversed scan alone moves the naive argmax
    with perturbed(0, 0.0):
        assert naive_argmax(exact) == 1 and best_index(exact, context="t") == 0


def test_the_hook_changes_only_the_comparison_and_is_undone() -> None:
    values = [0.1, 0.2]
    with perturbed(3, 1e-13):
        seen = compared(values)
        assert seen != values and all(abs(s - v) <= 1e-13 * v for s, v in zip(seen, values, strict=True))
        assert os.environ["ITL_TIE_PERTURB"] == "3:1e-13"
    assert values == [0.1, 0.2] and compared(values) == values and "ITL_TIE_PERTURB" not in os.environ  # exact: the list given, unchanged


def test_counts_see_the_tied_decisions() -> None:
    before = counts()
    best_index(ISSUE_QS, context="t")
    best_index([1.0, 2.0], context="t")
    after = counts()
    assert after["decisions"] - before["decisions"] == 2 and after["tied"] - before["tied"] == 1


def test_the_audit_log_has_one_line_per_decision_the_rule_changed(tmp_path, monkeypatch) -> None:
    log = tmp_path / "ties.log"
    monkeypatch.setenv("ITL_TIE_LOG", str(log))
    best_index(ISSUE_QS, context="policy: Q over the candidates")  # changed: 2 -> 1
    best_index([0.5, 0.5, 0.25], context="exact")  # exact tie: the float argmax is the first, no change
    best_index([1.0, 2.0], context="clear")
    best_index([3.0, 1.0 + 4.4e-16, 1.0], context="lowest", lowest=True)  # changed: 2 -> 1
    lines = log.read_text().splitlines()
    assert len(lines) == 2
    assert lines[0].startswith("policy: Q over the candidates\tmax\tchosen #1 = 0.04804705386570729\t"
                               "float argmax #2 = 0.04804705386570762\tof 4")
    assert lines[1].startswith("lowest\tmin\tchosen #1 = 1.0000000000000004\tfloat argmin #2 = 1.0\tof 3")


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 6), st.integers(1, 5), st.integers(0, 2**31 - 1), st.booleans())
def test_tie_classes_of_columns_are_those_of_each_column(rows: int, cols: int, seed: int, lowest: bool) -> None:
    """One vectorised pass gives every column the tie class tied_with_best gives it alone: values a few
    ulps apart (another CPU's summation order) tie, values 1e-6 apart do not."""
    rng = np.random.default_rng(seed)
    base = rng.choice([0.0, 0.3, 0.5, 1.0, -2.0], size=(rows, cols))
    m = base * (1.0 + rng.choice([0.0, 4e-16, -4e-16, 1e-6], size=(rows, cols))) + rng.choice([0.0, 1e-13], size=(rows, cols))
    mask = tied_with_best_columns(m, lowest=lowest)
    for j in range(cols):
        assert np.flatnonzero(mask[:, j]).tolist() == tied_with_best(m[:, j], lowest=lowest).tolist()
    with perturbed(seed, 1e-13):
        assert tied_with_best_columns(m, lowest=lowest) is None  # the caller then asks column by column
