"""Scene description, independent of physics: object records, table layout and the top-down image geometry.

A :class:`SceneSpec` is everything needed to rebuild a scene (the builder turns it into an ``MjModel``); it
is sampled from a seed by :mod:`itl_sims.blocks` or :mod:`itl_sims.fruit`.  Bounding boxes are computed analytically
from the orthographic top-down camera, so placement sampling can test a relation without rendering.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace

import numpy as np

# Table top is the plane z = 0; objects are placed inside the workspace, the Panda stands behind it (+y).
WORKSPACE: tuple[float, float, float, float] = (-0.27, 0.27, -0.19, 0.19)  # x0, x1, y0, y1 (metres)
# Scenes of more than CROWDED blocks: the whole top view less a margin of ~8 px (0.65 × 0.48 m instead of
# 0.54 × 0.38 m): random placement fits 17-32 blocks there without overlap, and none outside the picture.
LARGE_WORKSPACE: tuple[float, float, float, float] = (-0.325, 0.325, -0.24, 0.24)
CROWDED = 16


def workspace_for(n_objects: int) -> tuple[float, float, float, float]:
    """Where a scene of ``n_objects`` places its objects: :data:`WORKSPACE`, or :data:`LARGE_WORKSPACE`
    above :data:`CROWDED` objects (scenes up to that size are laid out exactly as before)."""
    return LARGE_WORKSPACE if n_objects > CROWDED else WORKSPACE
TABLE_HALF: tuple[float, float] = (0.50, 0.65)
TABLE_CENTRE_Y = 0.12
GAP = 0.012  # minimum clearance between footprints' axis-aligned boxes (metres), ~15 px in the top view

TOP_EXTENT_Y = 0.50  # height of the orthographic top view (metres)
IMAGE_SIZE: tuple[int, int] = (480, 640)  # (height, width) of rendered images


@dataclass(frozen=True)
class Pose:
    """Planar pose of an upright object: centre (x, y, z) in metres and yaw about +z in radians."""

    x: float
    y: float
    z: float
    yaw: float = 0.0

    def quat(self) -> tuple[float, float, float, float]:
        return (math.cos(self.yaw / 2), 0.0, 0.0, math.sin(self.yaw / 2))

    def to_dict(self) -> dict:
        return {"position": [round(v, 6) for v in (self.x, self.y, self.z)],
                "quat": [round(v, 6) for v in self.quat()], "yaw": round(self.yaw, 6)}


@dataclass(frozen=True)
class ObjectSpec:
    """One object.  ``size`` holds MuJoCo half-sizes: box (hx, hy, hz), cylinder (r, r, hz), ellipsoid radii,
    basket (outer hx, outer hy, wall height).  ``params`` holds the procedural appearance parameters (texture
    kind, density, seed) and, for the basket, its wall and floor thickness."""

    id: str
    kind: str  # "block" | "apple" | "basket"
    labels: tuple[str, ...]
    geom: str  # "box" | "cylinder" | "ellipsoid" | "basket"
    size: tuple[float, float, float]
    rgba: tuple[float, float, float, float]
    params: dict
    pose: Pose
    scores: dict = field(default_factory=dict)  # simulated detector scores (fruit)

    def with_pose(self, pose: Pose) -> ObjectSpec:
        return replace(self, pose=pose)

    def half_extent(self, yaw: float | None = None) -> tuple[float, float]:
        """Half-widths of the footprint's axis-aligned box at ``yaw`` (default: current yaw)."""
        yaw = self.pose.yaw if yaw is None else yaw
        if self.geom in ("box", "basket"):
            c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
            return (c * self.size[0] + s * self.size[1], s * self.size[0] + c * self.size[1])
        return (self.size[0], self.size[1])

    def footprint(self, x: float | None = None, y: float | None = None, yaw: float | None = None) -> tuple:
        """World axis-aligned box (x0, y0, x1, y1) of the footprint at a (possibly hypothetical) pose."""
        x = self.pose.x if x is None else x
        y = self.pose.y if y is None else y
        hx, hy = self.half_extent(yaw)
        return (x - hx, y - hy, x + hx, y + hy)

    @property
    def height(self) -> float:
        return 2 * self.size[2] if self.geom != "basket" else self.size[2]


@dataclass(frozen=True)
class SceneSpec:
    domain: str
    seed: int
    objects: tuple[ObjectSpec, ...]

    def get(self, obj_id: str) -> ObjectSpec:
        for o in self.objects:
            if o.id == obj_id:
                return o
        raise KeyError(obj_id)

    def replace_object(self, obj: ObjectSpec) -> SceneSpec:
        return replace(self, objects=tuple(obj if o.id == obj.id else o for o in self.objects))

    def to_dict(self) -> dict:
        return asdict(self)


def world_to_pixel(x: float, y: float, image_size: tuple[int, int] = IMAGE_SIZE) -> tuple[float, float]:
    """Top-down orthographic camera: image right is +x, image up is +y (away from the viewer, 'behind')."""
    h, w = image_size
    scale = h / TOP_EXTENT_Y  # pixels per metre
    return (w / 2 + x * scale, h / 2 - y * scale)


def pixel_bbox(obj: ObjectSpec, x: float | None = None, y: float | None = None, yaw: float | None = None,
               image_size: tuple[int, int] = IMAGE_SIZE) -> tuple[int, int, int, int]:
    """Integer pixel box [x0, y0, x1, y1] (x1, y1 exclusive) covering the footprint in the top-down image."""
    fx0, fy0, fx1, fy1 = obj.footprint(x, y, yaw)
    u0, v0 = world_to_pixel(fx0, fy1, image_size)
    u1, v1 = world_to_pixel(fx1, fy0, image_size)
    return (math.floor(u0), math.floor(v0), math.ceil(u1), math.ceil(v1))


def boxes_overlap(a: tuple, b: tuple, margin: float = 0.0) -> bool:
    """Axis-aligned boxes (x0, y0, x1, y1) closer than ``margin`` on both axes."""
    return a[0] < b[2] + margin and b[0] < a[2] + margin and a[1] < b[3] + margin and b[1] < a[3] + margin


def rng_for(*keys: int) -> np.random.Generator:
    """Independent deterministic streams keyed by (seed, purpose, ...)."""
    return np.random.default_rng([int(k) & 0xFFFFFFFF for k in keys])
