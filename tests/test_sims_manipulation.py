"""Pick and place: relation-based placement, undo, and an executed Panda pick-and-place."""

from __future__ import annotations

import math

import itl_sims  # noqa: F401  (sets MUJOCO_GL before mujoco is imported)
import numpy as np
import pytest
from itl_sims.env import TabletopEnv, upright
from itl_sims.errors import SceneError
from itl_sims.relations import holds


def _box(env: TabletopEnv, obj_id: str) -> list[int]:
    return next(r["bbox"] for r in env.records() if r["id"] == obj_id)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_relation_placement_satisfies_relation(seed):
    env = TabletopEnv("blocks", n_objects=6)
    env.reset(seed=seed)
    ids = [r["id"] for r in env.records()]
    done = 0
    for rel in ("left", "right", "front", "behind", "above", "below"):
        obj, lm = ids[done % 6], ids[(done + 3) % 6]
        try:
            env.move(obj, rel, lm)
        except SceneError:  # the landmark is at the workspace's edge: region empty
            continue
        assert holds(rel, _box(env, obj), _box(env, lm)), (rel, obj, lm)
        boxes = [r["bbox"] for r in env.records()]
        assert all(not (a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]) for i, a in enumerate(boxes) for b in boxes[:i])
        done += 1
    assert done >= 2


def test_kinematic_moves_are_deterministic_and_undoable():
    def run() -> tuple[list, list]:
        env = TabletopEnv("blocks", n_objects=5)
        env.reset(seed=7)
        before = env.records()
        env.move("o1", "left", "o2")
        after = env.records()
        env.undo()
        assert env.records() == before
        return after, before

    assert run() == run()


def test_pick_place_steps_and_errors():
    env = TabletopEnv("blocks", n_objects=5)
    env.reset(seed=2)
    with pytest.raises(SceneError):
        env.place()
    obs, reward, term, trunc, _ = env.step({"op": "pick", "object": "o3"})
    assert "o3" not in [r["id"] for r in obs["objects"]] and reward == 0.0 and not term and not trunc  # exact: a reward of 0
    with pytest.raises(SceneError):
        env.pick("o1")
    obs, *_ = env.step({"op": "place", "relation": "behind", "landmark": "o1"})
    assert holds("behind", _box(env, "o3"), _box(env, "o1"))
    with pytest.raises(SceneError):
        env.move("o9", "left", "o1")
    with pytest.raises(SceneError):
        env.move("o1", "near", "o2")  # not a relation of the simulator


def test_fruit_into_basket():
    env = TabletopEnv("fruit", n_objects=6)
    env.reset(seed=4)
    for oid in ("o1", "o2", "o3"):
        env.move(oid, "inside", "basket")
        assert holds("inside", _box(env, oid), _box(env, "basket"))
    with pytest.raises(SceneError):
        env.move("o4", "inside", "o5")


def test_executed_pick_and_place_reaches_target_upright():
    env = TabletopEnv("blocks", n_objects=5, mode="executed")
    env.reset(seed=1)
    before = env.scene.get("o1").pose
    res = env.move("o1", "right", "o2")
    a = env.built.qpos_adr["o1"]
    err = math.hypot(res.final.x - res.target.x, res.final.y - res.target.y)
    assert err < 0.01, err
    assert abs(res.final.z - res.target.z) < 0.005
    assert upright(env.data.qpos[a + 3 : a + 7])
    assert holds("right", _box(env, "o1"), _box(env, "o2"))
    # the arm went back to its parking pose, so the top view shows no arm
    seg = env.renderer.segmentation(env.data, "top")
    arm = [b for b in range(env.built.model.nbody) if env.built.model.body(b).name.startswith("panda0_")]
    assert not np.isin(seg, arm).any()
    # undo carries it back
    env.undo()
    back = env.scene.get("o1").pose
    assert math.hypot(back.x - before.x, back.y - before.y) < 0.01
