"""Featurizers: the offline default (shape, determinism, separability) and the DINOv2 loader (offline, tiny)."""

from __future__ import annotations

import itl_sims  # noqa: F401  (sets MUJOCO_GL before mujoco is imported)
import numpy as np
import pytest
from itl_sims.concepts import CONCEPT_GROUPS

from itl.experiments.thesis.separability import nearest_prototype_accuracy
from itl.grounding.featurizers import Featurizer, FeaturizerError, HandcraftedFeaturizer, get_featurizer


@pytest.fixture(scope="module")
def dataset() -> tuple[list[np.ndarray], list[tuple[str, ...]]]:
    from itl_sims.env import TabletopEnv
    from itl_sims.perception import object_patches

    env = TabletopEnv("blocks", n_objects=10)
    patches, labels = [], []
    for seed in range(8):
        obs, _ = env.reset(seed=seed)
        patches += object_patches(obs["image"], obs["objects"])
        labels += [tuple(r["labels"]) for r in obs["objects"]]
    return patches, labels


def test_default_featurizer_contract(dataset):
    patches, _ = dataset
    f = get_featurizer("default")
    assert isinstance(f, Featurizer) and f.dim == HandcraftedFeaturizer.dim
    x = f(patches[:6])
    assert x.shape == (6, f.dim) and x.dtype == np.float32
    assert np.allclose(np.linalg.norm(x, axis=1), 1.0, atol=1e-5) and (x >= 0).all()
    assert np.array_equal(x, f(patches[:6]))
    assert f([]).shape == (0, f.dim)


def test_default_featurizer_separates_concepts(dataset):
    patches, labels = dataset
    x = get_featurizer("default")(patches)
    for g, (group, concepts) in enumerate(CONCEPT_GROUPS.items()):
        acc = nearest_prototype_accuracy(x, [lab[g] for lab in labels])
        assert set(acc) == set(concepts)
        assert np.mean(list(acc.values())) > 0.75, (group, acc)


def test_errors():
    with pytest.raises(FeaturizerError):
        get_featurizer("clip")
    with pytest.raises(FeaturizerError):
        get_featurizer("dinov2")
    with pytest.raises(FeaturizerError):
        get_featurizer("default")([np.zeros((2, 2))])


def test_dinov2_loads_offline_from_local_dir(tmp_path, monkeypatch, dataset):
    transformers = pytest.importorskip("transformers")
    import torch

    monkeypatch.setenv("HF_HUB_OFFLINE", "1")
    torch.manual_seed(0)
    config = transformers.Dinov2Config(hidden_size=32, num_hidden_layers=2, num_attention_heads=2, intermediate_size=64,
                                       patch_size=14, image_size=56)
    transformers.Dinov2Model(config).save_pretrained(tmp_path)
    f = get_featurizer("dinov2", model_dir=tmp_path, image_size=56)
    assert f.dim == 32
    x = f(dataset[0][:3])
    assert x.shape == (3, 32) and np.isfinite(x).all()
    assert np.allclose(x, f(dataset[0][:3]), atol=1e-5)
    with pytest.raises(FeaturizerError):
        get_featurizer("dinov2", model_dir=tmp_path / "missing")
