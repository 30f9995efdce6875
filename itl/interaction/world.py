"""A scene as the teacher knows it (ground-truth model) and as the learner perceives it (embeddings).

The world factories (:mod:`itl.interaction.scenes`) produce these; everything downstream — teacher,
task stream, agents — only sees this record, so experiments can also run on hand-made worlds.

A world can change: ``pick`` / ``place`` / ``move`` / ``undo`` move objects kinematically and update
the ground-truth spatial relations (and the picture).  A world made by the simulator holds a handle
on its :class:`itl_sims.env.TabletopEnv` and moves the objects there; a world without one (synthetic or
hand-made) moves its pixel boxes directly, next to the landmark, without a collision check.  Object
properties and the learner's embeddings do not change with a move.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from itl.errors import MotionError, SceneDescriptionError
from itl.logic.model import SPATIAL_RELATIONS, Model

Box = tuple[float, float, float, float]


def relations_from_boxes(objects: tuple[str, ...], boxes: Mapping[str, Box],
                         names: tuple[str, ...] = SPATIAL_RELATIONS) -> dict[str, frozenset[tuple[str, str]]]:
    """Spatial relations on the top-down image (docs/method.md, Semantics), with the simulator's box convention (see itl_sims.relations);
    ``names`` adds e.g. ``inside`` for the fruit domain's basket."""
    from itl_sims.relations import holds

    out = {r: frozenset((a, b) for a in objects for b in objects if a != b and holds(r, boxes[a], boxes[b]))
           for r in names}
    return {r: v for r, v in out.items() if v}


@dataclass(frozen=True)
class _State:
    model: Model
    bboxes: dict[str, Box]
    image: np.ndarray | None
    holding: str | None


class World:
    """Ground truth ``model``, one embedding row per object (in ``model.objects`` order), and pixels.

    ``env`` (optional) is the simulator the scene lives in, ``spec`` the scene description it was
    built from; with both, moves happen in the simulator (the scene is reloaded first if the
    simulator has been reset to another scene since).
    """

    def __init__(self, scene_id: int, model: Model, embeddings: Any, image: np.ndarray | None = None,
                 bboxes: Mapping[str, Box] | None = None, *, env: Any = None, spec: Any = None,
                 relation_names: tuple[str, ...] = SPATIAL_RELATIONS, detector: Mapping[str, float] | None = None):
        x = np.asarray(embeddings, dtype=np.float64)
        if x.ndim != 2 or x.shape[0] != len(model.objects):
            raise SceneDescriptionError(f"scene {scene_id}: {x.shape} embeddings for {len(model.objects)} objects")
        x.setflags(write=False)
        self.scene_id = scene_id
        self.embeddings = x
        self.relation_names = tuple(relation_names)
        self.detector = dict(detector or {})  # atom key -> a (simulated) detector's score: the learner's priors
        self._env, self._spec = env, spec
        self._state = _State(model, dict(bboxes or {}), image, None)
        self._history: list[_State] = []

    def perceived(self, embeddings: Any, detector: Mapping[str, float] | None = None) -> World:
        """The same scene perceived through other embeddings (and detector scores, if given), e.g. degraded
        on purpose; only before any move."""
        if self._history or self.holding is not None:
            raise MotionError(f"scene {self.scene_id}: new embeddings only for a world nothing has moved in")
        return World(self.scene_id, self.model, embeddings, self.image, self.bboxes, env=self._env, spec=self._spec,
                     relation_names=self.relation_names,
                     detector=self.detector if detector is None else detector)

    # ---- the current state ---------------------------------------------------------------------
    @property
    def model(self) -> Model:
        return self._state.model

    @property
    def bboxes(self) -> dict[str, Box]:
        return dict(self._state.bboxes)

    @property
    def image(self) -> np.ndarray | None:
        return self._state.image

    @property
    def holding(self) -> str | None:
        """The object picked and not yet placed, if any."""
        return self._state.holding

    @property
    def objects(self) -> tuple[str, ...]:
        return self.model.objects

    @property
    def simulator(self) -> Any:
        """The :class:`itl_sims.env.TabletopEnv` this world lives in (None for a synthetic world)."""
        return self._env

    @property
    def moves(self) -> int:
        """How many pick / place steps can be undone."""
        return len(self._history)

    def relation_atoms(self) -> list[str]:
        """Keys of the true spatial-relation atoms: what the learner observes directly."""
        return sorted(f"{r}({a},{b})" for r, ext in self.model.binary.items() for a, b in ext)

    # ---- moves -----------------------------------------------------------------------------------
    def pick(self, obj: str) -> None:
        """Lift ``obj`` off the table (its relations stay as they were until it is placed)."""
        self._check(obj)
        if self.holding is not None:
            raise MotionError(f"scene {self.scene_id}: already holding {self.holding}; place it first")
        if self._live():
            self._env.pick(obj)
        self._push(_State(self.model, self._state.bboxes, self._state.image, obj))

    def place(self, relation: str, landmark: str) -> None:
        """Put the held object down so that ``relation(held, landmark)`` holds; relations are recomputed."""
        held = self.holding
        if held is None:
            raise MotionError(f"scene {self.scene_id}: nothing is held; pick an object first")
        self._check(landmark)
        if relation not in self.relation_names:
            raise MotionError(f"unknown relation {relation!r}; expected one of {', '.join(self.relation_names)}")
        if landmark == held:
            raise MotionError(f"scene {self.scene_id}: {held} cannot be placed relative to itself")
        if self._live():
            self._env.place(relation=relation, landmark=landmark)
            boxes = {r["id"]: tuple(r["bbox"]) for r in self._env.records() if r["id"] in self.objects}
            image = self._env.render("top")
        else:
            boxes = dict(self._state.bboxes)
            boxes[held] = _beside(boxes[held], boxes[landmark], relation)
            image = self._state.image
        model = Model(self.objects, self.model.unary, relations_from_boxes(self.objects, boxes, self.relation_names))
        self._push(_State(model, boxes, image, None))

    def move(self, obj: str, relation: str, landmark: str) -> None:
        """Pick ``obj`` and place it in ``relation`` to ``landmark`` (two undo steps)."""
        self.pick(obj)
        try:
            self.place(relation, landmark)
        except Exception:
            self.undo()
            raise

    def undo(self) -> None:
        """Revert the last pick or place."""
        if not self._history:
            raise MotionError(f"scene {self.scene_id}: nothing to undo")
        previous = self._history[-1]
        if self._live():  # the simulator undoes a whole pick(+place); re-pick when only the place is undone
            self._env.undo()
            if previous.holding is not None:
                self._env.pick(previous.holding)
            self._spec = self._env.scene
        self._state = self._history.pop()

    def undo_move(self) -> None:
        """Revert the last place *and* the pick before it (one undo of the simulator: in executed mode
        the arm carries the object back once, rather than back, up again and back)."""
        if len(self._history) < 2 or self._history[-1].holding is None or self._state.holding is not None:
            raise MotionError(f"scene {self.scene_id}: the last step is not the place of a pick-and-place")
        if self._live():
            self._env.undo()
            self._spec = self._env.scene
        self._history.pop()
        self._state = self._history.pop()

    def restore(self) -> None:
        """Undo every move: the scene as it was built (exactly)."""
        if not self._history:
            return
        if self._live():
            self._env.rewind()
            self._spec = self._env.scene
        self._state = self._history[0]
        self._history.clear()

    def can_place(self, obj: str, relation: str, landmark: str) -> bool:
        """Whether a collision-free pose for ``obj`` in ``relation`` to ``landmark`` exists now (as the
        simulator samples it; always True without a simulator, which places without a collision check)."""
        self._check(obj)
        self._check(landmark)
        if not self._live():
            return True
        from itl_sims.errors import PlacementError

        try:
            self._env.sample_target(obj, relation, landmark)
        except PlacementError:
            return False
        return True

    # ---- internals --------------------------------------------------------------------------------
    def _check(self, obj: str) -> None:
        if obj not in self.objects:
            raise MotionError(f"scene {self.scene_id}: {obj!r} is not an object (objects: {', '.join(self.objects)})")

    def _live(self) -> bool:
        """Make sure the simulator shows this scene; False for a world without a simulator."""
        if self._env is None or self._spec is None:
            return False
        if self._env.scene is not self._spec:
            if self._history:
                raise MotionError(f"scene {self.scene_id}: the simulator was reset in the middle of a move sequence")
            self._env.load(self._spec)
            self._spec = self._env.scene
        return True

    def _push(self, state: _State) -> None:
        self._history.append(self._state)
        self._state = state
        if self._env is not None and self._spec is not None:
            self._spec = self._env.scene


def _beside(box: Box, landmark: Box, relation: str, gap: float = 4.0) -> Box:
    """``box`` moved next to ``landmark`` so that ``relation(box, landmark)`` holds (pixel boxes)."""
    from itl_sims.relations import geometry

    relation = geometry(relation)
    w, h = box[2] - box[0], box[3] - box[1]
    x0, y0 = landmark[0], landmark[1]
    if relation == "left":
        x0 = landmark[0] - gap - w
    elif relation == "right":
        x0 = landmark[2] + gap
    elif relation == "behind":
        y0 = landmark[1] - gap - h
    else:  # front
        y0 = landmark[3] + gap
    return (x0, y0, x0 + w, y0 + h)
