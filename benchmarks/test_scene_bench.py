"""pytest-benchmark: one blocks scene (sample, build, top-down render, featurize) — run with
``pytest benchmarks --benchmark-enable``; the target is ≤ 1 s per scene on 2 cores."""

import os

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")


@pytest.fixture(scope="module")
def env_and_featurizer():
    from itl_sims.env import TabletopEnv

    from itl.grounding.featurizers import get_featurizer

    env = TabletopEnv("blocks")
    yield env, get_featurizer("default")
    env.close()


def test_scene_render_featurize(benchmark, env_and_featurizer):
    from itl_sims.perception import object_patches

    env, feat = env_and_featurizer
    seeds = iter(range(10**6))

    def one():
        obs, _ = env.reset(seed=next(seeds), options={"n_objects": 8})
        return feat(object_patches(obs["image"], obs["objects"]))

    x = benchmark(one)
    assert x.shape == (8, feat.dim)
