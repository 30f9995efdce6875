"""One training run from nothing to a folder: render the images, train, check separability on the held-out
scenes along the way, write the weights, the history, the curve and the model card."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import torch

from itl.grounding.encoder.network import WHITENING_IMAGES, Encoder, Whitening


def whitening_sample(images: np.ndarray) -> np.ndarray:
    """The training images the whitening is fitted on: an even sample of at most WHITENING_IMAGES."""
    return images[:: max(1, -(-len(images) // WHITENING_IMAGES))]


def fit_whitening(encoder: Encoder, images: np.ndarray, dtype: torch.dtype | None = None) -> Whitening:
    """The whitening of ``encoder``'s embeddings of the (un-augmented) training images."""
    from itl.grounding.encoder.canvas import network_input

    dtype = dtype or next(encoder.parameters()).dtype
    parts = []
    with torch.no_grad():
        for i in range(0, len(images), 512):
            parts.append(encoder(torch.from_numpy(network_input(images[i : i + 512])).to(dtype)))
    return Whitening(encoder.dim).fit(torch.cat(parts))


def separability_check(images: np.ndarray) -> Callable[[Encoder, int], dict[str, float]]:
    """A callback for :func:`itl.grounding.encoder.training.train`: per concept group, the mean nearest-
    prototype accuracy (5 examples, 10 draws) of the whitened encoder on the separability scenes (blocks
    100-139, fruit 100-179; never training data), as ``sep_<group>`` columns; the whitening is fitted on
    :func:`whitening_sample` of the training images, as for the shipped weights."""
    from itl.experiments.thesis import separability as sep
    from itl.grounding.encoder.featurizer import encoder_input

    rendered = [sep.block_patches(), sep.fruit_patches()]
    inputs = [torch.from_numpy(encoder_input(p.images)).float() for p in rendered]
    sample = whitening_sample(images)

    def evaluate(encoder: Encoder, step: int) -> dict[str, float]:
        out: dict[str, float] = {}
        whitening = fit_whitening(encoder, sample)
        for patches, x in zip(rendered, inputs, strict=True):
            emb = whitening(encoder(x)).numpy()
            table = sep.separability(sep.Blocks(emb, patches.labels, patches.keys), draws=10)
            means = table[table["concept"] == "mean"]
            out.update({f"sep_{g}": float(a) for g, a in zip(means["group"], means["accuracy"], strict=True)})
        return out

    return evaluate


def train_encoder(out: Path, *, steps: int, batch: int, blocks_scenes: int, fruit_scenes: int, seed: int,
                  threads: int, eval_every: int, progress: bool = True) -> Path:
    """Render, train, whiten and write ``out``/weights.pt, history.csv, curve.png and MODEL_CARD.md."""
    from itl.experiments.report.io import atomic_write_csv, atomic_write_text
    from itl.grounding.encoder.card import curve_plot, model_card
    from itl.grounding.encoder.patches import training_images
    from itl.grounding.encoder.settings import TrainingSettings
    from itl.grounding.encoder.training import train
    from itl.grounding.encoder.weights import save_weights, sha256

    torch.set_num_threads(threads)
    settings = TrainingSettings(steps=steps, batch=batch, seed=seed)
    start = time.perf_counter()
    images = training_images(blocks_scenes, fruit_scenes, progress=progress)
    rendered = time.perf_counter() - start
    encoder, history = train(images, settings, progress=progress, evaluate=separability_check(images),
                             every=eval_every)
    encoder = encoder.double()
    whitening = fit_whitening(encoder, whitening_sample(images))
    out.mkdir(parents=True, exist_ok=True)
    meta = {"settings": settings.__dict__, "blocks_scenes": blocks_scenes, "fruit_scenes": fruit_scenes,
            "images": int(len(images)), "threads": threads, "torch": str(torch.__version__),
            "render_seconds": rendered, "train_seconds": float(history["seconds"].iloc[-1])}
    tmp = out / "weights.pt.tmp"
    save_weights(tmp, encoder, whitening, meta)
    tmp.replace(out / "weights.pt")
    atomic_write_csv(out / "history.csv", history)
    curve_plot(history, out / "curve.png")
    atomic_write_text(out / "MODEL_CARD.md", model_card(meta, history, sha256(out / "weights.pt")))
    return out
