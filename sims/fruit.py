"""The fruit domain: apples of five varieties and a basket.

Granny smith and bramley are both green (bramley paler, yellower and larger, with a faint blush), golden
delicious is yellow, red delicious dark red and streaked, russet brown and rough.

``scores["granny_smith"]`` is a **simulated** open-vocabulary detector confidence, not the output of any
model: drawn per apple in [0.4, 0.7], higher on average for true granny smiths and confusable with the other
green variety, it stands in for the detector the thesis used to set base weights.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from itl_sims.blocks import check_count
from itl_sims.concepts import BASKET, VARIETIES, VARIETY_RANGES
from itl_sims.errors import PlacementError
from itl_sims.relations import sample_placement
from itl_sims.scene import ObjectSpec, Pose, SceneSpec, rng_for
from itl_sims.textures import sample_colour

# (radius range, height/width ratio range) per variety
_SIZES = {
    "granny_smith": ((0.030, 0.034), (0.90, 0.98)),
    "golden_delicious": ((0.030, 0.034), (0.95, 1.02)),
    "red_delicious": ((0.031, 0.035), (0.98, 1.06)),
    "russet": ((0.028, 0.032), (0.88, 0.96)),
    "bramley": ((0.034, 0.037), (0.80, 0.88)),
}
# simulated detector: score ranges for "granny_smith" given the true variety (all inside [0.4, 0.7])
DETECTOR_RANGES = {
    "granny_smith": (0.56, 0.70),
    "bramley": (0.48, 0.64),
    "golden_delicious": (0.42, 0.55),
    "red_delicious": (0.40, 0.47),
    "russet": (0.40, 0.48),
}


def simulated_detector_score(rng: np.random.Generator, variety: str) -> float:
    """Simulated open-vocabulary detector confidence for ``granny_smith`` (see module docstring)."""
    lo, hi = DETECTOR_RANGES[variety]
    return round(float(np.clip(rng.uniform(lo, hi), 0.4, 0.7)), 4)


def sample_apple(rng: np.random.Generator, obj_id: str, variety: str | None = None) -> ObjectSpec:
    variety = variety or str(rng.choice(VARIETIES))
    if variety not in VARIETY_RANGES:
        from itl_sims.errors import SceneError

        raise SceneError(f"unknown apple variety {variety!r}; expected one of {', '.join(VARIETIES)}")
    (r0, r1), (a0, a1) = _SIZES[variety]
    r = float(rng.uniform(r0, r1))
    rz = r * float(rng.uniform(a0, a1))
    rgb = sample_colour(rng, VARIETY_RANGES[variety])
    return ObjectSpec(id=obj_id, kind="apple", labels=(variety,), geom="ellipsoid", size=(round(r, 5), round(r, 5), round(rz, 5)),
                      rgba=(*(round(c, 4) for c in rgb), 1.0), params={"seed": int(rng.integers(2**31))},
                      pose=Pose(0.0, 0.0, rz), scores={"granny_smith": simulated_detector_score(rng, variety)})


def make_basket(rng: np.random.Generator) -> ObjectSpec:
    hx, hy = float(rng.uniform(0.105, 0.12)), float(rng.uniform(0.085, 0.095))
    return ObjectSpec(id=BASKET, kind="basket", labels=(BASKET,), geom="basket", size=(round(hx, 5), round(hy, 5), 0.045),
                      rgba=(0.59, 0.41, 0.22, 1.0), params={"seed": int(rng.integers(2**31)), "wall": 0.008, "floor": 0.006},
                      pose=Pose(0.0, 0.0, 0.0))


def sample_fruit_scene(seed: int, n_objects: int | None = None, varieties: Sequence[str] | None = None) -> SceneSpec:
    """A seeded scene: the basket plus ``n_objects`` apples (4-10) on the table outside it."""
    rng = rng_for(seed, 2)
    if varieties is not None:
        n_objects = len(varieties)
    n = check_count(int(rng.integers(4, 9)) if n_objects is None else n_objects)
    kinds = list(varieties) if varieties is not None else [None] * n
    for attempt in range(20):
        try:
            basket = make_basket(rng)
            placed = [basket.with_pose(sample_placement(rng, basket, [], yaw=0.0, z=0.0, tries=100))]
            for i, v in enumerate(kinds):
                apple = sample_apple(rng, f"o{i + 1}", v)
                placed.append(apple.with_pose(sample_placement(rng, apple, placed, yaw=float(rng.uniform(-np.pi, np.pi)), tries=400)))
        except PlacementError:
            rng = rng_for(seed, 2, attempt + 1)
            continue
        return SceneSpec(domain="fruit", seed=int(seed), objects=tuple(placed))
    raise PlacementError(f"could not place {n} apples and the basket without overlap (seed {seed})")
