"""An object's image patch as every featurizer takes it, and the error a featurizer raises."""

from __future__ import annotations

import numpy as np

from itl.errors import ItlError


class FeaturizerError(ItlError, ValueError):
    """A featurizer that cannot be built (unknown name, missing weights or package) or a bad patch."""


def as_rgb_uint8(p: np.ndarray) -> np.ndarray:
    """An H x W x 3 (or 4) patch as contiguous uint8 RGB; floats in [0, 1] or [0, 255] are scaled."""
    p = np.asarray(p)
    if p.ndim != 3 or p.shape[2] not in (3, 4) or p.shape[0] < 3 or p.shape[1] < 3:
        raise FeaturizerError(f"a patch must be an H x W x 3 image of at least 3x3 pixels, got shape {p.shape}")
    p = p[..., :3]
    if p.dtype != np.uint8:
        p = np.clip(p * 255.0 if p.max() <= 1.0 else p, 0, 255).astype(np.uint8)
    return np.ascontiguousarray(p)
