"""Simulation benchmark: scene generation + top-down render + featurizing, and an executed pick-and-place.

The target is ≤ 1 s per scene on 2 cores with the default featurizer; the executed move is
reported, not targeted.  The first scene of a process also pays the GL context set-up and is reported
apart.
"""

from __future__ import annotations

import math
import statistics
import time


def bench_scenes(n_scenes: int = 20, n_objects: int = 8, seed: int = 0, featurizer: str = "default") -> dict:
    """Median / 90th percentile seconds per scene (sample, build, render top-down, crop, featurize)."""
    from itl_sims.env import TabletopEnv
    from itl_sims.perception import object_patches

    from itl.grounding.featurizers import get_featurizer

    feat = get_featurizer(featurizer)
    env = TabletopEnv("blocks")
    times = []
    dim = 0
    for i in range(n_scenes + 1):
        t = time.perf_counter()
        obs, _ = env.reset(seed=seed + i, options={"n_objects": n_objects})
        x = feat(object_patches(obs["image"], obs["objects"]))
        times.append(time.perf_counter() - t)
        dim = x.shape[1]
    env.close()
    steady = sorted(times[1:])
    return {"scenes": n_scenes, "objects": n_objects, "featurizer": featurizer, "dim": dim,
            "first_scene_s": times[0], "median_s": statistics.median(steady),
            "p90_s": steady[min(len(steady) - 1, math.ceil(0.9 * len(steady)) - 1)], "max_s": steady[-1]}


def bench_pick_place(seed: int = 1, moves: int = 3) -> dict:
    """Wall time and placement error of executed (Panda-driven) pick-and-place moves."""
    from itl_sims.env import TabletopEnv

    env = TabletopEnv("blocks", n_objects=5, mode="executed")
    env.reset(seed=seed)
    rows = []
    for i in range(moves):
        obj, landmark = f"o{i + 1}", f"o{i + 2}"
        t = time.perf_counter()
        res = env.move(obj, "right", landmark)
        rows.append({"move": f"{obj} right of {landmark}", "seconds": time.perf_counter() - t,
                     "error_mm": 1000 * math.hypot(res.final.x - res.target.x, res.final.y - res.target.y)})
    env.close()
    return {"moves": rows, "median_s": statistics.median(r["seconds"] for r in rows)}
