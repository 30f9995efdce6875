"""The five-object logical-form scene the chat tests teach in (no pixels: fast, seeded codes of the labels)."""

from __future__ import annotations

import json
from pathlib import Path

SCENE = {"objects": ["o1", "o2", "o3", "o4", "o5"],
         "labels": {"o1": ["blue", "cylinder"], "o2": ["red", "cube"], "o3": ["green", "cube"],
                    "o4": ["red", "cylinder"], "o5": ["blue", "cube"]}}


def write_scene(folder: Path) -> Path:
    """SCENE as a ``--scene`` file in ``folder``."""
    path = folder / "scene.json"
    path.write_text(json.dumps(SCENE))
    return path
