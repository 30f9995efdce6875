"""The augmentations: two random views of a canvas that the contrastive loss pulls together.

They decide what the encoder is invariant to (the model card states them):

* **rotation** by any angle and **mirror flips** — an object's yaw on the table is no concept;
* **scale** 0.75-1 and a **shift** that keeps the canvas inside the view — size and place in the patch are
  nuisances; the canvas is as wide as the patch's diagonal, so no view cuts the object;
* **brightness** x0.6-1.4, **contrast** x0.7-1.3, **saturation** x0.6-1.4 — lighting and shade, so that
  an instance is not recognised by its exact shade;
* **hue** ±3° only: hue is a concept (red, magenta, the apples' greens), so a hue jitter of the usual size
  (SimCLR's ±0.1 turn = ±36°) would erase it; ±3° is below the spread within a colour range, and keeps the
  loss from identifying an instance by its exact shade, which is what would otherwise be learnt instead of
  shape and pattern;
* **blur** (σ 0-1 px, half the views) and pixel **noise** (σ 0.02) — render detail.

No grayscale and no crops that cut the object: both would remove the very concepts the learner is taught."""

from __future__ import annotations

import cv2
import numpy as np

from itl.grounding.encoder.canvas import SIZE, background

HUE_DEGREES = 3.0
SCALE = (0.75, 1.0)
BRIGHTNESS = (0.6, 1.4)
CONTRAST = (0.7, 1.3)
SATURATION = (0.6, 1.4)
BLUR_SIGMA = 1.0
NOISE = 0.02


def random_view(c: np.ndarray, rng: np.random.Generator, size: int = SIZE) -> np.ndarray:
    """One view of a canvas (uint8 C x C x 3) as float32 size x size x 3 in [0, 1]."""
    side = c.shape[0]
    angle = rng.uniform(0.0, 360.0)
    scale = rng.uniform(*SCALE) * size / side
    slack = (1.0 - scale * side / size) * size / 2
    dx, dy = rng.uniform(-slack, slack, 2)
    m = cv2.getRotationMatrix2D((side / 2, side / 2), angle, scale)
    m[:, 2] += (size - side) / 2 + np.array([dx, dy])
    table = tuple(int(v) for v in background(c))
    img = cv2.warpAffine(c, m, (size, size), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=table)
    if rng.random() < 0.5:
        img = img[:, ::-1]
    img = img.astype(np.float32) / 255.0
    hsv = cv2.cvtColor(np.ascontiguousarray(img), cv2.COLOR_RGB2HSV)
    hsv[..., 0] = (hsv[..., 0] + rng.uniform(-HUE_DEGREES, HUE_DEGREES)) % 360.0
    hsv[..., 1] = np.clip(hsv[..., 1] * rng.uniform(*SATURATION), 0.0, 1.0)
    img = cv2.cvtColor(hsv, cv2.COLOR_HSV2RGB) * rng.uniform(*BRIGHTNESS)
    img = (img - img.mean()) * rng.uniform(*CONTRAST) + img.mean()
    if rng.random() < 0.5:
        img = cv2.GaussianBlur(img, (0, 0), rng.uniform(1e-3, BLUR_SIGMA))
    img = img + NOISE * rng.standard_normal(img.shape).astype(np.float32)
    return np.clip(img, 0.0, 1.0).astype(np.float32)


def view_pairs(canvases: np.ndarray, rng: np.random.Generator, size: int = SIZE) -> tuple[np.ndarray, np.ndarray]:
    """Two independent views of each canvas, as (n, 3, size, size) float32 batches."""
    a = np.stack([random_view(c, rng, size) for c in canvases]).transpose(0, 3, 1, 2)
    b = np.stack([random_view(c, rng, size) for c in canvases]).transpose(0, 3, 1, 2)
    return np.ascontiguousarray(a), np.ascontiguousarray(b)
