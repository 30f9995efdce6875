"""A trace's numbers read the same on every CPU: a value that rounds to zero prints without a sign."""

from __future__ import annotations

import pytest

from itl.number_text import fixed


@pytest.mark.parametrize(("value", "text"), [
    (-1e-17, "0.000"), (1e-17, "0.000"), (-0.0, "0.000"), (0.0, "0.000"), (-0.0004999, "0.000"),
    (-0.0006, "-0.001"), (-1.5, "-1.500"), (2.25, "2.250"), (-12.0, "-12.000"),
])
def test_fixed_three_decimals(value: float, text: str) -> None:
    assert fixed(value) == text


def test_fixed_other_digits() -> None:
    assert fixed(-1e-9, 1) == "0.0"
    assert fixed(-0.06, 1) == "-0.1"
    assert fixed(-3e-5, 0) == "0"
