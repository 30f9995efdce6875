"""The learned encoder: images-only training data, a tiny run loaded through the shipped path, the shipped
file named by its model card, the augmentations keeping the object whole, and bad weights files."""

from __future__ import annotations

import re

import itl_sims  # noqa: F401  (sets MUJOCO_GL before mujoco is imported)
import numpy as np
import pytest
import torch

from itl.grounding.encoder import canvas as canvas_mod
from itl.grounding.encoder.network import DIM, Encoder, Whitening
from itl.grounding.encoder.patches import SEED_BASE, patch_images, training_seeds
from itl.grounding.encoder.settings import TrainingSettings
from itl.grounding.encoder.training import nt_xent, train
from itl.grounding.encoder.views import random_view
from itl.grounding.encoder.weights import SHIPPED, save_weights, sha256
from itl.grounding.featurizers import FeaturizerError, get_featurizer


class BoxOnly(dict):
    """A scene record that lets the box be read and nothing else."""

    def __getitem__(self, key):
        if key != "bbox":
            raise AssertionError(f"the training loader read {key!r} of a scene record")
        return super().__getitem__(key)

    def get(self, key, default=None):
        raise AssertionError(f"the training loader read {key!r} of a scene record")


def test_training_loader_yields_images_only(monkeypatch):
    from itl_sims.env import TabletopEnv

    reset = TabletopEnv.reset

    def guarded(self, **kw):
        obs, info = reset(self, **kw)
        return {"image": obs["image"], "objects": [BoxOnly(r) for r in obs["objects"]]}, {}

    monkeypatch.setattr(TabletopEnv, "reset", guarded)
    for domain in ("blocks", "fruit"):
        items = list(patch_images(domain, 2))
        assert len(items) >= 2 * 3
        for item in items:
            assert isinstance(item, np.ndarray) and item.dtype == np.uint8
            assert item.shape == (canvas_mod.CANVAS, canvas_mod.CANVAS, 3)


def test_training_seeds_are_disjoint_from_the_experiments():
    blocks, fruit = training_seeds("blocks", 10**6), training_seeds("fruit", 10**6)
    assert blocks.start >= SEED_BASE and fruit.start >= SEED_BASE and blocks.stop <= fruit.start
    assert fruit.stop <= 2**32  # the simulator keeps 32 bits of a seed: no wrap-around onto small seeds
    with pytest.raises(ValueError, match="domain"):
        training_seeds("kitchen", 1)


def test_canvas_keeps_the_aspect_ratio_and_fills_with_the_table():
    table, obj = np.array([200, 160, 115], np.uint8), np.array([20, 40, 220], np.uint8)
    patch = np.empty((20, 60, 3), np.uint8)
    patch[:] = table
    patch[4:-4, 4:-4] = obj
    c = canvas_mod.canvas(patch, side=64)
    assert c.shape == (64, 64, 3)
    blue = (c[..., 2] > 150) & (c[..., 0] < 100)
    rows, cols = np.flatnonzero(blue.any(1)), np.flatnonzero(blue.any(0))
    assert 2.5 < (cols[-1] - cols[0] + 1) / (rows[-1] - rows[0] + 1) < 5  # 52 x 12 object pixels: not stretched to a square
    assert np.abs(c[0, 0].astype(int) - table).max() <= 1


def test_views_never_cut_the_object():
    table, obj = np.array([200, 160, 115], np.uint8), np.array([20, 40, 220], np.uint8)
    patch = np.empty((30, 70, 3), np.uint8)
    patch[:] = table
    patch[2:-2, 2:-2] = obj  # the object fills its box: the worst case
    c = canvas_mod.canvas(patch)
    rng = np.random.default_rng(0)
    for _ in range(200):
        v = random_view(c, rng)
        ring = np.concatenate([v[0], v[-1], v[:, 0], v[:, -1]])
        assert (ring[:, 2] < ring[:, 0] + 0.1).all()  # table (red > blue) everywhere on the border


def test_nt_xent_prefers_matching_views():
    z = torch.eye(4)
    assert float(nt_xent(z, z, 0.2)) < float(nt_xent(z, z.roll(1, 0), 0.2))


def test_whitening_decorrelates():
    rng = np.random.default_rng(1)
    h = torch.from_numpy(rng.standard_normal((2000, 6)) @ np.diag([10, 5, 1, 1, 1, 1.0]) @ rng.standard_normal((6, 6)))
    w = Whitening(6).fit(h, shrink=0.0)
    cov = np.cov(w(h).numpy().T)
    np.testing.assert_allclose(cov, np.eye(6), atol=1e-9)


@pytest.fixture(scope="module")
def tiny_weights(tmp_path_factory):
    """A tiny run: 3 steps on 24 rendered images, saved and loadable through the shipped path."""
    images = np.stack(list(patch_images("blocks", 4))[:24])
    settings = TrainingSettings(steps=3, batch=8, warmup=1)
    encoder, history = train(images, settings, progress=False)
    path = tmp_path_factory.mktemp("encoder") / "weights.pt"
    encoder = encoder.double()
    save_weights(path, encoder, Whitening(encoder.dim).fit(encoder(torch.from_numpy(canvas_mod.network_input(images)))), {})
    return path, images, history


def test_tiny_run_loads_through_the_featurizer(tiny_weights):
    path, _, history = tiny_weights
    assert list(history["step"]) == [1, 2, 3] and np.isfinite(history["loss"]).all()
    from itl_sims.env import TabletopEnv
    from itl_sims.perception import object_patches

    env = TabletopEnv("blocks")
    obs, _ = env.reset(seed=3)
    env.close()
    patches = object_patches(obs["image"], obs["objects"])
    for f in (get_featurizer("learned", weights=path), get_featurizer("learned", model_dir=path.parent)):
        x = f(patches)
        assert f.dim == DIM and x.shape == (len(patches), DIM) and x.dtype == np.float64 and np.isfinite(x).all()
        np.testing.assert_allclose(x, f(patches[::-1])[::-1], rtol=1e-9, atol=1e-12)  # batch order is no input
    assert get_featurizer("learned", weights=path)([]).shape == (0, DIM)


def test_training_is_deterministic_for_a_seed(tiny_weights):
    _, images, history = tiny_weights
    settings = TrainingSettings(steps=3, batch=8, warmup=1)
    a, h = train(images, settings, progress=False)
    b, _ = train(images, settings, progress=False)
    np.testing.assert_allclose(h["loss"], history["loss"], rtol=1e-12)
    for (name, x), (_, y) in zip(a.state_dict().items(), b.state_dict().items(), strict=True):
        torch.testing.assert_close(x, y, rtol=1e-12, atol=0, msg=name)


def test_shipped_weights_are_the_ones_the_model_card_names():
    card = (SHIPPED.parent / "MODEL_CARD.md").read_text()
    named = re.search(r"SHA-256 `([0-9a-f]{64})`", card)
    assert named, "the model card names no SHA-256"
    assert sha256(SHIPPED) == named.group(1)
    assert SHIPPED.stat().st_size <= 20 * 2**20
    assert get_featurizer("learned").dim == DIM


def test_bad_weights_files_get_one_line_naming_the_file(tmp_path, tiny_weights):
    missing = tmp_path / "missing.pt"
    corrupt = tmp_path / "corrupt.pt"
    corrupt.write_bytes(b"\x80not a weights file" * 10)
    truncated = tmp_path / "truncated.pt"
    truncated.write_bytes(tiny_weights[0].read_bytes()[:1000])
    other = tmp_path / "other.pt"
    encoder = Encoder((8, 8, 8, 8, 16, 8, 8, 8))
    save_weights(other, encoder, Whitening(encoder.dim), {})
    foreign = tmp_path / "foreign.pt"
    torch.save({"weights": torch.zeros(3)}, foreign)
    for path, words in [(missing, "no such"), (corrupt, "not a readable"), (truncated, "not a readable"),
                        (other, "dimension 48, expected 384"), (foreign, "not an itl encoder")]:
        with pytest.raises(FeaturizerError) as err:
            get_featurizer("learned", weights=path)
        message = str(err.value)
        assert str(path) in message and words in message and "\n" not in message
    with pytest.raises(FeaturizerError, match="takes weights"):
        get_featurizer("learned", weights=missing, model_dir=tmp_path)


def test_itl_train_encoder_writes_a_folder_the_featurizer_loads(tmp_path, capsys):
    from itl.cli import main

    out = tmp_path / "encoder"
    assert main(["train", "encoder", "--out", str(out), "--steps", "2", "--batch", "8", "--blocks-scenes", "2",
                 "--fruit-scenes", "1", "--eval-every", "0", "--no-progress", "--threads", "1"]) == 0
    assert {p.name for p in out.iterdir()} == {"weights.pt", "history.csv", "curve.png", "MODEL_CARD.md"}
    card = (out / "MODEL_CARD.md").read_text()
    assert f"SHA-256 `{sha256(out / 'weights.pt')}`" in card and "2 steps of 8 images" in card
    import pandas as pd

    history = pd.read_csv(out / "history.csv")
    assert list(history["step"]) == [1, 2]
    last = history.iloc[-1]
    assert all(0 <= last[f"sep_{g}"] <= 1 for g in ("colour", "shape", "texture", "variety"))
    assert get_featurizer("learned", model_dir=out).dim == DIM
    from itl.figure_data import plotted_data

    assert plotted_data(out / "curve.png") is not None
