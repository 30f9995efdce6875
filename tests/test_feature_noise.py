"""The perception-difficulty knob: seeded Gaussian feature noise and the separability table it moves."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from itl.experiments.protocols.resolution import ResolutionConfig, make_stream
from itl.experiments.thesis.separability import Blocks, nearest_prototype_accuracy, separability
from itl.grounding.featurizers import NOISE_STREAM, FeaturizerError, NoisyFeaturizer, feature_noise


def test_noise_is_the_documented_draw_per_key_whatever_the_order() -> None:
    rng = np.random.default_rng(0)
    x = rng.random((5, 4)) + 0.1
    keys = [(0, 7, i) for i in range(5)]
    got = feature_noise(x, 0.3, keys)
    for i, k in enumerate(keys):
        u = x[i] / np.linalg.norm(x[i]) + 0.3 * np.random.default_rng([NOISE_STREAM, *k]).standard_normal(4)
        np.testing.assert_allclose(got[i], u / np.linalg.norm(u), rtol=0, atol=1e-15)
    perm = [3, 1, 4, 0, 2]
    np.testing.assert_array_equal(feature_noise(x[perm], 0.3, [keys[i] for i in perm]), got[perm])
    np.testing.assert_allclose(feature_noise(x, 0.0, keys), x / np.linalg.norm(x, axis=1, keepdims=True), atol=0)
    with pytest.raises(FeaturizerError):
        feature_noise(x, -1.0, keys)
    with pytest.raises(FeaturizerError):
        feature_noise(x, 0.1, keys[:2])


class _Constant:
    dim = 3

    def __call__(self, patches):
        return np.tile(np.array([1.0, 2.0, 2.0], np.float32), (len(patches), 1))


def test_noisy_featurizer_keys_patches_by_content_or_by_key() -> None:
    f = NoisyFeaturizer(_Constant(), 0.2)
    a, b = np.zeros((4, 4, 3), np.uint8), np.full((4, 4, 3), 9, np.uint8)
    xa_b, xb_a = f([a, b]), f([b, a])
    np.testing.assert_array_equal(xa_b[::-1], xb_a)  # order-independent
    assert not np.array_equal(xa_b[0], xa_b[1])  # same features, different patches: different noise
    np.testing.assert_array_equal(f([a, b], keys=[(5, 0), (5, 1)]), f([b, a], keys=[(5, 0), (5, 1)]))
    assert f.dim == 3 and xa_b.dtype == np.float32


def test_synthetic_stream_with_noise_is_reproducible_and_noisier() -> None:
    clean = ResolutionConfig(runs=1, tasks=4, objects=(4, 5), scenes="synthetic", seed=3)
    noisy = ResolutionConfig(**{**clean.to_dict(), "objects": (4, 5), "agents": ("sem", "base"),
                                "feature_noise": 0.2})
    s1, s2, s0 = make_stream(noisy, 0), make_stream(noisy, 0), make_stream(clean, 0)
    for k in s1.worlds:
        np.testing.assert_array_equal(s1.worlds[k].embeddings, s2.worlds[k].embeddings)
        x0 = s0.worlds[k].embeddings
        assert not np.allclose(s1.worlds[k].embeddings, x0 / np.linalg.norm(x0, axis=1, keepdims=True))
    assert [t.text for t in s1.tasks] == [t.text for t in s0.tasks]  # noise never changes the task stream


def test_separability_on_known_geometry() -> None:
    """Two classes along orthogonal axes: perfectly separable without noise; accuracies checked by hand."""
    x = np.array([[1.0, 0.0]] * 8 + [[0.0, 1.0]] * 8) + 0.01
    labels = ["a"] * 8 + ["b"] * 8
    assert nearest_prototype_accuracy(x, labels, k=5) == {"a": 1.0, "b": 1.0}  # exact: accuracies are ratios of counts
    blocks = Blocks(x, {"colour": labels}, [(0, 0, i) for i in range(16)])
    table = separability(blocks, [0.0, 5.0], k=5, draws=3)
    assert list(table.columns) == ["feature_noise", "group", "concept", "accuracy", "blocks"]
    clean = table[table["feature_noise"] == 0.0].set_index("concept")["accuracy"]  # exact: rows of a configured noise level
    assert clean.to_dict() == {"a": 1.0, "b": 1.0, "mean": 1.0}  # exact: accuracies are ratios of counts
    noisy = table[(table["feature_noise"] == 5.0) & (table["concept"] == "mean")]["accuracy"].iloc[0]  # exact: rows of a configured noise level
    # the noisy mean is the mean over draws of the per-class accuracies on the noised embeddings
    xn = feature_noise(x, 5.0, blocks.keys)
    accs = [nearest_prototype_accuracy(xn, labels, 5, s) for s in range(3)]
    assert noisy == pytest.approx(np.mean([np.mean([a["a"] for a in accs]), np.mean([a["b"] for a in accs])]))
    assert isinstance(table, pd.DataFrame)


def test_simulated_worlds_get_the_noise_of_their_scene_seed_and_object_index() -> None:
    import itl_sims  # noqa: F401  (sets MUJOCO_GL before mujoco is imported)

    from itl.interaction.scenes import simulated_world_factory

    clean = simulated_world_factory()(0, 123, 4)
    noisy = simulated_world_factory(feature_noise=0.1)(0, 123, 4)
    expected = feature_noise(clean.embeddings, 0.1, [(0, 123, i) for i in range(4)])
    np.testing.assert_allclose(noisy.embeddings, expected, rtol=0, atol=1e-6)  # float32 featurizer output
