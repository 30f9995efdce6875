"""``get_featurizer("learned")``: the shipped (or a given) encoder as a featurizer.

Inference runs in float64: a float32 convolution's rounding differs between CPUs at 1e-7, which would carry
into the probabilities past the reproducibility contract's 1e-9 (docs/method.md, Reproducibility); in
float64 it stays near 1e-15.  Output rows are the two streams' pooled activations, whitened (384-d)."""

from __future__ import annotations

import functools
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import torch

from itl.grounding.encoder.canvas import canvas, network_input
from itl.grounding.encoder.network import DIM
from itl.grounding.encoder.weights import SHIPPED, load_weights
from itl.grounding.patch_image import as_rgb_uint8


def encoder_input(patches: Sequence[np.ndarray]) -> np.ndarray:
    """Patches (uint8 RGB) -> the network's un-augmented input batch (n, 3, SIZE, SIZE) float64."""
    return network_input([canvas(p) for p in patches])


@functools.lru_cache(maxsize=4)
def _loaded(path: str, mtime_ns: int, size: int) -> tuple:
    """One load per weights file (and version of it): a fruit world or a bench builds its featurizer anew."""
    return load_weights(path)


class LearnedFeaturizer:
    """The encoder of a weights file (default: the one shipped with the package)."""

    def __init__(self, weights: str | Path | None = None, batch_size: int = 64):
        self.path = Path(weights) if weights is not None else SHIPPED
        if self.path.is_dir():
            self.path = self.path / SHIPPED.name
        stat = self.path.stat() if self.path.is_file() else None
        if stat is None:  # nothing there: load_weights says so, in one line
            self.encoder, self.whitening, self.meta = load_weights(self.path)
        else:  # shared, read-only modules in eval mode
            self.encoder, self.whitening, self.meta = _loaded(str(self.path.resolve()), stat.st_mtime_ns, stat.st_size)
        self.dim = DIM
        self.batch_size = batch_size

    def __call__(self, patches: Sequence[np.ndarray]) -> np.ndarray:
        if len(patches) == 0:
            return np.zeros((0, self.dim))
        rgb = [as_rgb_uint8(p) for p in patches]
        out = []
        threads = torch.get_num_threads()
        torch.set_num_threads(1)  # a scene's few patches: worker processes give the parallelism, and the
        try:  # result then does not depend on how many threads torch would pick on this machine
            with torch.no_grad():
                for i in range(0, len(rgb), self.batch_size):
                    x = torch.from_numpy(encoder_input(rgb[i : i + self.batch_size]))
                    out.append(self.whitening(self.encoder(x)).numpy())
        finally:
            torch.set_num_threads(threads)
        return np.concatenate(out)
