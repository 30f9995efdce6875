"""Where experiment worlds come from: the MuJoCo simulator (default) or a synthetic stand-in.

``simulated`` renders a blocks scene top-down and featurizes the object patches, so the learner
grounds concepts in pixels.  ``synthetic`` draws the same label distribution with embeddings from
noisy per-concept directions and no rendering; it exists for fast unit tests of the protocol, and
results must never be reported from it.

A simulated world keeps a handle on the (per-process) simulator and its scene description, so a
move changes the simulated scene (see :class:`itl.interaction.world.World`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from itl_sims.concepts import COLOURS, SHAPES, TEXTURES

from itl.interaction.world import World, relations_from_boxes
from itl.logic.model import Model

WorldFactory = Callable[..., World]  # (scene_id, seed, n_objects, *, labels=None) -> World
Labels = list[tuple[str, str, str]]  # (colour, shape, texture) per object: a scene of these blocks


def synthetic_world(scene_id: int, seed: int, n_objects: int, noise: float = 0.35, *,
                    labels: Labels | None = None) -> World:
    """Blocks-like labels (``labels``: these, one object each); embedding = concatenated noisy one-hot
    blocks per concept group (d = 13)."""
    rng = np.random.default_rng(seed)
    objects = tuple(f"o{i + 1}" for i in range(n_objects if labels is None else len(labels)))
    unary: dict[str, set[str]] = {}
    rows, boxes = [], {}
    for i, o in enumerate(objects):
        c, s, t = (int(rng.integers(len(g))) for g in (COLOURS, SHAPES, TEXTURES))
        if labels is not None:
            c, s, t = (g.index(v) for g, v in zip((COLOURS, SHAPES, TEXTURES), labels[i], strict=True))
        for group, k in ((COLOURS, c), (SHAPES, s), (TEXTURES, t)):
            unary.setdefault(group[k], set()).add(o)
        x = np.concatenate([np.eye(len(COLOURS))[c], np.eye(len(SHAPES))[s], np.eye(len(TEXTURES))[t]])
        rows.append(np.abs(x + noise * rng.standard_normal(x.size)) + 1e-3)
        col, row = i % 4, i // 4
        boxes[o] = (col * 100 + 10, row * 100 + 10, col * 100 + 70, row * 100 + 70)
    model = Model(objects, {p: frozenset(v) for p, v in unary.items()}, relations_from_boxes(objects, boxes))
    return World(scene_id, model, np.vstack(rows), bboxes=boxes)


def _noisy(world: World, seed: int, sigma: float) -> World:
    from itl.grounding.featurizers import feature_noise

    keys = [(0, seed, i) for i in range(len(world.objects))]  # as NoisyFeaturizer(seed=0) keys a patch
    return World(world.scene_id, world.model, feature_noise(world.embeddings, sigma, keys), world.image, world.bboxes)


def model_from_records(records: list[dict]) -> tuple[Model, dict[str, tuple]]:
    """The ground-truth model (labels, relations from the top-down boxes) and the boxes of the
    simulator's object records."""
    objects = tuple(r["id"] for r in records)
    unary: dict[str, set[str]] = {}
    for r in records:
        for label in r["labels"]:
            unary.setdefault(label, set()).add(r["id"])
    boxes = {r["id"]: tuple(r["bbox"]) for r in records}
    return Model(objects, {p: frozenset(v) for p, v in unary.items()}, relations_from_boxes(objects, boxes)), boxes


def simulated_world_factory(featurizer: str = "default", feature_noise: float = 0.0, mode: str = "kinematic",
                            **featurizer_args: object) -> WorldFactory:
    """Worlds from the MuJoCo blocks scene, rendered top-down and featurized (imports mujoco lazily).

    ``feature_noise`` σ > 0 adds seeded Gaussian noise to each embedding (keyed by the scene's seed and
    the object's index, see :func:`itl.grounding.featurizers.feature_noise`); ``mode="executed"`` makes
    the Panda carry out every move by IK under physics (:class:`itl_sims.env.TabletopEnv`)."""
    from itl.grounding.featurizers import NoisyFeaturizer, get_featurizer

    feat = get_featurizer(featurizer, **featurizer_args)
    noisy = NoisyFeaturizer(feat, feature_noise) if feature_noise else None

    env = None

    def make(scene_id: int, seed: int, n_objects: int, *, labels: Labels | None = None) -> World:
        nonlocal env
        from itl_sims.env import TabletopEnv
        from itl_sims.perception import object_patches

        if env is None:  # one GL context per process, reused across scenes
            env = TabletopEnv("blocks", mode=mode)
        obs, _ = env.reset(seed=seed, options={"n_objects": n_objects} if labels is None else {"labels": labels})
        records = [r for r in obs["objects"] if r.get("kind", "block") == "block"]
        model, boxes = model_from_records(records)
        patches = object_patches(obs["image"], records)
        x = noisy(patches, keys=[(seed, i) for i in range(len(patches))]) if noisy else feat(patches)
        x = np.asarray(x, dtype=np.float64)
        return World(scene_id, model, x, image=obs["image"], bboxes=boxes, env=env, spec=env.scene)

    return make


def world_factory(kind: str, featurizer: str = "default", featurizer_dir: str | None = None,
                  feature_noise: float = 0.0) -> WorldFactory:
    """``featurizer_dir`` is the local checkpoint folder of a featurizer that needs weights (dinov2);
    ``feature_noise`` σ degrades perception (seeded per scene and object) for either scene source."""
    if kind == "sim":
        return simulated_world_factory(featurizer, feature_noise,
                                       **({"model_dir": featurizer_dir} if featurizer_dir else {}))
    if kind == "synthetic":
        if not feature_noise:
            return synthetic_world
        return lambda scene_id, seed, n, *, labels=None: _noisy(synthetic_world(scene_id, seed, n, labels=labels),
                                                                seed, feature_noise)
    raise ValueError(f"unknown scene source {kind!r}; expected 'sim' or 'synthetic'")


BASKET_DETECTOR = (0.95, 0.05)  # simulated detector's base weight of `basket` for the basket / for an apple


def fruit_world(scene_id: int, seed: int, varieties: tuple[str, ...], featurizer: str = "default",
                mode: str = "kinematic", env: object = None) -> World:
    """A fixed fruit environment: the basket and apples of ``varieties`` (seeded layout), rendered and
    featurized.  The basket is an object of the scene like the apples (its patch featurized too); the
    learner's per-atom base weights (``world.detector``) are the simulated detector's: ``granny_smith``
    per apple its score in [0.4, 0.7] (the basket 0.4), ``basket`` 0.95 for the basket, 0.05 for apples."""
    from itl_sims.env import TabletopEnv
    from itl_sims.fruit import sample_fruit_scene
    from itl_sims.perception import object_patches
    from itl_sims.relations import RELATIONS

    from itl.grounding.featurizers import get_featurizer

    env = env or TabletopEnv("fruit", mode=mode)
    obs, _ = env.reset(options={"scene": sample_fruit_scene(seed, varieties=list(varieties))})
    records = obs["objects"]
    objects = tuple(r["id"] for r in records)
    unary: dict[str, set[str]] = {}
    detector: dict[str, float] = {}
    on, off = BASKET_DETECTOR
    for r in records:
        for label in r["labels"]:
            unary.setdefault(label, set()).add(r["id"])
        is_basket = r["kind"] == "basket"
        detector[f"granny_smith({r['id']})"] = 0.4 if is_basket else float(r["scores"]["granny_smith"])
        detector[f"basket({r['id']})"] = on if is_basket else off
    boxes = {r["id"]: tuple(r["bbox"]) for r in records}
    model = Model(objects, {p: frozenset(v) for p, v in unary.items()}, relations_from_boxes(objects, boxes, RELATIONS))
    x = np.asarray(get_featurizer(featurizer)(object_patches(obs["image"], records, kinds=("apple", "basket"))),
                   dtype=np.float64)
    return World(scene_id, model, x, image=obs["image"], bboxes=boxes, env=env, spec=env.scene,
                 relation_names=RELATIONS, detector=detector)
