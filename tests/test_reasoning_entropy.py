"""Binary entropy: exact at 0 and 1, textbook formula inside, vectorised."""

from __future__ import annotations

import math
import warnings

import pytest

from itl.reasoning.entropy import binary_entropy


def test_ends_are_exactly_zero_without_warnings() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        h = binary_entropy([0.0, 1.0, -1e-17, 1.0 + 1e-16])
    assert h.tolist() == [0.0, 0.0, 0.0, 0.0]  # exact: the ends are the literal 0


def test_inside_equals_the_formula() -> None:
    """numpy's vectorised log may round an ulp away from libm's on another CPU: the contract's tolerance."""
    ys = [1e-300, 1e-9, 0.1, 1 / 3, 0.5, 0.73, 1 - 1e-9]
    want = [-y * math.log(y) + -(1.0 - y) * math.log(1.0 - y) for y in ys]
    assert binary_entropy(ys).tolist() == pytest.approx(want, rel=1e-9, abs=1e-12)
    assert math.isclose(float(binary_entropy(0.5)), math.log(2), rel_tol=1e-9, abs_tol=1e-12)
