"""A weight vector reads as the dict of its weights, and the engine loads it to the very same log weights."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from itl.reasoning import Theory
from itl.reasoning.weights import WeightVector

PROGRAM = "0.3::a. 0.6::b. 0.2::r; 0.5::g.\n0.4::c.\nx :- a.\nx :- c.\nevidence(x).\n"
NAMES = ("c", "r", "a", "g", "b")


def hexes(values) -> list[str]:
    return [float(v).hex() for v in values]


def test_a_vector_reads_as_its_dict() -> None:
    w = WeightVector(NAMES, [0.5, 0.25, 1, 0.0, 0.125])
    assert dict(w) == {"c": 0.5, "r": 0.25, "a": 1.0, "g": 0.0, "b": 0.125} and list(w) == list(NAMES)  # exact: the weights the test set, read back
    assert len(w) == 5 and w["a"] == 1.0 and "g" in w and "z" not in w and w.get("z") is None  # exact: the weight 1 given, stored as a float
    with pytest.raises(KeyError):
        w["z"]
    assert dict(pickle.loads(pickle.dumps(w))) == dict(w)
    v = WeightVector.from_array(NAMES, np.array([[0.5, 0.25, 1.0, 0.0, 0.125]]))  # any shape, in C order
    assert v == w and v.values == w.values


@pytest.mark.parametrize(("make", "message"), [
    (lambda: WeightVector(("a", "b"), [0.5, 1.5]), "weight of b must be a probability, got 1.5"),
    (lambda: WeightVector(("a",), [math.nan]), "weight of a must be a probability, got nan"),
    (lambda: WeightVector(("a", "b"), [0.5]), "2 names for 1 weights"),
    (lambda: WeightVector(("a", "a"), [0.5, 0.5]), "must be distinct"),
    (lambda: WeightVector.from_array(("a", "b", "c"), np.array([0.1, -0.0, -1e-300])), "weight of c must be"),
    (lambda: WeightVector.from_array(("a", "b"), np.array([0.1, np.nan])), "weight of b must be a probability"),
    (lambda: WeightVector.from_array(("a",), np.array([0.1, 0.2])), "1 names for 2 weights"),
])
def test_bad_weights_are_refused_naming_the_atom(make, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        make()


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=5, max_size=5), st.booleans())
def test_the_engine_loads_a_vector_as_the_dict_of_its_weights(values: list[float], unknown: bool) -> None:
    """Log weights and marginals, bit for bit; a name that is no atom of the program is skipped either way."""
    names = NAMES + ("not_an_atom",) if unknown else NAMES
    values = values + [0.5] if unknown else values
    values[1], values[3] = values[1] / 2, values[3] / 2  # the AD's members sum to at most 1
    values[2] = max(values[2], 0.01)  # a > 0: the evidence x (a or c) keeps a model
    th = Theory.from_problog(PROGRAM)
    vector, plain = WeightVector(names, values), dict(zip(names, values, strict=True))
    want = th._comp.log_weights(plain)
    for _ in range(2):  # the variables of a names tuple are looked up once, then reused
        got = th._comp.log_weights(vector)
        assert hexes(got[0]) == hexes(want[0]) and hexes(got[1]) == hexes(want[1])
    known = {k: v for k, v in plain.items() if k != "not_an_atom"}
    m_plain = Theory.from_problog(PROGRAM).marginals(weights=known)
    m_vector = Theory.from_problog(PROGRAM).marginals(weights=WeightVector(NAMES, values[:5]))
    assert list(m_vector) == list(m_plain) and hexes(m_vector.values()) == hexes(m_plain.values())
