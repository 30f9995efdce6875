"""Pictures that carry the data they plot, so that two runs' pictures can be compared as numbers.

A PNG's pixels are a poor witness under the reproducibility contract (docs/method.md, "Reproducibility"):
floats that differ in their last bits draw the same pixels, while a font or a matplotlib version moves many.
:func:`save_figure` therefore stores, in a text chunk of the PNG, what every axes of the figure shows — its
title and labels, each line's points, each band's outline, each bar, each text — and :func:`plotted_data`
reads it back for ``itl reproduce check``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

KEY = "itl:plotted"  # the PNG text chunk


def _floats(values: Any) -> list:
    import numpy as np

    array = np.asarray(values, dtype=float)
    return array.tolist()


def _axes_data(ax: Any) -> dict[str, Any]:
    from matplotlib.patches import Rectangle

    legend = ax.get_legend()
    return {
        "title": ax.get_title(),
        "xlabel": ax.get_xlabel(),
        "ylabel": ax.get_ylabel(),
        "lines": [{"label": line.get_label(), "x": _floats(line.get_xdata()), "y": _floats(line.get_ydata())}
                  for line in ax.get_lines()],
        "bands": [[_floats(path.vertices) for path in collection.get_paths()] for collection in ax.collections],
        "bars": [[float(p.get_x()), float(p.get_y()), float(p.get_width()), float(p.get_height())]
                 for p in ax.patches if isinstance(p, Rectangle)],
        "texts": [t.get_text() for t in ax.texts],
        "legend": [t.get_text() for t in legend.get_texts()] if legend is not None else [],
        "images": [list(image.get_array().shape) for image in ax.get_images()],
    }


def figure_data(fig: Any) -> dict[str, Any]:
    """What the figure shows, as JSON-ready values."""
    suptitle = fig._suptitle.get_text() if getattr(fig, "_suptitle", None) is not None else ""
    return {"title": suptitle, "axes": [_axes_data(ax) for ax in fig.get_axes()]}


def save_figure(fig: Any, path: str | Path, dpi: int) -> Path:
    """``fig.savefig`` as PNG, with :func:`figure_data` in the file."""
    path = Path(path)
    data = json.dumps(figure_data(fig), separators=(",", ":"), ensure_ascii=False)
    fig.savefig(path, dpi=dpi, metadata={KEY: data})
    return path


def plotted_data(path: str | Path) -> dict[str, Any] | None:
    """The data :func:`save_figure` stored in a PNG; None for a picture saved otherwise."""
    from PIL import Image

    with Image.open(path) as image:
        text = getattr(image, "text", {}) or {}
        raw = text.get(KEY)
    return None if raw is None else json.loads(raw)
