"""Scene pictures with referents marked: what the learner pointed at vs what the teacher meant."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from itl.figure_data import save_figure  # noqa: E402
from itl.interaction.world import World  # noqa: E402


def mark_referents(world: World, panels: Mapping[str, tuple[set[str], set[str]]], path: str | Path,
                   title: str = "") -> Path:
    """One panel per entry ``label -> (predicted, truth)``: truth in green, prediction dashed orange."""
    if world.image is None:
        raise ValueError(f"scene {world.scene_id} has no image to draw on")
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 5), squeeze=False)
    for ax, (label, (predicted, truth)) in zip(axes[0], panels.items(), strict=True):
        ax.imshow(world.image)
        for o, (x0, y0, x1, y1) in world.bboxes.items():
            ax.text(x0, y0 - 3, o, color="white", fontsize=8, bbox={"facecolor": "black", "alpha": 0.5, "pad": 1})
            if o in truth:
                ax.add_patch(Rectangle((x0 - 3, y0 - 3), x1 - x0 + 6, y1 - y0 + 6, fill=False, lw=2.5, ec="lime"))
            if o in predicted:
                ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, lw=2, ec="orange", ls="--"))
        ax.set_title(label, fontsize=9)
        ax.axis("off")
    fig.suptitle(title or "green: true referent · dashed orange: learner's answer", fontsize=10)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return path
