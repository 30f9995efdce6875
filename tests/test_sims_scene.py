"""Blocks and fruit scenes: determinism, ground truth agrees with pixels, boxes disjoint, concept coverage."""

from __future__ import annotations

import colorsys
import json

import itl_sims  # noqa: F401  (sets MUJOCO_GL before mujoco is imported)
import numpy as np
import pytest
from itl_sims.blocks import sample_blocks_scene
from itl_sims.concepts import BLOCK_CONCEPTS, COLOUR_RANGES, COLOURS, SHAPES, TEXTURES, VARIETIES
from itl_sims.env import TabletopEnv
from itl_sims.errors import SceneError
from itl_sims.fruit import sample_fruit_scene
from itl_sims.scene import boxes_overlap


@pytest.fixture(scope="module")
def env() -> TabletopEnv:
    return TabletopEnv("blocks")


def _json(obs: dict) -> str:
    return json.dumps(obs["objects"], sort_keys=True)


def test_same_seed_same_scene(env):
    a, _ = env.reset(seed=11)
    b, _ = env.reset(seed=11)
    c, _ = env.reset(seed=12)
    assert _json(a) == _json(b)
    assert np.array_equal(a["image"], b["image"])
    assert _json(a) != _json(c)


def test_records_have_one_label_per_group(env):
    obs, _ = env.reset(seed=3, options={"n_objects": 10})
    assert len(obs["objects"]) == 10
    for rec in obs["objects"]:
        colour, shape, texture = rec["labels"]
        assert colour in COLOURS and shape in SHAPES and texture in TEXTURES
        assert set(rec) >= {"id", "labels", "bbox", "pose"}


def _colour_name(rgb: np.ndarray) -> str:
    h, s, v = colorsys.rgb_to_hsv(*(rgb / 255.0))
    if s < 0.2:
        return "grey"
    hue = h * 360

    def dist(name: str) -> float:
        lo, hi = COLOUR_RANGES[name].hue
        c = (lo + hi) / 2
        d = abs(hue - c) % 360
        return min(d, 360 - d)

    return min((c for c in COLOURS if c != "grey"), key=dist)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_labels_agree_with_pixels_and_boxes_disjoint(env, seed):
    obs, _ = env.reset(seed=seed, options={"n_objects": 10})
    img = obs["image"]
    seg = env.renderer.segmentation(env.data, "top")
    boxes = [r["bbox"] for r in obs["objects"]]
    for i, rec in enumerate(obs["objects"]):
        x0, y0, x1, y1 = rec["bbox"]
        # the centre of the box is always on the object (also for rotated rectangles)
        cx, cy, wx, wy = (x0 + x1) // 2, (y0 + y1) // 2, max(2, (x1 - x0) // 6), max(2, (y1 - y0) // 6)
        median = np.median(img[cy - wy : cy + wy, cx - wx : cx + wx].reshape(-1, 3), 0)
        assert _colour_name(median) == rec["labels"][0], (rec, median)
        # analytic box agrees with the rendered segmentation to within 2 px
        ys, xs = np.nonzero(seg == env.built.body_id[rec["id"]])
        assert len(xs) > 100
        assert abs(xs.min() - x0) <= 2 and abs(xs.max() + 1 - x1) <= 2 and abs(ys.min() - y0) <= 2 and abs(ys.max() + 1 - y1) <= 2
        for j in range(i):
            assert not boxes_overlap(rec["bbox"], boxes[j]), (rec["id"], obs["objects"][j]["id"])
    # nothing of the arm is visible in the top view
    arm = [b for b in range(env.built.model.nbody) if env.built.model.body(b).name.startswith("panda0_")]
    assert not np.isin(seg, arm).any()


def test_every_concept_appears_with_variation():
    seen: dict[str, list] = {c: [] for c in BLOCK_CONCEPTS}
    for seed in range(25):
        for o in sample_blocks_scene(seed, 8).objects:
            colour, shape, texture = o.labels
            seen[colour].append(o.rgba[:3])
            seen[shape].append(tuple(sorted(o.size[:2])) + (round(o.pose.yaw, 3),))
            seen[texture].append((o.params["density"], o.params["element"]))
    for concept, values in seen.items():
        assert len(values) >= 5, concept
        assert len(set(values)) == len(values), f"{concept}: identical instances"
        spread = np.ptp(np.asarray(values, float), axis=0).max()
        assert spread > 0.01, f"{concept}: no visible variation"


def test_fruit_scene_has_basket_varieties_and_detector_scores():
    env = TabletopEnv("fruit")
    obs, _ = env.reset(seed=5, options={"varieties": list(VARIETIES) + ["granny_smith"]})
    kinds = [r["kind"] for r in obs["objects"]]
    assert kinds.count("basket") == 1 and kinds.count("apple") == 6
    for rec in obs["objects"]:
        if rec["kind"] == "apple":
            assert len(rec["labels"]) == 1 and rec["labels"][0] in VARIETIES
            assert 0.4 <= rec["scores"]["granny_smith"] <= 0.7
    # the simulated detector prefers true granny smiths on average
    scores = {v: [] for v in VARIETIES}
    for seed in range(20):
        for o in sample_fruit_scene(seed, 8).objects:
            if o.kind == "apple":
                scores[o.labels[0]].append(o.scores["granny_smith"])
    assert np.mean(scores["granny_smith"]) > max(np.mean(scores[v]) for v in VARIETIES if v != "granny_smith")
    boxes = [r["bbox"] for r in obs["objects"]]
    assert not any(boxes_overlap(a, b) for i, a in enumerate(boxes) for b in boxes[:i])


def test_bad_requests_raise_scene_errors():
    with pytest.raises(SceneError, match=r"\[4, 32\], got 33"):
        sample_blocks_scene(0, 33)
    with pytest.raises(SceneError):
        sample_blocks_scene(0, 3)
    with pytest.raises(SceneError):
        TabletopEnv("kitchen")
    with pytest.raises(SceneError):
        TabletopEnv("blocks").records()


@pytest.mark.parametrize("n", [17, 24, 32])
def test_crowded_scenes_fit_the_larger_table_without_overlap_and_inside_the_picture(n):
    from itl_sims.scene import IMAGE_SIZE, LARGE_WORKSPACE, pixel_bbox

    for seed in range(4):
        objs = sample_blocks_scene(seed, n).objects
        assert len(objs) == n
        boxes = [pixel_bbox(o) for o in objs]
        assert not any(boxes_overlap(a, b) for i, a in enumerate(boxes) for b in boxes[:i])
        assert all(0 <= x0 and 0 <= y0 and x1 <= IMAGE_SIZE[1] and y1 <= IMAGE_SIZE[0] for x0, y0, x1, y1 in boxes)
        x0, x1, y0, y1 = LARGE_WORKSPACE
        assert all(x0 <= f[0] and f[2] <= x1 and y0 <= f[1] and f[3] <= y1 for f in (o.footprint() for o in objs))


def test_scenes_up_to_16_blocks_keep_the_table_they_always_had():
    """Only crowded scenes use the larger stretch: a 16-block scene lies inside the usual workspace."""
    from itl_sims.scene import LARGE_WORKSPACE, WORKSPACE, workspace_for

    assert workspace_for(16) == WORKSPACE and workspace_for(17) == LARGE_WORKSPACE
    x0, x1, y0, y1 = WORKSPACE
    for seed in range(4):
        feet = [o.footprint() for o in sample_blocks_scene(seed, 16).objects]
        assert all(x0 <= f[0] and f[2] <= x1 and y0 <= f[1] and f[3] <= y1 for f in feet)
