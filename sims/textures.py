"""Procedural textures: plain, dotted and starry block faces, apple skins, basket weave.

MuJoCo maps a cube texture's face onto each face of a box (and the +Z face onto a cylinder's top) by
stretching it, so each face is drawn at its *physical* aspect ratio and then resized to the square texture;
dots stay round on a long rectangle.  Face order is MuJoCo's: +X, -X, +Y, -Y, +Z (top), -Z.
"""

from __future__ import annotations

import colorsys

import cv2
import numpy as np
from itl_sims.concepts import HSVRange

FACE_RES = 96  # texels per face side; a 4 cm cube is ~40 px wide in the top view
APPLE_RES = 64
WEAVE_RES = 128


def hsv_to_rgb(hue_deg: float, sat: float, val: float) -> tuple[float, float, float]:
    r, g, b = colorsys.hsv_to_rgb((hue_deg % 360.0) / 360.0, float(np.clip(sat, 0, 1)), float(np.clip(val, 0, 1)))
    return (r, g, b)


def sample_colour(rng: np.random.Generator, rng_range: HSVRange) -> tuple[float, float, float]:
    """One shade drawn uniformly from a colour's HSV box."""
    return hsv_to_rgb(rng.uniform(*rng_range.hue), rng.uniform(*rng_range.sat), rng.uniform(*rng_range.val))


def _canvas(rgb: tuple[float, float, float], width_m: float, height_m: float, res: int) -> tuple[np.ndarray, float]:
    """A canvas with the face's aspect ratio and its scale in pixels per metre."""
    longest = max(width_m, height_m)
    w = max(8, round(res * width_m / longest))
    h = max(8, round(res * height_m / longest))
    img = np.empty((h, w, 3), np.uint8)
    img[:] = np.round(np.asarray(rgb) * 255).astype(np.uint8)
    return img, res / longest


def _finish(img: np.ndarray, res: int, rng: np.random.Generator, noise: float) -> np.ndarray:
    img = cv2.resize(img, (res, res), interpolation=cv2.INTER_AREA)
    if noise > 0:
        img = np.clip(img.astype(np.float32) + rng.normal(0.0, noise, img.shape), 0, 255).astype(np.uint8)
    return img


def _pattern_rgb(rgb: tuple[float, float, float]) -> tuple[int, int, int]:
    """Pattern ink: the body colour washed towards white, so the body colour still dominates the patch."""
    c = 0.18 * np.asarray(rgb) + 0.82
    return tuple(int(v) for v in np.round(c * 255))


def _star(cx: float, cy: float, outer: float, inner: float, angle: float) -> np.ndarray:
    k = np.arange(10)
    r = np.where(k % 2 == 0, outer, inner)
    a = angle + k * np.pi / 5
    return np.stack([cx + r * np.sin(a), cy - r * np.cos(a)], 1)


def _scatter(rng: np.random.Generator, w: int, h: int, radius: float, count: int, margin: float) -> list[tuple]:
    """Up to ``count`` non-overlapping centres (rejection sampling; density decides how many fit)."""
    pts: list[tuple[float, float]] = []
    lo_x, hi_x = margin + radius, w - margin - radius
    lo_y, hi_y = margin + radius, h - margin - radius
    if hi_x <= lo_x or hi_y <= lo_y:
        return [(w / 2, h / 2)]
    for _ in range(count * 30):
        if len(pts) >= count:
            break
        p = (rng.uniform(lo_x, hi_x), rng.uniform(lo_y, hi_y))
        if all((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 > (2.3 * radius) ** 2 for q in pts):
            pts.append(p)
    return pts


def block_face(
    rng: np.random.Generator,
    rgb: tuple[float, float, float],
    texture: str,
    density: float,
    width_m: float,
    height_m: float,
    res: int = FACE_RES,
    element_m: float = 0.005,
) -> np.ndarray:
    """One face: ``density`` in [0, 1] sets how much of the face the pattern covers."""
    img, ppm = _canvas(rgb, width_m, height_m, res)
    h, w = img.shape[:2]
    ink = _pattern_rgb(rgb)
    if texture == "dotted":
        radius = element_m * ppm
        count = max(1, round((0.06 + 0.22 * density) * w * h / (np.pi * radius**2)))
        for cx, cy in _scatter(rng, w, h, radius, count, margin=0.08 * min(w, h)):
            r = radius * rng.uniform(0.85, 1.15)
            cv2.circle(img, (round(cx * 16), round(cy * 16)), round(r * 16), ink, -1, cv2.LINE_AA, shift=4)
    elif texture == "starry":
        outer = 1.5 * element_m * ppm
        count = max(1, round((0.05 + 0.16 * density) * w * h / (1.1 * outer**2)))
        for cx, cy in _scatter(rng, w, h, outer, count, margin=0.06 * min(w, h)):
            r = outer * rng.uniform(0.85, 1.15)
            poly = _star(cx, cy, r, 0.42 * r, rng.uniform(0, 2 * np.pi / 5))
            cv2.fillPoly(img, [np.round(poly * 16).astype(np.int32)], ink, cv2.LINE_AA, shift=4)
    elif texture != "plain":
        raise ValueError(f"unknown texture {texture!r}")
    return _finish(img, res, rng, noise=3.0)


def block_cube_texture(
    rng: np.random.Generator,
    rgb: tuple[float, float, float],
    texture: str,
    density: float,
    size_xyz: tuple[float, float, float],
    element_m: float,
    res: int = FACE_RES,
) -> np.ndarray:
    """The six faces of a block, stacked vertically as MuJoCo expects, (6*res, res, 3) uint8."""
    sx, sy, sz = size_xyz
    aspects = [(sy, sz), (sy, sz), (sx, sz), (sx, sz), (sx, sy), (sx, sy)]
    return np.concatenate([block_face(rng, rgb, texture, density, a, b, res, element_m) for a, b in aspects], 0)


def apple_skin(rng: np.random.Generator, variety: str, rgb: tuple[float, float, float], res: int = APPLE_RES) -> np.ndarray:
    """Cube texture of an apple skin: speckles, blush, streaks or russeting depending on the variety."""
    faces = []
    base = np.asarray(rgb, np.float32) * 255
    for _ in range(6):
        img = np.empty((res, res, 3), np.float32)
        img[:] = base
        yy, xx = np.mgrid[0:res, 0:res].astype(np.float32)
        if variety == "red_delicious":  # darker vertical streaks
            phase = rng.uniform(0, 2 * np.pi)
            streak = 0.5 + 0.5 * np.sin(xx * rng.uniform(0.5, 0.8) + phase + 0.8 * np.sin(yy * 0.15))
            img *= (0.8 + 0.25 * streak)[..., None]
        elif variety == "russet":  # rough, mottled brown
            blot = cv2.GaussianBlur(rng.normal(0, 1, (res, res)).astype(np.float32), (0, 0), 2.0)
            img *= (1.0 + 0.6 * blot / (blot.std() + 1e-6) * 0.25)[..., None]
            img += rng.normal(0, 10, img.shape)
        elif variety == "bramley":  # faint red-orange blush on one side
            cx, cy = rng.uniform(0, res, 2)
            blush = np.exp(-((xx - cx) ** 2 + (yy - cy) ** 2) / (2 * (0.3 * res) ** 2)) * rng.uniform(0.2, 0.45)
            img = img * (1 - blush[..., None]) + np.array([200, 110, 60], np.float32) * blush[..., None]
        elif variety == "golden_delicious":  # slight green tinge
            tint = cv2.GaussianBlur(rng.normal(0, 1, (res, res)).astype(np.float32), (0, 0), 6.0)
            img[..., 0] *= 1.0 - 0.15 * np.clip(tint / (tint.std() + 1e-6), -1, 1)
        # lenticels: small pale speckles, dense on granny smith and golden delicious
        n = {"granny_smith": 40, "golden_delicious": 30, "bramley": 12, "red_delicious": 15, "russet": 0}[variety]
        for _ in range(n):
            x, y = rng.uniform(0, res, 2)
            cv2.circle(img, (int(x), int(y)), 1, tuple(float(v) for v in np.minimum(base * 1.25 + 30, 255)), -1)
        img += rng.normal(0, 3, img.shape)
        faces.append(np.clip(img, 0, 255).astype(np.uint8))
    return np.concatenate(faces, 0)


def weave(rng: np.random.Generator, res: int = WEAVE_RES) -> np.ndarray:
    """A wicker pattern for the basket (2D texture)."""
    yy, xx = np.mgrid[0:res, 0:res].astype(np.float32)
    period = 12.0
    a = (np.sin(xx * 2 * np.pi / period) * np.sin(yy * 2 * np.pi / period) > 0).astype(np.float32)
    shade = 0.75 + 0.25 * a + 0.05 * rng.normal(0, 1, (res, res))
    base = np.array([150, 105, 55], np.float32)
    return np.clip(shade[..., None] * base, 0, 255).astype(np.uint8)
