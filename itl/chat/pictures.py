"""The chat's pictures: the top-down scene with every object id, and what the learner points at.

Drawn with OpenCV on the rendered top view (fast enough to draw one per turn); a world without
pixels (a logical scene) gets a schematic grid of labelled boxes instead.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np

from itl.errors import ItlError
from itl.interaction.world import World

POINTED = (255, 140, 0)  # orange, RGB
LABEL_BG = (0, 0, 0)


def scene_picture(world: World, pointed: Iterable[str] = (), caption: str = "") -> np.ndarray:
    """RGB image: ids drawn at each object's box, the pointed objects framed in orange."""
    import cv2

    all_boxes = world.bboxes
    if world.image is not None:
        img = np.array(world.image, dtype=np.uint8, copy=True)
    else:  # a schematic: the boxes shifted into view (a move may have put one left of or above the grid)
        dx = 30 - min((b[0] for b in all_boxes.values()), default=30)
        dy = 40 - min((b[1] for b in all_boxes.values()), default=40)
        all_boxes = {o: (b[0] + dx, b[1] + dy, b[2] + dx, b[3] + dy) for o, b in all_boxes.items()}
        boxes = all_boxes.values()
        w = int(max((b[2] for b in boxes), default=200) + 40)
        h = int(max((b[3] for b in boxes), default=200) + 40)
        img = np.full((h, w, 3), 245, np.uint8)
        for x0, y0, x1, y1 in boxes:
            cv2.rectangle(img, (int(x0), int(y0)), (int(x1), int(y1)), (120, 120, 120), 1)
    pointed = set(pointed)
    font = cv2.FONT_HERSHEY_SIMPLEX
    for o, (x0, y0, x1, y1) in all_boxes.items():
        if o in pointed:
            cv2.rectangle(img, (int(x0) - 3, int(y0) - 3), (int(x1) + 3, int(y1) + 3), POINTED, 3)
        (tw, th), _ = cv2.getTextSize(o, font, 0.5, 1)
        tx, ty = int(x0), max(int(y0) - 6, th + 2)
        cv2.rectangle(img, (tx - 2, ty - th - 3), (tx + tw + 2, ty + 3), POINTED if o in pointed else LABEL_BG, -1)
        cv2.putText(img, o, (tx, ty), font, 0.5, (255, 255, 255), 1, cv2.LINE_AA)
    if caption:
        bar = np.full((28, img.shape[1], 3), 255, np.uint8)
        cv2.putText(bar, caption[:110], (6, 19), font, 0.5, (20, 20, 20), 1, cv2.LINE_AA)
        img = np.vstack([img, bar])
    return img


def write_png(image: np.ndarray, path: str | Path) -> Path:
    """Write an RGB image as PNG (the folder is created); ItlError if it cannot be written."""
    import cv2

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), np.ascontiguousarray(image[..., ::-1])):
        raise ItlError(f"could not write {path}")
    return path
