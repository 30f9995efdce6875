"""The worked example (docs/method.md, Update): Tables 4.1 and 4.2 and the ``itl reproduce`` command.

Expected CON values are derived by hand here, not copied from a run:
- b1 ("a red cube" → {o2}): Δ = red(o2) ∧ cube(o2); other atoms are untouched: 1/2.
- b2 ("the one red cube" → {o2}): for o ≠ o2, ¬(red(o) ∧ cube(o)); of the 4 equally weighted
  (red, cube) worlds 3 remain and red holds in 1 of them: 1/3 (cube likewise).
- b23 adds "the one blue cube" → {o4}: blue(o4) ∧ cube(o4), and ¬(blue(o) ∧ cube(o)) for o ≠ o4.
  o4: cube(o4) forces ¬red(o4): 0.  o2: red(o2) ∧ cube(o2) forces ¬blue(o2): 0.
  o1, o3: worlds over (red, blue, cube) with cube → ¬red ∧ ¬blue: 4 with cube false + 1 with cube
  true = 5; red true in 2, blue true in 2, cube true in 1: 2/5, 2/5, 1/5.
"""

from __future__ import annotations

import io
import math
from fractions import Fraction as F

import numpy as np
import pandas as pd
import pytest

from itl.cli import main
from itl.experiments.thesis import worked_example as we

HALF, THIRD = F(1, 2), F(1, 3)
EXPECTED_CON = {
    "b1": {"red": {"o1": HALF, "o2": F(1), "o3": HALF, "o4": HALF},
           "cube": {"o1": HALF, "o2": F(1), "o3": HALF, "o4": HALF}},
    "b2": {"red": {"o1": THIRD, "o2": F(1), "o3": THIRD, "o4": THIRD},
           "cube": {"o1": THIRD, "o2": F(1), "o3": THIRD, "o4": THIRD}},
    "b23": {"red": {"o1": F(2, 5), "o2": F(1), "o3": F(2, 5), "o4": F(0)},
            "blue": {"o1": F(2, 5), "o2": F(0), "o3": F(2, 5), "o4": F(1)},
            "cube": {"o1": F(1, 5), "o2": F(1), "o3": F(1, 5), "o4": F(1)}},
}


@pytest.fixture(scope="module")
def beliefs():
    return we.build_beliefs()


def test_awareness(beliefs) -> None:
    assert set(beliefs["b1"].vocabulary) == {"red", "cube"} == set(beliefs["b2"].vocabulary)
    assert set(beliefs["b23"].vocabulary) == {"red", "cube", "blue"}


@pytest.mark.parametrize("name", ["b1", "b2", "b23"])
def test_con_under_base_weights_exact(beliefs, name) -> None:
    engine = beliefs[name].marginals("base")
    exact = we.exact_marginals(beliefs[name], "base")
    for p, row in EXPECTED_CON[name].items():
        for o, value in row.items():
            assert abs(engine[f"{p}({o})"] - float(value)) <= 1e-12
            assert exact[f"{p}({o})"] == value


def test_table_4_1_csv(capsys) -> None:
    assert main(["reproduce", "table-4.1", "--format", "csv"]) == 0
    frame = pd.read_csv(io.StringIO(capsys.readouterr().out))
    # tidy: one row per belief × aware atom, numeric columns without blanks
    assert list(frame.columns) == ["belief", "atom", "con", "map"]
    assert frame["con"].dtype == np.float64 and frame["map"].dtype == np.int64
    assert frame.groupby("belief").size().to_dict() == {"b1": 8, "b2": 8, "b23": 12}
    cell = {(r.belief, r.atom): r for r in frame.itertuples()}
    for n, table in EXPECTED_CON.items():
        for p, row in table.items():
            for o, value in row.items():
                assert abs(cell[(n, f"{p}({o})")].con - float(value)) <= 1e-12
    assert not any(a.startswith("sphere") for a in frame["atom"])
    # MAP: the designated red cube and, in b23, the blue cube o4; ties resolved to false
    assert [cell[(n, "red(o2)")].map for n in ("b1", "b2", "b23")] == [1, 1, 1]
    assert [cell[(n, "cube(o4)")].map for n in ("b1", "b2", "b23")] == [0, 0, 1]
    assert cell[("b23", "blue(o4)")].map == 1 and [cell[(n, "red(o1)")].map for n in ("b1", "b2", "b23")] == [0, 0, 0]


def test_table_4_1_text(capsys) -> None:
    assert main(["reproduce", "table-4.1"]) == 0
    out = capsys.readouterr().out
    assert "Table 4.1" in out and "2/5" in out and "1/3" in out and "ties" in out


def _cos(a, b):
    return float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))


def test_table_4_2_grounding_by_hand(beliefs) -> None:
    x = {o: we.EMBEDDINGS[i] for i, o in enumerate(we.OBJECTS)}
    sig = lambda t: 1 / (1 + math.exp(-t))  # noqa: E731
    # b1: S+_red = {o2}; S-_red empty (all other labels 1/2) -> fallback o1 weighted by 1 - 1/2
    b1 = beliefs["b1"]
    zp, zn = b1.prototypes.of("red")
    np.testing.assert_allclose(zp, x["o2"], atol=1e-12)
    np.testing.assert_allclose(zn, 0.5 * x["o1"], atol=1e-12)
    for o in we.OBJECTS:
        w = sig(_cos(x[o], x["o2"]) - _cos(x[o], x["o1"]))
        assert b1.grounded_weights[f"red({o})"] == pytest.approx(w, abs=1e-12)
    # b2: H(1/3) = 0.6365 <= 0.7, so S-_red = {o1, o3, o4}, z- = mean of (2/3) x
    b2 = beliefs["b2"]
    zp, zn = b2.prototypes.of("cube")
    np.testing.assert_allclose(zn, (2 / 3) * (x["o1"] + x["o3"] + x["o4"]) / 3, atol=1e-12)
    # b23: S+_cube = {o2, o4}, S-_cube = {o1, o3} (labels 1/5, H = 0.500)
    zp, zn = beliefs["b23"].prototypes.of("cube")
    np.testing.assert_allclose(zp, (x["o2"] + x["o4"]) / 2, atol=1e-12)
    np.testing.assert_allclose(zn, 0.8 * (x["o1"] + x["o3"]) / 2, atol=1e-12)


def test_table_4_2_csv(capsys, beliefs) -> None:
    assert main(["reproduce", "table-4.2", "--format", "csv"]) == 0
    frame = pd.read_csv(io.StringIO(capsys.readouterr().out), keep_default_na=False)
    assert {"belief", "atom", "grounded", "map", "support", "z_pos_1", "z_pos_2", "z_neg_1", "z_neg_2"} <= set(frame)
    for c in ("label", "z_pos_1", "z_pos_2", "z_neg_1", "z_neg_2", "weight", "grounded"):
        assert frame[c].dtype == np.float64, c
    assert frame["map"].dtype == np.int64
    assert list(frame["belief"]) == ["b1"] * 8 + ["b2"] * 8 + ["b23"] * 12
    byatom = {(r.belief, r.atom): r for r in frame.itertuples()}
    assert byatom[("b1", "red(o2)")].grounded == 1.0  # exact: CON by Fraction enumeration: forced true
    assert byatom[("b23", "blue(o4)")].map == 1 and byatom[("b23", "red(o4)")].grounded == 0.0  # exact: CON by Fraction enumeration: forced false
    assert byatom[("b1", "red(o1)")].support == "-*" and byatom[("b2", "red(o1)")].support == "-"
    zp, zn = beliefs["b23"].prototypes.of("cube")
    r = byatom[("b23", "cube(o1)")]
    assert (r.z_pos_1, r.z_pos_2, r.z_neg_1, r.z_neg_2) == (zp[0], zp[1], zn[0], zn[1])


def test_table_4_2_text(capsys) -> None:
    assert main(["reproduce", "table-4.2"]) == 0
    out = capsys.readouterr().out
    assert "== b23 ==" in out and "fallback" in out and "S+" in out


def test_unknown_table_is_a_usage_error(capsys) -> None:
    with pytest.raises(SystemExit):
        main(["reproduce", "table-9.9"])
