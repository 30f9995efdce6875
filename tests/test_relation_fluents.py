"""Relations are fluents: a message keeps the meaning it had when it was said, whatever moves follow."""

import numpy as np
import pytest

from itl.analysis.reference import xi_sem
from itl.belief import Belief
from itl.interaction.world import World, relations_from_boxes
from itl.language.parser import parse_refexpr
from itl.logic.enumeration import marginals_by_enumeration, models
from itl.logic.model import Model
from itl.logic.propositional import condition

OBJECTS = ("o1", "o2", "o3")
UNARY = [f"{p}({o})" for o in OBJECTS for p in ("cube", "sphere")]


def _world():
    boxes = {"o1": (10, 10, 70, 70), "o2": (110, 10, 170, 70), "o3": (210, 10, 270, 70)}
    model = Model(OBJECTS, {"cube": frozenset({"o1"}), "sphere": frozenset({"o2"})},
                  relations_from_boxes(OBJECTS, boxes))
    return World(0, model, np.eye(3) + 0.1, bboxes=boxes)


def _grounded(formula, relations):
    rel = set(relations)
    return condition(formula, lambda a: (a.key in rel) if len(a.args) == 2 else None)


def test_move_changes_relations_but_not_what_delta_means():
    world = _world()
    ref = parse_refexpr("the one cube to the left of the one sphere")
    said = xi_sem(ref, ["o1"], OBJECTS)
    before = world.relation_atoms()
    b = Belief(OBJECTS, world.embeddings, relations=before)
    b.update(said, source="the one cube to the left of the one sphere")
    models_then = set(models(_grounded(said, before), UNARY))
    assert set(models(b.delta_formula(), UNARY)) == models_then

    world.move("o1", "right", "o3")  # o1 is now right of everything: the relations change
    after = world.relation_atoms()
    assert "left(o1,o2)" in before and "left(o1,o2)" not in after and "right(o1,o3)" in after
    # re-reading the raw formula against the new relations would change its meaning: the test has teeth
    assert set(models(_grounded(said, after), UNARY)) != models_then

    b.set_relations(after)
    assert b.relations == frozenset(after)
    assert set(models(b.delta_formula(), UNARY)) == models_then
    # and the engine's marginals are still those of the formula as said (brute force)
    marg = b.marginals("base")
    truth = marginals_by_enumeration(_grounded(said, before), b.atoms(), b.base_weights)
    assert marg == pytest.approx(truth, abs=1e-12)
    # a message said after the move is read against the new relations
    b.update(xi_sem(parse_refexpr("the one cube to the right of the one sphere"), ["o1"], OBJECTS))
    assert b.delta[-1][0] == _grounded(xi_sem(parse_refexpr("the one cube to the right of the one sphere"),
                                              ["o1"], OBJECTS), after)


def test_world_undo_restores_relations():
    world = _world()
    before = world.relation_atoms()
    world.pick("o1")
    assert world.holding == "o1" and world.relation_atoms() == before
    world.place("behind", "o2")
    assert "behind(o1,o2)" in world.relation_atoms()
    world.undo()
    assert world.holding == "o1"
    world.undo()
    assert world.holding is None and world.relation_atoms() == before and world.moves == 0
