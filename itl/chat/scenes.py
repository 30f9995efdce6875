"""Scenes for a chat: a MuJoCo tabletop (blocks or fruit) or a hand-written logical scene.

The simulated scene is rendered top-down and featurized exactly as in the experiments (the learner
sees only the embeddings and the observed spatial relations); its labels are kept in the world's
model, but nothing in the chat scores against them — the person is the judge.  The basket of the
fruit domain is in the picture but is not one of the learner's objects.

``--scene FILE`` takes the file ``itl scene`` writes (re-drawn from its domain and seed, and checked
against the file) or the logical form ``{"objects", "labels", "relations"}``; the latter has no
pixels, so its embeddings are seeded noisy one-hot codes of its labels (as the synthetic experiment
worlds) and its picture is a schematic grid (whose boxes give the spatial relations when the file
gives none; a move then places boxes next to each other without a collision check).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from itl.errors import SceneDescriptionError
from itl.interaction.scenes import model_from_records
from itl.interaction.world import World, relations_from_boxes
from itl.logic.model import Model, model_from_scene

MOVABLE = ("block", "apple")


class SimScenes:
    """Draws simulated scenes of one domain; one simulator (GL context) per chat."""

    def __init__(self, domain: str = "blocks", n_objects: int | None = None, featurizer: str = "default"):
        from itl.grounding.featurizers import get_featurizer

        self.domain, self.n_objects = domain, n_objects
        self._featurizer = get_featurizer(featurizer)
        self._env = None
        self.drawn = None  # the scene description of the last scene drawn, before any move

    @property
    def env(self):  # noqa: ANN201 - itl_sims.env.TabletopEnv, imported lazily (MuJoCo)
        if self._env is None:
            from itl_sims.env import TabletopEnv

            self._env = TabletopEnv(self.domain, n_objects=self.n_objects)
        return self._env

    def world(self, scene_id: int, seed: int, n_objects: int | None = None) -> World:
        from itl_sims.perception import object_patches

        env = self.env
        options = {"n_objects": n_objects} if n_objects is not None else {}
        obs, _ = env.reset(seed=seed, options=options)
        records = [r for r in obs["objects"] if r["kind"] in MOVABLE]
        model, boxes = model_from_records(records)
        self.drawn = env.scene
        x = np.asarray(self._featurizer(object_patches(obs["image"], records)), dtype=np.float64)
        return World(scene_id, model, x, image=obs["image"], bboxes=boxes, env=env, spec=env.scene)

    def table(self, world: World | None) -> dict[str, Any] | None:
        """Where the objects of the simulated scene ``world`` stand (domain, seed, id -> [x, y, z, yaw]) when
        the learner moved some since it was drawn (None otherwise): the memory file keeps it, and the next
        chat with the same seed puts them back (:meth:`arranged`)."""
        env = world.simulator if world is not None else None
        spec = env.scene if env is not None else None
        if spec is None or self.drawn is None or spec == self.drawn:
            return None
        return {"domain": spec.domain, "seed": spec.seed,
                "poses": {o.id: [o.pose.x, o.pose.y, o.pose.z, o.pose.yaw] for o in spec.objects}}

    def arranged(self, world: World, table: Mapping[str, Any] | None) -> World | None:
        """``world`` (the scene just drawn) with its objects where ``table`` (:meth:`table`) puts them, or as
        drawn with ``table`` None, in the simulator too; None, and the simulator untouched, when the table is
        of another scene."""
        from itl_sims.scene import Pose

        env = self.env
        spec = env.scene
        if table is None:
            if self.drawn is None:
                return None
            env.load(self.drawn)
        else:
            poses = table.get("poses", {})
            if (spec is None or table.get("domain") != spec.domain or table.get("seed") != spec.seed
                    or set(poses) != {o.id for o in spec.objects}):
                return None
            env.load(replace(spec, objects=tuple(o.with_pose(Pose(*(float(v) for v in poses[o.id])))
                                                 for o in spec.objects)))
        records = [r for r in env.records() if r["kind"] in MOVABLE]
        model, boxes = model_from_records(records)
        return World(world.scene_id, model, world.embeddings, image=env.render("top"), bboxes=boxes, env=env,
                     spec=env.scene)

    def render(self, view: str) -> np.ndarray:
        return self.env.render(view)

    def close(self) -> None:
        if self._env is not None:
            self._env.close()


def logical_world(scene_id: int, model: Model, seed: int, noise: float = 0.35) -> World:
    """A world without pixels: embeddings are seeded noisy one-hot codes of the true labels."""
    rng = np.random.default_rng(seed)
    labels = sorted(model.unary)
    rows, boxes = [], {}
    for i, o in enumerate(model.objects):
        code = np.array([1.0 if o in model.unary[p] else 0.0 for p in labels] or [0.0])
        rows.append(np.abs(code + noise * rng.standard_normal(code.size)) + 1e-3)
        col, row = i % 4, i // 4
        boxes[o] = (col * 150 + 30, row * 150 + 40, col * 150 + 130, row * 150 + 140)
    if not model.binary:  # no relations given: those of the grid, so that moves change them consistently
        model = Model(model.objects, model.unary, relations_from_boxes(model.objects, boxes))
    return World(scene_id, model, np.vstack(rows), bboxes=boxes)


def read_scene_file(path: str | Path) -> tuple[str, dict]:
    """("sim", {"domain", "seed", "objects": records}) for an ``itl scene`` file, ("logical", data) else."""
    from itl.inputs import load_json, read_text

    path = Path(path)
    text = read_text(path, "scene")
    try:
        data = load_json(text, f"scene {path}")
    except json.JSONDecodeError as exc:
        raise SceneDescriptionError(f"{path}: invalid JSON at line {exc.lineno}, column {exc.colno}: {exc.msg}") from None
    if isinstance(data, dict) and "domain" in data and "seed" in data:
        if data["domain"] not in ("blocks", "fruit") or not isinstance(data["seed"], int) or data["seed"] < 0:
            raise SceneDescriptionError(f"{path}: 'domain' must be blocks or fruit and 'seed' a non-negative integer")
        if not isinstance(data.get("objects"), list):
            raise SceneDescriptionError(f"{path}: no 'objects' list")
        return "sim", data
    try:
        model_from_scene(data)
    except SceneDescriptionError as exc:
        raise SceneDescriptionError(f"{path}: {exc}") from None
    return "logical", data


def check_same_scene(path: str | Path, world: World, records: list) -> None:
    """The re-drawn simulated scene has the file's objects and labels (SceneDescriptionError otherwise)."""
    try:
        saved = {str(r["id"]): sorted(r["labels"]) for r in records if r.get("kind", "block") in MOVABLE}
    except (TypeError, KeyError):
        raise SceneDescriptionError(f"{path}: object records need 'id', 'kind' and 'labels'") from None
    drawn = {o: sorted(p for p, ext in world.model.unary.items() if o in ext) for o in world.objects}
    if saved != drawn:
        raise SceneDescriptionError(f"{path}: its objects do not match the scene its domain and seed draw (was it edited?)")
