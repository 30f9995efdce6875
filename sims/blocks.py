"""The blocks domain: sample a scene description of blocks from a seed (4-10 drawn at random; an explicit
count up to 32, above 16 on a larger stretch of the table: ``itl_sims.scene.workspace_for``).

Each block gets exactly one colour, one shape and one texture label; the appearance varies within a label
(shade from the colour's HSV range, size and yaw per shape, density and element size per texture).
"""

from __future__ import annotations

import numpy as np
from itl_sims.concepts import COLOUR_RANGES, COLOURS, SHAPES, TEXTURES
from itl_sims.errors import PlacementError
from itl_sims.relations import sample_placement
from itl_sims.scene import CROWDED, ObjectSpec, Pose, SceneSpec, rng_for, workspace_for
from itl_sims.textures import sample_colour

MIN_OBJECTS, MAX_OBJECTS = 4, 10  # the range a scene's size is drawn from when none is given
LARGEST_SCENE = 32  # the most blocks an explicit n_objects may ask for (all placed without overlap on the table)


def check_count(n: int, lo: int = MIN_OBJECTS, hi: int = MAX_OBJECTS) -> int:
    from itl_sims.errors import SceneError

    if not isinstance(n, int | np.integer) or not lo <= n <= hi:
        raise SceneError(f"number of objects must be an integer in [{lo}, {hi}], got {n!r}")
    return int(n)


def _block_size(rng: np.random.Generator, shape: str) -> tuple[tuple[float, float, float], str]:
    hz = float(rng.uniform(0.018, 0.024))
    if shape == "cube":
        h = float(rng.uniform(0.019, 0.026))
        return (h, h, h), "box"
    if shape == "cylinder":
        r = float(rng.uniform(0.019, 0.027))
        return (r, r, hz), "cylinder"
    if shape == "rectangle":  # a long box: 1.8-2.6 times as long as wide, seen from above
        w = float(rng.uniform(0.017, 0.022))
        return (float(w * rng.uniform(1.8, 2.6)), w, hz), "box"
    raise ValueError(shape)


def sample_block(rng: np.random.Generator, obj_id: str, colour: str | None = None, shape: str | None = None,
                 texture: str | None = None) -> ObjectSpec:
    """A block with the given (or random) labels and random appearance, at a placeholder pose."""
    colour = colour or str(rng.choice(COLOURS))
    shape = shape or str(rng.choice(SHAPES))
    texture = texture or str(rng.choice(TEXTURES))
    size, geom = _block_size(rng, shape)
    rgb = sample_colour(rng, COLOUR_RANGES[colour])
    params = {"texture": texture, "density": round(float(rng.uniform(0.0, 1.0)), 4),
              "element": round(float(rng.uniform(0.0032, 0.0048)), 5), "seed": int(rng.integers(2**31))}
    return ObjectSpec(id=obj_id, kind="block", labels=(colour, shape, texture), geom=geom,
                      size=tuple(round(s, 5) for s in size), rgba=(*(round(c, 4) for c in rgb), 1.0),
                      params=params, pose=Pose(0.0, 0.0, size[2]))


def sample_blocks_scene(seed: int, n_objects: int | None = None,
                        labels: list[tuple[str | None, str | None, str | None]] | None = None) -> SceneSpec:
    """A seeded scene; ``labels`` optionally fixes (colour, shape, texture) per block (None = random)."""
    rng = rng_for(seed, 1)
    if labels is not None:
        n_objects = len(labels)
    n = int(rng.integers(MIN_OBJECTS, MAX_OBJECTS + 1)) if n_objects is None else check_count(n_objects, hi=LARGEST_SCENE)
    labels = labels or [(None, None, None)] * n
    workspace = workspace_for(n)
    for attempt in range(20 if n <= CROWDED else 200):  # a crowded table needs more fresh starts
        placed: list[ObjectSpec] = []
        try:
            for i, (c, s, t) in enumerate(labels):
                obj = sample_block(rng, f"o{i + 1}", c, s, t)
                pose = sample_placement(rng, obj, placed, yaw=None if obj.geom == "box" else float(rng.uniform(-np.pi, np.pi)),
                                        tries=400, workspace=workspace)
                placed.append(obj.with_pose(pose))
        except PlacementError:
            rng = rng_for(seed, 1, attempt + 1)
            continue
        return SceneSpec(domain="blocks", seed=int(seed), objects=tuple(placed))
    raise PlacementError(f"could not place {n} blocks without overlap (seed {seed})")
