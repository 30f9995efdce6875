"""The belief as ProbLog text: neural facts, resolved weights, user rules."""

from __future__ import annotations

import pytest

from itl.belief import Belief
from itl.errors import ItlError, ParseError
from itl.experiments.thesis import worked_example as we
from itl.logic.formula import Atom, Const, Not
from itl.reasoning import Theory


@pytest.fixture()
def b23() -> Belief:
    return we.build_belief("b23")


def test_program_shows_neural_facts_and_resolves_them(b23) -> None:
    text = b23.program()
    assert "nn(grounder, [o3]) :: red(o3)." in text and "evidence(delta_1)." in text
    resolved = b23.program(resolved=True)
    w = b23.grounded_weights["red(o3)"]
    assert f"{w!r}::red(o3)." in resolved and "nn(" not in resolved
    # the resolved text is exactly what is compiled: same marginals from scratch
    m = Theory.from_problog(resolved).marginals()
    for a, p in b23.marginals().items():
        assert m[a] == pytest.approx(p, abs=1e-12)
    base = Theory.from_problog(b23.program(resolved=True, kind="base")).marginals()
    assert base["red(o1)"] == pytest.approx(0.4, abs=1e-12)


def test_user_rules_take_part_in_every_query(b23, tmp_path) -> None:
    rules = tmp_path / "shapes.pl"
    rules.write_text("cuboid(X) :- cube(X).\n")
    b23.add_rules(rules)
    m = b23.marginals()
    assert m["cuboid(o1)"] == pytest.approx(m["cube(o1)"], abs=1e-12)
    assert "cuboid" in b23.map_model().unary
    assert "cuboid(X) :- cube(X)." in b23.program()
    # derived atoms can be used in later messages and survive vocabulary growth
    b23.update(Not(Atom("cuboid", (Const("o1"),))), source="o1 is no cuboid")
    assert b23.marginals()["cube(o1)"] == 0.0  # exact: Δ excludes cube(o1): the engine's 0 (its literal's log derivative is -inf)
    b23.update(Atom("sphere", (Const("o1"),)))
    assert b23.marginals()["cube(o1)"] == 0.0 and "cuboid" not in b23.vocabulary  # exact: Δ excludes cube(o1): the engine's 0


def test_constraint_rule_changes_marginals(b23) -> None:
    before = b23.marginals()
    b23.add_rules("colour_clash :- object(X), red(X), blue(X).\nevidence(colour_clash, false).\n")
    after = b23.marginals()
    assert after["red(o1)"] < before["red(o1)"]
    # exclusivity by enumeration over o1's (red, blue, cube) with the learned weights
    w = b23.grounded_weights
    r, bl, c = w["red(o1)"], w["blue(o1)"], w["cube(o1)"]
    worlds = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1) if not (x and y) and not (z and (x or y))]
    mass = lambda t: (r if t[0] else 1 - r) * (bl if t[1] else 1 - bl) * (c if t[2] else 1 - c)  # noqa: E731
    assert after["red(o1)"] == pytest.approx(sum(mass(t) for t in worlds if t[0]) / sum(map(mass, worlds)), abs=1e-12)


def test_bad_rules_fail_clearly(b23) -> None:
    with pytest.raises(ParseError):
        b23.add_rules("cuboid(X) :- cube(X)")
    with pytest.raises(ItlError, match="red"):
        b23.add_rules("red(X) :- blue(X).")
