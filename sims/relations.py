"""Spatial relations on the top-down image and collision-free placement sampling.

Boxes are pixel boxes [x0, y0, x1, y1] with image y pointing down, i.e. towards the viewer:
left(a,b) iff a.xmax < b.xmin; right(a,b) iff a.xmin > b.xmax; behind(a,b) iff a.ymax < b.ymin;
front(a,b) iff a.ymin > b.ymax; inside(a,b) iff a's box lies within b's (used for the basket).

above / below are image-plane relations, with the same strict-inequality convention:
above(a,b) iff a.ymax < b.ymin (a lies wholly higher in the picture than b); below(a,b) iff
a.ymin > b.ymax (wholly lower).  The camera looks straight down with the picture's top away from
the viewer, so on this image above has exactly the extension of behind and below that of front
(and placing an object above a landmark samples the region behind it).  They are separate symbols
because the English fragment has both words (the NAACL 2022 expressions use above / below).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np
from itl_sims.errors import PlacementError
from itl_sims.scene import GAP, WORKSPACE, ObjectSpec, Pose, boxes_overlap, pixel_bbox

DIRECTIONS: tuple[str, ...] = ("left", "right", "front", "behind", "above", "below")
"""The directional relations; the same names as ``itl.logic.model.SPATIAL_RELATIONS`` (a test checks)."""
RELATIONS: tuple[str, ...] = (*DIRECTIONS, "inside")  # inside: the fruit domain's basket
_ALIASES = {"left_of": "left", "right_of": "right", "in_front_of": "front", "inside_of": "inside"}
_IMAGE_PLANE = {"above": "behind", "below": "front"}  # same box test and placement region on the top-down image


def geometry(relation: str) -> str:
    """The relation whose box test and placement region ``relation`` uses (above -> behind, below -> front;
    every other relation is its own)."""
    rel = normalise_relation(relation)
    return _IMAGE_PLANE.get(rel, rel)


def normalise_relation(relation: str) -> str:
    rel = _ALIASES.get(relation, relation)
    if rel not in RELATIONS:
        raise PlacementError(f"unknown relation {relation!r}; expected one of {', '.join(RELATIONS)}")
    return rel


def holds(relation: str, a: Sequence[float], b: Sequence[float]) -> bool:
    """Whether ``relation(a, b)`` holds for pixel boxes a and b."""
    rel = geometry(relation)
    if rel == "left":
        return a[2] < b[0]
    if rel == "right":
        return a[0] > b[2]
    if rel == "behind":
        return a[3] < b[1]
    if rel == "front":
        return a[1] > b[3]
    return a[0] >= b[0] and a[1] >= b[1] and a[2] <= b[2] and a[3] <= b[3]


def basket_inner(basket: ObjectSpec) -> tuple[float, float, float, float]:
    """World box of the basket's floor inside its walls (the basket is never rotated)."""
    wall = basket.params.get("wall", 0.008)
    x, y = basket.pose.x, basket.pose.y
    hx, hy = basket.size[0] - wall, basket.size[1] - wall
    return (x - hx, y - hy, x + hx, y + hy)


def _region(rel: str | None, landmark: ObjectSpec | None, hx: float, hy: float,
            workspace: tuple[float, float, float, float] = WORKSPACE) -> tuple[float, float, float, float]:
    """World range of centres (x0, x1, y0, y1) in which the relation can hold; may be empty."""
    wx0, wx1, wy0, wy1 = workspace
    x0, x1, y0, y1 = wx0 + hx, wx1 - hx, wy0 + hy, wy1 - hy
    if rel is None:
        return (x0, x1, y0, y1)
    assert landmark is not None
    rel = _IMAGE_PLANE.get(rel, rel)
    lx0, ly0, lx1, ly1 = landmark.footprint()
    if rel == "left":
        x1 = min(x1, lx0 - hx - GAP)
    elif rel == "right":
        x0 = max(x0, lx1 + hx + GAP)
    elif rel == "behind":  # farther from the viewer: larger world y
        y0 = max(y0, ly1 + hy + GAP)
    elif rel == "front":
        y1 = min(y1, ly0 - hy - GAP)
    elif rel == "inside":
        bx0, by0, bx1, by1 = basket_inner(landmark)
        x0, x1, y0, y1 = bx0 + hx + 0.002, bx1 - hx - 0.002, by0 + hy + 0.002, by1 - hy - 0.002
    return (x0, x1, y0, y1)


def free(obj: ObjectSpec, x: float, y: float, yaw: float, others: Iterable[ObjectSpec], inside: ObjectSpec | None = None) -> bool:
    """No footprint within GAP of another object's (the basket only counts when not placing inside it)."""
    fp = obj.footprint(x, y, yaw)
    for o in others:
        if o.id == obj.id or (inside is not None and o.id == inside.id):
            continue
        margin = GAP if inside is None else 0.004
        if boxes_overlap(fp, o.footprint(), margin):
            return False
    return True


def sample_placement(
    rng: np.random.Generator,
    obj: ObjectSpec,
    others: Sequence[ObjectSpec],
    relation: str | None = None,
    landmark: ObjectSpec | None = None,
    yaw: float | None = None,
    z: float | None = None,
    tries: int = 4000,
    workspace: tuple[float, float, float, float] = WORKSPACE,
) -> Pose:
    """A collision-free pose for ``obj`` inside the workspace, satisfying ``relation(obj, landmark)`` if given.

    Candidates are drawn uniformly from the region where the relation can hold and checked exactly on the
    pixel boxes, so the result satisfies the relation as the learner will see it.
    """
    rel = normalise_relation(relation) if relation is not None else None
    if rel is not None and landmark is None:
        raise PlacementError(f"relation {rel!r} needs a landmark")
    if rel == "inside" and landmark.kind != "basket":
        raise PlacementError(f"can only place inside the basket, not inside {landmark.id}")
    if rel is not None and landmark.id == obj.id:
        raise PlacementError(f"cannot place {obj.id} relative to itself")
    others = [o for o in others if o.id != obj.id]
    lbox = pixel_bbox(landmark) if landmark is not None else None
    for _ in range(tries):
        th = float(rng.uniform(-np.pi / 2, np.pi / 2)) if yaw is None else yaw
        hx, hy = obj.half_extent(th)
        x0, x1, y0, y1 = _region(rel, landmark, hx, hy, workspace)
        if x1 <= x0 or y1 <= y0:
            if yaw is not None:
                break
            continue
        x, y = float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1))
        if lbox is not None and not holds(rel, pixel_bbox(obj, x, y, th), lbox):
            continue
        if free(obj, x, y, th, others, inside=landmark if rel == "inside" else None):
            if z is None:
                z = obj.size[2] + (landmark.params.get("floor", 0.0) if rel == "inside" else 0.0)
            return Pose(x, y, z, th)
    where = f" {rel} {landmark.id}" if rel is not None else ""
    raise PlacementError(f"no collision-free place for {obj.id}{where}")
