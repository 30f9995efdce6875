"""A picture of how featurizers lay the objects out: per featurizer (rows) and concept group (columns), the
embeddings projected on their first two principal components, coloured by concept."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from itl.experiments.thesis.separability import Patches, embed


def projection(x: np.ndarray) -> np.ndarray:
    """The rows of x (unit-normalised, as the cosine sees them) on their first two principal components, each
    axis signed so that its largest loading is positive (SVD's sign is arbitrary)."""
    xn = x / np.linalg.norm(x, axis=1, keepdims=True)
    centred = xn - xn.mean(0)
    _, _, vt = np.linalg.svd(centred, full_matrices=False)
    axes = vt[:2] * np.sign(vt[:2][np.arange(2), np.abs(vt[:2]).argmax(1)])[:, None]
    return centred @ axes.T


def embedding_picture(featurizers: Sequence[str], rendered: Sequence[Patches], path: str | Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from itl.figure_data import save_figure

    groups = [(p, g) for p in rendered for g in p.labels]
    fig, axes = plt.subplots(len(featurizers), len(groups), figsize=(3.2 * len(groups), 3.0 * len(featurizers)),
                             squeeze=False)
    for row, name in zip(axes, featurizers, strict=True):
        embedded = {id(p): projection(embed(p, name).x) for p in rendered}
        for ax, (patches, group) in zip(row, groups, strict=True):
            xy = embedded[id(patches)]
            labels = np.asarray(patches.labels[group])
            for i, concept in enumerate(sorted(set(labels))):
                pts = xy[labels == concept]
                ax.scatter(pts[:, 0], pts[:, 1], s=6, color=plt.cm.tab10(i), label=concept)
            ax.set_title(f"{name}: {group}", fontsize=9)
            ax.set_xticks([])
            ax.set_yticks([])
            ax.legend(fontsize=6, markerscale=1.5, loc="best")
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return Path(path)
