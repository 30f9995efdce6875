"""How hard the grounding problem is: nearest-prototype accuracy of a featurizer on rendered blocks.

Protocol (docs/results/README.md, "Perception"): render blocks scenes of seeds 100–139 (8 blocks each, 320 blocks) and
fruit scenes of seeds 100–179 (4–8 apples each), embed every object, and per concept group (colour, shape,
texture; the apples' variety) classify each object by cosine to class
prototypes, a prototype being the mean of k = 5 random examples of the class; accuracy per class on the
remaining blocks, averaged over 20 draws of the examples; a group's accuracy is the mean over its
classes.  With ``--feature-noise`` the same table at each σ (noise of
:func:`itl.grounding.featurizers.feature_noise`, keyed by (scene seed, object index) exactly as the
experiment's simulated worlds key it).  Several featurizers are compared on the same patches
(:func:`side_by_side`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from itl.errors import ItlError
from itl.ties import best_index

SCENE_SEEDS = tuple(range(100, 140))
FRUIT_SCENE_SEEDS = tuple(range(100, 180))
N_OBJECTS = 8
EXAMPLES = 5
DRAWS = 20
COLUMNS = ["feature_noise", "group", "concept", "accuracy", "blocks"]
SIDE_BY_SIDE = ["featurizer", *COLUMNS]


@dataclass(frozen=True)
class Blocks:
    """Embedded blocks: one row of ``x`` per block, its label per concept group, its noise key."""

    x: np.ndarray
    labels: dict[str, list[str]]
    keys: list[tuple[int, int, int]]


@dataclass(frozen=True)
class Patches:
    """Rendered objects before embedding: their patches, labels per concept group and noise keys."""

    images: list[np.ndarray]
    labels: dict[str, list[str]]
    keys: list[tuple[int, int, int]]


def block_patches(seeds: Sequence[int] = SCENE_SEEDS, n_objects: int = N_OBJECTS) -> Patches:
    """The blocks of the scenes, labelled by colour, shape and texture."""
    from itl_sims.concepts import CONCEPT_GROUPS

    return _patches("blocks", seeds, {"n_objects": n_objects}, ("block",), CONCEPT_GROUPS)


def fruit_patches(seeds: Sequence[int] = FRUIT_SCENE_SEEDS) -> Patches:
    """The apples of the fruit scenes (the basket left out), labelled by variety."""
    from itl_sims.concepts import VARIETIES

    return _patches("fruit", seeds, {}, ("apple",), {"variety": VARIETIES})


def _patches(domain: str, seeds: Sequence[int], options: dict, kinds: tuple[str, ...],
             groups: dict[str, tuple[str, ...]]) -> Patches:
    from itl_sims.env import TabletopEnv
    from itl_sims.perception import object_patches

    env = TabletopEnv(domain)
    images: list[np.ndarray] = []
    keys: list[tuple[int, int, int]] = []
    labels: dict[str, list[str]] = {g: [] for g in groups}
    try:
        for seed in seeds:
            obs, _ = env.reset(seed=int(seed), options=options)
            records = [r for r in obs["objects"] if r.get("kind", "block") in kinds]
            images += object_patches(obs["image"], records, kinds=kinds)
            keys += [(0, int(seed), i) for i in range(len(records))]  # as NoisyFeaturizer(seed=0) keys them
            for r in records:
                for g, concepts in groups.items():
                    labels[g].append(next(c for c in r["labels"] if c in concepts))
    finally:
        env.close()
    return Patches(images, labels, keys)


def embed(patches: Patches, featurizer: str = "default", **featurizer_args: object) -> Blocks:
    """The patches through a featurizer (no noise), rows as float64."""
    from itl.grounding.featurizers import get_featurizer

    x = np.asarray(get_featurizer(featurizer, **featurizer_args)(patches.images), dtype=np.float64)
    return Blocks(x, patches.labels, patches.keys)


def render_blocks(seeds: Sequence[int] = SCENE_SEEDS, n_objects: int = N_OBJECTS, featurizer: str = "default",
                  **featurizer_args: object) -> Blocks:
    """Render the scenes, crop and embed every block (no noise)."""
    return embed(block_patches(seeds, n_objects), featurizer, **featurizer_args)


def render_patches(seeds: Sequence[int] = SCENE_SEEDS, fruit_seeds: Sequence[int] = FRUIT_SCENE_SEEDS
                   ) -> list[Patches]:
    """The blocks of ``seeds`` and (unless ``fruit_seeds`` is empty) the apples of ``fruit_seeds``."""
    return [block_patches(seeds)] + ([fruit_patches(fruit_seeds)] if len(fruit_seeds) else [])


def side_by_side(featurizers: Sequence[str], rendered: Sequence[Patches] | None = None,
                 sigmas: Sequence[float] = (0.0,), draws: int = DRAWS) -> pd.DataFrame:
    """:func:`separability` of each featurizer on the same objects (default :func:`render_patches`), one
    tidy table with a ``featurizer`` column (the ``blocks`` column counts the objects)."""
    rendered = render_patches() if rendered is None else rendered
    tables = []
    for name in featurizers:
        for patches in rendered:
            tables.append(separability(embed(patches, name), sigmas, draws=draws).assign(featurizer=name))
    return pd.concat(tables, ignore_index=True)[SIDE_BY_SIDE]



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
    """σ (and the featurizer, if the table has several) down, groups across (means), then per concept."""
    index = ["featurizer", "feature_noise"] if "featurizer" in table else ["feature_noise"]
    means = table[table["concept"] == "mean"].pivot_table(index=index, columns="group", values="accuracy", sort=False)
    lines = ["nearest prototype by cosine, 5 examples per class, mean over draws (accuracy per group):",
             means.to_string(float_format=lambda v: f"{v:.3f}")]
    per = table[table["concept"] != "mean"].pivot_table(index=index, columns="concept", values="accuracy", sort=False)
    lines += ["", "per concept:", per.to_string(float_format=lambda v: f"{v:.2f}")]
    return "\n".join(lines)
