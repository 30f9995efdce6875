"""A patch as the encoder sees it: centred on a square table-coloured canvas as wide as the patch's diagonal.

Why the diagonal: any rotation of the patch about its centre then stays inside the canvas, so the views of
:mod:`.views` can rotate an object without cutting it, and the object keeps its aspect ratio (a rectangle is
never stretched into a square).  The canvas is stored at ``CANVAS`` px and the network reads ``SIZE`` px."""

from __future__ import annotations

import math
from collections.abc import Sequence

import cv2
import numpy as np

CANVAS = 96  # stored canvas side (px): views are sampled from it
SIZE = 64  # the network's input side (px)


def background(patch: np.ndarray) -> np.ndarray:
    """The table's colour: the per-channel median of the patch's 2-px border (uint8 RGB)."""
    border = np.concatenate([patch[:2].reshape(-1, 3), patch[-2:].reshape(-1, 3),
                             patch[:, :2].reshape(-1, 3), patch[:, -2:].reshape(-1, 3)])
    return np.median(border, axis=0).astype(np.uint8)


def canvas(patch: np.ndarray, side: int = CANVAS) -> np.ndarray:
    """The patch (H x W x 3 uint8) centred on a square of its diagonal, filled with the table colour,
    resized to ``side`` px (area interpolation: deterministic, no ringing)."""
    h, w = patch.shape[:2]
    d = int(math.ceil(math.hypot(h, w)))
    out = np.empty((d, d, 3), np.uint8)
    out[:] = background(patch)
    y0, x0 = (d - h) // 2, (d - w) // 2
    out[y0 : y0 + h, x0 : x0 + w] = patch
    return cv2.resize(out, (side, side), interpolation=cv2.INTER_AREA)


def identity_view(c: np.ndarray, size: int = SIZE) -> np.ndarray:
    """The un-augmented view of a canvas: the whole canvas at the network's input size, float32 in [0, 1]."""
    return cv2.resize(c, (size, size), interpolation=cv2.INTER_AREA).astype(np.float32) / 255.0


def network_input(canvases: Sequence[np.ndarray]) -> np.ndarray:
    """Canvases -> their un-augmented views as the network's input batch (n, 3, SIZE, SIZE), float64."""
    views = np.stack([identity_view(c) for c in canvases]).transpose(0, 3, 1, 2)
    return np.ascontiguousarray(views, dtype=np.float64)
