"""above / below: image-plane relations on the top-down picture (itl_sims.relations), wherever relations are listed."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from itl_sims.relations import RELATIONS, geometry, holds

from itl.interaction.move_tasks import extreme_landmark
from itl.interaction.world import World, relations_from_boxes
from itl.logic.model import MOVE_RELATIONS, SPATIAL_RELATIONS, Model, model_from_scene

boxes = st.tuples(st.integers(0, 300), st.integers(0, 300), st.integers(1, 80), st.integers(1, 80)).map(
    lambda b: (b[0], b[1], b[0] + b[2], b[1] + b[3]))


@given(boxes, boxes)
def test_above_and_below_are_the_strict_vertical_image_inequalities(a, b):
    # image y points down: above = wholly higher in the picture, below = wholly lower (strict, as left/right)
    assert holds("above", a, b) == (a[3] < b[1])
    assert holds("below", a, b) == (a[1] > b[3])
    # on the top-down view the picture's top is away from the viewer: the extensions of behind / front
    assert holds("above", a, b) == holds("behind", a, b) and holds("below", a, b) == holds("front", a, b)
    assert holds("above", a, b) == holds("below", b, a)
    assert not (holds("above", a, b) and holds("below", a, b))


def test_relation_tables():
    assert SPATIAL_RELATIONS == ("left", "right", "front", "behind", "above", "below")
    assert MOVE_RELATIONS == ("left", "right", "front", "behind")  # what sampled move tasks draw from
    assert set(SPATIAL_RELATIONS) < set(RELATIONS)
    assert [geometry(r) for r in SPATIAL_RELATIONS] == ["left", "right", "front", "behind", "behind", "front"]


def _world():
    objs = ("o1", "o2", "o3")
    bx = {"o1": (10, 10, 70, 70), "o2": (110, 110, 170, 170), "o3": (210, 10, 270, 70)}
    model = Model(objs, {"cube": frozenset(objs)}, relations_from_boxes(objs, bx))
    return World(0, model, np.eye(3), bboxes=bx)


def test_worlds_and_scene_files_list_above_and_below():
    world = _world()
    assert world.model.binary["above"] == {("o1", "o2"), ("o3", "o2")} == world.model.binary["behind"]
    assert world.model.binary["below"] == {("o2", "o1"), ("o2", "o3")} == world.model.binary["front"]
    records = {"domain": "blocks", "seed": 0, "objects": [
        {"id": o, "labels": ["cube"], "bbox": list(b)} for o, b in world.bboxes.items()]}
    assert model_from_scene(records).binary == world.model.binary


def test_placing_above_and_below_a_landmark():
    world = _world()
    world.pick("o2")
    world.place("above", "o1")
    assert holds("above", world.bboxes["o2"], world.bboxes["o1"]) and "above(o2,o1)" in world.relation_atoms()
    world.undo()
    world.place("below", "o3")
    assert "below(o2,o3)" in world.relation_atoms()
    # the landmark bounding the region is the one behind / in front's rule picks
    lm = {"o1", "o3"}
    assert extreme_landmark("above", lm, world.bboxes) == extreme_landmark("behind", lm, world.bboxes)
    assert extreme_landmark("below", lm, world.bboxes) == extreme_landmark("front", lm, world.bboxes)
