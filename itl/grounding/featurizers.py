"""Featurizers: an object's image patch -> embedding x (docs/method.md, Update).

Two implementations behind one interface (``dim`` and ``__call__(patches) -> (n, dim)`` float32):

* ``"default"`` / ``"handcrafted"`` — :class:`HandcraftedFeaturizer`, deterministic, offline, 68-d, L2-normalised,
  non-negative: soft-binned colour statistics, rotation-invariant shape descriptors of the object mask, and
  texture (pattern) statistics.  Each of the three groups is normalised separately, so each contributes
  equally to the cosine similarity the prototype network uses.
* ``"learned"`` — :class:`itl.grounding.encoder.featurizer.LearnedFeaturizer`, the label-free encoder shipped
  with the package (384-d, trained by ``itl train encoder``; its model card is
  ``itl/grounding/encoder/MODEL_CARD.md``); ``weights=FILE`` loads another run's weights.
* ``"dinov2"`` — :class:`DinoV2Featurizer`, the CLS embedding of a DINOv2 model loaded from a local directory
  (``transformers``, no download; the thesis used ViT-S/14, d = 384).

:class:`NoisyFeaturizer` wraps either to make perception harder on purpose (``--feature-noise σ``).
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Protocol, runtime_checkable

import cv2
import numpy as np

from itl.grounding.patch_image import FeaturizerError, as_rgb_uint8


@runtime_checkable
class Featurizer(Protocol):
    dim: int

    def __call__(self, patches: Sequence[np.ndarray]) -> np.ndarray: ...


def soft_bins(value: float, lo: float, hi: float, k: int, width: float = 0.6) -> np.ndarray:
    """Gaussian soft one-hot of a scalar over k centres in [lo, hi]: nearby values get similar vectors."""
    centres = np.linspace(lo, hi, k)
    sigma = width * (hi - lo) / (k - 1)
    w = np.exp(-0.5 * ((np.clip(value, lo, hi) - centres) / sigma) ** 2)
    return w / w.sum()


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v)
    return v / n if n > 0 else v


class HandcraftedFeaturizer:
    """Deterministic colour / shape / texture features (68-d) of an object patch with a table border.

    The object mask is found by colour distance to the patch border (the table); patches are expected to
    contain one object with a few pixels of background around it, as :func:`itl_sims.perception.crop` makes.
    """

    HUE_BINS = 24
    dim = 68

    def __call__(self, patches: Sequence[np.ndarray]) -> np.ndarray:
        if len(patches) == 0:
            return np.zeros((0, self.dim), np.float32)
        return np.stack([self.embed(as_rgb_uint8(p)) for p in patches]).astype(np.float32)

    @staticmethod
    def mask(rgb: np.ndarray) -> np.ndarray:
        """Foreground mask: pixels whose Lab colour is far from the border's median, largest blob, holes filled."""
        lab = cv2.cvtColor(rgb.astype(np.float32) / 255.0, cv2.COLOR_RGB2Lab)
        border = np.concatenate([lab[:2].reshape(-1, 3), lab[-2:].reshape(-1, 3), lab[:, :2].reshape(-1, 3), lab[:, -2:].reshape(-1, 3)])
        dist = np.linalg.norm(lab - np.median(border, 0), axis=2)
        d8 = np.clip(dist * 2, 0, 255).astype(np.uint8)
        otsu, _ = cv2.threshold(d8, 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
        m = (dist > max(10.0, otsu / 2)).astype(np.uint8)
        m = cv2.morphologyEx(m, cv2.MORPH_CLOSE, np.ones((3, 3), np.uint8))
        n, lbl, stats, _ = cv2.connectedComponentsWithStats(m, connectivity=8)
        if n <= 1:
            return np.ones(m.shape, bool)
        m = (lbl == 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))).astype(np.uint8)
        contours, _ = cv2.findContours(m, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        filled = np.zeros_like(m)
        cv2.drawContours(filled, contours, -1, 1, -1)
        return filled.astype(bool)

    def embed(self, rgb: np.ndarray) -> np.ndarray:
        m = self.mask(rgb)
        return _unit(np.concatenate([_unit(self._colour(rgb, m)), _unit(self._shape(m)), _unit(self._texture(rgb, m))]))

    def _colour(self, rgb: np.ndarray, m: np.ndarray) -> np.ndarray:
        hsv = cv2.cvtColor(rgb.astype(np.float32) / 255.0, cv2.COLOR_RGB2HSV)[m]  # H in degrees, S, V in [0, 1]
        h, s, v = hsv[:, 0], hsv[:, 1], hsv[:, 2]
        chrom = s > 0.25
        k = self.HUE_BINS
        centres = np.arange(k) * 360.0 / k
        hue_hist = np.zeros(k)
        if chrom.any():
            d = np.abs(h[chrom, None] - centres[None])
            d = np.minimum(d, 360.0 - d)
            w = np.exp(-0.5 * (d / 10.0) ** 2)
            hue_hist = (w / w.sum(1, keepdims=True) * s[chrom, None]).sum(0) / len(h)
        frac_achrom = 1.0 - chrom.mean()
        # no saturation/value bins for chromatic pixels: shared by all hues, they would make colours look alike
        grey_val = soft_bins(float(np.median(v[~chrom])) if (~chrom).any() else 0.5, 0.2, 1.0, 4) * frac_achrom
        return np.concatenate([hue_hist / max(hue_hist.sum(), 1e-9) * (1 - frac_achrom), grey_val])

    @staticmethod
    def _shape(m: np.ndarray) -> np.ndarray:
        m8 = m.astype(np.uint8)
        contours, _ = cv2.findContours(m8, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        c = max(contours, key=cv2.contourArea)
        area = max(float(m.sum()), 1.0)
        (_, _), (rw, rh), _ = cv2.minAreaRect(c)
        aspect = min(rw, rh) / max(rw, rh, 1e-6)
        fill = area / max((rw + 1) * (rh + 1), 1.0)
        perim = cv2.arcLength(cv2.approxPolyDP(c, 1.0, True), True)
        circ = 4 * np.pi * area / max(perim**2, 1e-6)
        (_, _), r = cv2.minEnclosingCircle(c)
        disc = area / max(np.pi * (r + 0.5) ** 2, 1.0)
        return np.concatenate([soft_bins(aspect, 0.3, 1.0, 6), soft_bins(fill, 0.65, 1.0, 6),
                               soft_bins(circ, 0.6, 1.0, 6), soft_bins(disc, 0.3, 1.0, 6)])

    @staticmethod
    def _texture(rgb: np.ndarray, m: np.ndarray) -> np.ndarray:
        inner = cv2.erode(m.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
        if inner.sum() < 20:
            inner = m
        lum = cv2.cvtColor(rgb, cv2.COLOR_RGB2Lab)[..., 0].astype(np.float32) * (100.0 / 255.0)
        base = float(np.median(lum[inner]))
        ink = ((np.abs(lum - base) > 12.0) & inner).astype(np.uint8)
        frac = float(ink.sum()) / float(inner.sum())
        n, lbl, stats, _ = cv2.connectedComponentsWithStats(ink, connectivity=8)
        solid, compact = [], []
        for i in range(1, n):
            if stats[i, cv2.CC_STAT_AREA] < 5:
                continue
            blob = (lbl == i).astype(np.uint8)
            cs, _ = cv2.findContours(blob, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
            hull = cv2.contourArea(cv2.convexHull(cs[0]))
            a = float(stats[i, cv2.CC_STAT_AREA])
            solid.append(a / max(hull + cv2.arcLength(cs[0], True) / 2 + 1, 1.0))  # pixel-area convention
            compact.append(4 * np.pi * a / max(cv2.arcLength(cs[0], True) ** 2, 1.0))
        has = min(1.0, len(solid) / 2.0) * min(1.0, frac / 0.03)
        sol = soft_bins(float(np.median(solid)) if solid else 0.7, 0.5, 1.0, 5) * has
        com = soft_bins(float(np.median(compact)) if compact else 0.5, 0.2, 1.0, 5) * has
        return np.concatenate([soft_bins(frac, 0.0, 0.35, 6), sol, com])


class DinoV2Featurizer:
    """CLS embedding of a local DINOv2 checkpoint (``save_pretrained`` layout); never downloads."""

    MEAN = np.array([0.485, 0.456, 0.406], np.float32)
    STD = np.array([0.229, 0.224, 0.225], np.float32)

    def __init__(self, model_dir: str | Path, image_size: int | None = 224, device: str = "cpu", batch_size: int = 32):
        try:
            import torch
            from transformers import Dinov2Model
        except ImportError as exc:
            raise FeaturizerError("the dinov2 featurizer needs transformers: pip install 'itl[dinov2]'") from exc
        path = Path(model_dir)
        if not (path / "config.json").is_file():
            raise FeaturizerError(f"no DINOv2 checkpoint (config.json) in {path}; download one yourself, e.g. "
                                  "facebook/dinov2-small, and pass its directory")
        self._torch = torch
        self.model = Dinov2Model.from_pretrained(str(path), local_files_only=True).to(device).eval()
        patch = int(self.model.config.patch_size)
        size = int(image_size or self.model.config.image_size)
        self.size = max(patch, size // patch * patch)
        self.device, self.batch_size = device, batch_size
        self.dim = int(self.model.config.hidden_size)

    def _prep(self, p: np.ndarray) -> np.ndarray:
        img = cv2.resize(as_rgb_uint8(p), (self.size, self.size), interpolation=cv2.INTER_AREA).astype(np.float32) / 255.0
        return ((img - self.MEAN) / self.STD).transpose(2, 0, 1)

    def __call__(self, patches: Sequence[np.ndarray]) -> np.ndarray:
        if len(patches) == 0:
            return np.zeros((0, self.dim), np.float32)
        out = []
        with self._torch.no_grad():
            for i in range(0, len(patches), self.batch_size):
                x = self._torch.from_numpy(np.stack([self._prep(p) for p in patches[i : i + self.batch_size]])).to(self.device)
                out.append(self.model(pixel_values=x).pooler_output.float().cpu().numpy())
        return np.concatenate(out).astype(np.float32)


NOISE_STREAM = 0x6E6F6973  # separates the noise draws from every other use of a scene's seed


def feature_noise(x: np.ndarray, sigma: float, keys: Sequence[Sequence[int]]) -> np.ndarray:
    """x' = unit(unit(x) + σ·ε), ε ~ N(0, I) drawn from ``keys[i]`` alone for row i.

    The noise is added to the unit-norm embedding and the sum renormalised, so σ is a per-coordinate
    standard deviation relative to a unit vector whatever the featurizer's scale; seeding each row from its
    own key (e.g. (scene seed, object index)) makes it independent of batch order and process count.
    σ = 0 returns the rows unit-normalised and otherwise unchanged."""
    x = np.asarray(x, dtype=np.float64)
    if not (math.isfinite(sigma) and sigma >= 0):
        raise FeaturizerError(f"feature noise must be a non-negative number, got {sigma!r}")
    if len(keys) != len(x):
        raise FeaturizerError(f"{len(keys)} noise keys for {len(x)} embeddings")
    norms = np.linalg.norm(x, axis=1, keepdims=True)
    out = x / np.where(norms > 0, norms, 1.0)
    if sigma == 0 or len(x) == 0:
        return out
    eps = np.stack([np.random.default_rng([NOISE_STREAM, *map(int, k)]).standard_normal(x.shape[1]) for k in keys])
    out = out + sigma * eps
    return out / np.linalg.norm(out, axis=1, keepdims=True)


class NoisyFeaturizer:
    """A featurizer whose output gets seeded Gaussian noise before (re)normalisation: a perception-difficulty
    knob (the offline default separates concepts more easily than DINOv2 on the thesis's renders, docs/results/README.md).

    ``keys`` name each patch (e.g. ``(scene_seed, object_index)``); without them a patch is keyed by a hash
    of its pixels, which is also order-independent.  ``seed`` shifts every draw."""

    def __init__(self, base: Featurizer, sigma: float, seed: int = 0):
        if not (isinstance(sigma, int | float) and math.isfinite(sigma) and sigma >= 0):
            raise FeaturizerError(f"feature noise must be a non-negative number, got {sigma!r}")
        self.base, self.sigma, self.seed = base, float(sigma), int(seed)
        self.dim = base.dim

    def __call__(self, patches: Sequence[np.ndarray], keys: Sequence[Sequence[int]] | None = None) -> np.ndarray:
        x = self.base(patches)
        if keys is None:
            keys = [(int.from_bytes(hashlib.blake2b(np.ascontiguousarray(p).tobytes(), digest_size=8).digest(),
                                    "little"),) for p in patches]
        return feature_noise(x, self.sigma, [(self.seed, *k) for k in keys]).astype(np.float32)


FEATURIZERS = ("default", "handcrafted", "learned", "dinov2")


def get_featurizer(name: str = "default", **kw) -> Featurizer:
    """Build a featurizer by name: "default"/"handcrafted" (offline, 68-d), "learned" (the shipped encoder,
    384-d; ``weights=FILE`` or ``model_dir=DIR`` holding ``weights.pt`` for another) or "dinov2"
    (``model_dir=...``)."""
    key = name.lower()
    if key in ("default", "handcrafted"):
        if kw:
            raise FeaturizerError(f"the handcrafted featurizer takes no options, got {', '.join(kw)}")
        return HandcraftedFeaturizer()
    if key == "learned":
        extra = set(kw) - {"weights", "model_dir"}
        if extra or len(kw) > 1:
            raise FeaturizerError(f"the learned featurizer takes weights=FILE (or model_dir=DIR), got {', '.join(kw)}")
        from itl.grounding.encoder.featurizer import LearnedFeaturizer
        from itl.grounding.encoder.weights import WeightsError

        try:
            return LearnedFeaturizer(kw.get("weights", kw.get("model_dir")))
        except WeightsError as exc:
            raise FeaturizerError(str(exc)) from None
    if key == "dinov2":
        if "model_dir" not in kw:
            raise FeaturizerError("the dinov2 featurizer needs model_dir=<local checkpoint directory>")
        return DinoV2Featurizer(**kw)
    raise FeaturizerError(f"unknown featurizer {name!r}; expected one of {', '.join(FEATURIZERS)}")
