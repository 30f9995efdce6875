"""How hard the grounding problem is: nearest-prototype accuracy of a featurizer on rendered blocks.

Protocol (docs/results/README.md, "Perception"): render blocks scenes of seeds 100–139 (8 blocks each, 320 blocks), embed
every block, and per concept group (colour, shape, texture) classify each block by cosine to class
prototypes, a prototype being the mean of k = 5 random examples of the class; accuracy per class on the
remaining blocks, averaged over 20 draws of the examples; a group's accuracy is the mean over its
classes.  With ``--feature-noise`` the same table at each σ (noise of
:func:`itl.grounding.featurizers.feature_noise`, keyed by (scene seed, object index) exactly as the
experiment's simulated worlds key it).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from itl.errors import ItlError
from itl.ties import best_index

SCENE_SEEDS = tuple(range(100, 140))
N_OBJECTS = 8
EXAMPLES = 5
DRAWS = 20
COLUMNS = ["feature_noise", "group", "concept", "accuracy", "blocks"]


@dataclass(frozen=True)
class Blocks:
    """Embedded blocks: one row of ``x`` per block, its label per concept group, its noise key."""

    x: np.ndarray
    labels: dict[str, list[str]]
    keys: list[tuple[int, int, int]]


def render_blocks(seeds: Sequence[int] = SCENE_SEEDS, n_objects: int = N_OBJECTS, featurizer: str = "default",
                  **featurizer_args: object) -> Blocks:
    """Render the scenes, crop and embed every block (no noise)."""
    from itl_sims.concepts import CONCEPT_GROUPS
    from itl_sims.env import TabletopEnv
    from itl_sims.perception import object_patches

    from itl.grounding.featurizers import get_featurizer

    feat = get_featurizer(featurizer, **featurizer_args)
    env = TabletopEnv("blocks")
    xs, keys = [], []
    labels: dict[str, list[str]] = {g: [] for g in CONCEPT_GROUPS}
    try:
        for seed in seeds:
            obs, _ = env.reset(seed=int(seed), options={"n_objects": n_objects})
            records = [r for r in obs["objects"] if r.get("kind", "block") == "block"]
            xs.append(np.asarray(feat(object_patches(obs["image"], records)), dtype=np.float64))
            keys += [(0, int(seed), i) for i in range(len(records))]  # as NoisyFeaturizer(seed=0) keys them
            for r in records:
                for g, concepts in CONCEPT_GROUPS.items():
                    labels[g].append(next(c for c in r["labels"] if c in concepts))
    finally:
        env.close()
    return Blocks(np.concatenate(xs), labels, keys)


def nearest_prototype_accuracy(x: np.ndarray, labels: Sequence[str], k: int = EXAMPLES, seed: int = 0
                               ) -> dict[str, float]:
    """Per class: accuracy of cosine nearest-prototype classification, prototypes from k examples per class
    (drawn with ``seed``), tested on every block not drawn; ties between prototypes by the rule of
    docs/method.md (Decisions and ties), classes in sorted order."""
    rng = np.random.default_rng(seed)
    classes = sorted(set(labels))
    lab = np.asarray(labels)
    small = [c for c in classes if (lab == c).sum() <= k]
    if small:
        raise ItlError(f"classes {', '.join(small)} have at most {k} examples: nothing left to test on")
    train = {c: rng.choice(np.flatnonzero(lab == c), size=k, replace=False) for c in classes}
    xn = x / np.linalg.norm(x, axis=1, keepdims=True)
    protos = np.stack([xn[train[c]].mean(0) for c in classes])
    protos /= np.linalg.norm(protos, axis=1, keepdims=True)
    test = np.setdiff1d(np.arange(len(lab)), np.concatenate(list(train.values())))
    sims = xn[test] @ protos.T
    pred = np.asarray(classes)[[best_index(row, context="separability: nearest prototype") for row in sims]]
    return {c: float(np.mean(pred[lab[test] == c] == c)) for c in classes}


def separability(blocks: Blocks, sigmas: Sequence[float] = (0.0,), k: int = EXAMPLES, draws: int = DRAWS
                 ) -> pd.DataFrame:
    """Tidy table: one row per σ × group × concept, plus a ``concept = "mean"`` row per σ × group."""
    from itl.grounding.featurizers import feature_noise

    rows = []
    for sigma in sigmas:
        x = feature_noise(blocks.x, float(sigma), blocks.keys)
        for group, labels in blocks.labels.items():
            accs = [nearest_prototype_accuracy(x, labels, k, seed) for seed in range(draws)]
            per = {c: float(np.mean([a[c] for a in accs])) for c in accs[0]}
            counts = pd.Series(labels).value_counts()
            rows += [{"feature_noise": float(sigma), "group": group, "concept": c, "accuracy": a,
                      "blocks": int(counts[c])} for c, a in per.items()]
            rows.append({"feature_noise": float(sigma), "group": group, "concept": "mean",
                         "accuracy": float(np.mean(list(per.values()))), "blocks": len(labels)})
    return pd.DataFrame(rows, columns=COLUMNS)


def format_table(table: pd.DataFrame) -> str:
    """σ down, groups across (means), then the per-concept accuracies."""
    means = table[table["concept"] == "mean"].pivot(index="feature_noise", columns="group", values="accuracy")
    lines = ["nearest prototype by cosine, 5 examples per class, mean over draws (accuracy per group):",
             means.to_string(float_format=lambda v: f"{v:.3f}")]
    per = table[table["concept"] != "mean"].pivot(index="feature_noise", columns="concept", values="accuracy")
    lines += ["", "per concept:", per.to_string(float_format=lambda v: f"{v:.2f}")]
    return "\n".join(lines)
