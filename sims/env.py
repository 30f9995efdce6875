"""Gymnasium-style tabletop environment (blocks or fruit) with pick, place, move and undo.

``reset(seed=...)`` samples a scene description, builds and renders it and returns ``(observation, info)``;
``step(action)`` performs one atomic manipulation and returns ``(observation, reward, terminated, truncated,
info)`` (reward is always 0: rewards come from the teacher, not the simulator).

Observation: ``{"image": (H, W, 3) uint8 top-down RGB, "objects": [record, ...]}`` where a record is
``{"id", "kind", "labels", "bbox": [x0, y0, x1, y1], "pose": {"position", "quat", "yaw"}}`` plus ``"scores"``
(simulated detector) for apples.  ``bbox`` is in top-down image pixels (x1, y1 exclusive), y pointing to
the viewer; labels are ground truth for the teacher and tests, never for the learner.

Actions (dicts): ``{"op": "move", "object": id, "relation": "left", "landmark": id}`` or ``..., "pose":
[x, y, yaw]}``; ``{"op": "pick", "object": id}``; ``{"op": "place", "relation"/"landmark" or "pose"}``;
``{"op": "undo"}``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np
from itl_sims.blocks import sample_blocks_scene
from itl_sims.builder import BuiltScene, build, yaw_of
from itl_sims.camera import SceneRenderer
from itl_sims.errors import ManipulationError, PlacementError
from itl_sims.fruit import sample_fruit_scene
from itl_sims.manipulation import HOLD_POS, ArmController, check_grasped, execute_pick, execute_place, set_object_pose
from itl_sims.panda import PARK_QPOS
from itl_sims.relations import normalise_relation, sample_placement
from itl_sims.scene import IMAGE_SIZE, ObjectSpec, Pose, SceneSpec, pixel_bbox, rng_for

DOMAINS = ("blocks", "fruit")
MODES = ("kinematic", "executed")


@dataclass
class _Snapshot:
    qpos: np.ndarray
    qvel: np.ndarray
    ctrl: np.ndarray
    scene: SceneSpec
    holding: str | None
    held_from: Pose | None


@dataclass
class MoveResult:
    object: str
    start: Pose
    target: Pose
    final: Pose
    sim_time: float = 0.0
    info: dict = field(default_factory=dict)


class TabletopEnv:
    """Blocks or fruit on a table in front of a Panda; see the module docstring for the API."""

    metadata = {"render_modes": ["rgb_array"], "domains": DOMAINS}

    def __init__(self, domain: str = "blocks", n_objects: int | None = None, mode: str = "kinematic",
                 image_size: tuple[int, int] = IMAGE_SIZE):
        from itl_sims.errors import SceneError

        if domain not in DOMAINS:
            raise SceneError(f"unknown domain {domain!r}; expected one of {', '.join(DOMAINS)}")
        if mode not in MODES:
            raise SceneError(f"unknown mode {mode!r}; expected one of {', '.join(MODES)}")
        self.domain, self.n_objects, self.mode, self.image_size = domain, n_objects, mode, image_size
        self.scene: SceneSpec | None = None
        self.built: BuiltScene | None = None
        self.data: mujoco.MjData | None = None
        self.renderer: SceneRenderer | None = None
        self.holding: str | None = None
        self._held_from: Pose | None = None
        self._grasp_angle = 0.0
        self._history: list[_Snapshot] = []
        self._n_moves = 0
        self.last_move: MoveResult | None = None
        self.step_hook = None  # executed mode: called with the simulated time after every physics step (frames)

    # ---- Gymnasium API ---------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        """New scene from ``seed``; options: ``n_objects``, ``labels`` (blocks) / ``varieties`` (fruit), ``scene``."""
        options = dict(options or {})
        seed = int(np.random.SeedSequence().entropy % 2**31) if seed is None else int(seed)
        if "scene" in options:
            scene = options["scene"]
        elif self.domain == "blocks":
            scene = sample_blocks_scene(seed, options.get("n_objects", self.n_objects), options.get("labels"))
        else:
            scene = sample_fruit_scene(seed, options.get("n_objects", self.n_objects), options.get("varieties"))
        self.load(scene)
        return self.observe(), {"seed": seed, "scene": self.scene}

    def step(self, action: dict) -> tuple[dict, float, bool, bool, dict]:
        op = action.get("op")
        if op == "move":
            res = self.move(action["object"], action.get("relation"), action.get("landmark"), action.get("pose"))
            info = {"move": res}
        elif op == "pick":
            self.pick(action["object"])
            info = {}
        elif op == "place":
            info = {"move": self.place(action.get("relation"), action.get("landmark"), action.get("pose"))}
        elif op == "undo":
            self.undo()
            info = {}
        else:
            raise ManipulationError(f"unknown action op {op!r}; expected move, pick, place or undo")
        return self.observe(), 0.0, False, False, info

    def render(self, view: str = "top") -> np.ndarray:
        """RGB image from "top" (the learner's view), "side" or "bird"."""
        self._require()
        arm = self.built.arm_qadr
        parked = bool(np.all(np.abs(self.data.qpos[arm] - np.asarray(PARK_QPOS[:7])) < 0.05))
        return self.renderer.render(self.data, view, show_arm=not (view == "top" and parked))

    def close(self) -> None:
        if self.renderer is not None:
            self.renderer.close()
            self.renderer = None

    # ---- state -----------------------------------------------------------------------------------
    def load(self, scene: SceneSpec) -> None:
        """Build ``scene`` and put the arm in its parked pose."""
        self.close()
        self.scene = scene
        self.built = build(scene)
        self.data = mujoco.MjData(self.built.model)
        self.data.qpos[:] = self.built.initial_qpos(scene)
        self.data.ctrl[: len(PARK_QPOS)] = PARK_QPOS
        mujoco.mj_forward(self.built.model, self.data)
        self.renderer = SceneRenderer(self.built.model, self.image_size)
        self.holding, self._held_from, self._history, self._n_moves = None, None, [], 0

    def records(self) -> list[dict]:
        """Object records of the current state (the held object, if any, is not on the table and omitted)."""
        self._require()
        out = []
        for o in self.scene.objects:
            if o.id == self.holding:
                continue
            rec = {"id": o.id, "kind": o.kind, "labels": list(o.labels), "bbox": list(pixel_bbox(o, image_size=self.image_size)),
                   "pose": o.pose.to_dict()}
            if o.scores:
                rec["scores"] = dict(o.scores)
            out.append(rec)
        return out

    def observe(self) -> dict:
        return {"image": self.render("top"), "objects": self.records()}

    def _require(self) -> None:
        if self.scene is None:
            from itl_sims.errors import SceneError

            raise SceneError("call reset() before using the environment")

    def _obj(self, obj_id: str) -> ObjectSpec:
        try:
            return self.scene.get(obj_id)
        except KeyError:
            raise ManipulationError(f"no object {obj_id!r} in the scene") from None

    def _sync_poses(self) -> None:
        """Read object poses back from the physics state into the scene description."""
        d = self.data
        objs = []
        for o in self.scene.objects:
            if o.id in self.built.qpos_adr and o.id != self.holding:
                a = self.built.qpos_adr[o.id]
                x, y, z = (float(v) for v in d.qpos[a : a + 3])
                o = o.with_pose(Pose(x, y, z, yaw_of(d.qpos[a + 3 : a + 7])))
            objs.append(o)
        self.scene = SceneSpec(self.scene.domain, self.scene.seed, tuple(objs))

    def _snapshot(self) -> None:
        d = self.data
        self._history.append(_Snapshot(d.qpos.copy(), d.qvel.copy(), d.ctrl.copy(), self.scene, self.holding, self._held_from))

    # ---- manipulation ----------------------------------------------------------------------------
    def sample_target(self, obj_id: str, relation: str | None = None, landmark: str | None = None) -> Pose:
        """A collision-free pose for ``obj_id`` satisfying ``relation(obj, landmark)``; deterministic per move."""
        obj = self._obj(obj_id)
        lm = self._obj(landmark) if landmark is not None else None
        if lm is not None and lm.id == self.holding:
            raise PlacementError(f"landmark {landmark} is being held")
        rng = rng_for(self.scene.seed, 3, self._n_moves)
        others = [o for o in self.scene.objects if o.id not in (obj_id, self.holding)]
        keep_yaw = obj.pose.yaw if obj.geom != "box" else None
        return sample_placement(rng, obj, others, relation, lm, yaw=keep_yaw)

    def pick(self, obj_id: str) -> None:
        self._require()
        obj = self._obj(obj_id)
        if self.holding is not None:
            raise ManipulationError(f"already holding {self.holding}; place it first")
        if obj.kind == "basket":
            raise ManipulationError("the basket cannot be picked")
        self._snapshot()
        start = obj.pose
        if self.mode == "executed":
            ctrl = ArmController(self.built.model, self.data)
            ctrl.on_step = self.step_hook
            neighbours = [o for o in self.scene.objects if o.id != obj_id and o.kind != "basket"]
            self._grasp_angle = execute_pick(ctrl, obj, start, neighbours)
            check_grasped(self.built.model, self.data, obj_id, start.z)
            self._pick_time = ctrl.trace.sim_time
        else:
            a, v = self.built.qpos_adr[obj_id], self.built.dof_adr[obj_id]
            set_object_pose(self.built.model, self.data, a, v, Pose(*HOLD_POS, start.yaw))
            mujoco.mj_forward(self.built.model, self.data)
            self._pick_time = 0.0
        self.holding, self._held_from = obj_id, start

    def place(self, relation: str | None = None, landmark: str | None = None, pose: tuple | None = None) -> MoveResult:
        self._require()
        if self.holding is None:
            raise ManipulationError("not holding anything; pick an object first")
        obj_id, start = self.holding, self._held_from
        obj = self._obj(obj_id)
        if pose is not None:
            x, y, yaw = (float(v) for v in pose)
            target = Pose(x, y, obj.size[2], yaw)
        else:
            if relation is not None:
                normalise_relation(relation)
            target = self.sample_target(obj_id, relation, landmark)
        sim_time = self._pick_time
        if self.mode == "executed":
            ctrl = ArmController(self.built.model, self.data)
            ctrl.on_step = self.step_hook
            execute_place(ctrl, obj, start, self._grasp_angle, target)
            sim_time += ctrl.trace.sim_time
        else:
            a, v = self.built.qpos_adr[obj_id], self.built.dof_adr[obj_id]
            set_object_pose(self.built.model, self.data, a, v, target)
            mujoco.mj_forward(self.built.model, self.data)
        self.holding, self._held_from = None, None
        self._n_moves += 1
        if self.mode == "executed":
            self._sync_poses()
        else:  # exact: keep the sampled pose rather than a float round trip through qpos
            self.scene = self.scene.replace_object(obj.with_pose(target))
        self.last_move = MoveResult(obj_id, start, target, self.scene.get(obj_id).pose, sim_time,
                                    {"relation": relation, "landmark": landmark})
        return self.last_move

    def move(self, obj_id: str, relation: str | None = None, landmark: str | None = None, pose: tuple | None = None) -> MoveResult:
        """Atomic pick-and-place: ``obj_id`` to a sampled pose satisfying the relation, or to ``pose``."""
        self._require()
        if relation is not None:
            normalise_relation(relation)
        if pose is None:
            target = self.sample_target(obj_id, relation, landmark)  # fail before anything moves
            pose = (target.x, target.y, target.yaw)
        depth = len(self._history)
        self.pick(obj_id)
        try:
            res = self.place(pose=pose)
        except Exception:
            self._restore(depth)
            raise
        res.info.update({"relation": relation, "landmark": landmark})
        # one move = one undo step
        del self._history[depth + 1 :]
        return res

    def undo(self) -> None:
        """Revert the last pick, place or move.  In executed mode the arm carries the object back."""
        self._require()
        if not self._history:
            raise ManipulationError("nothing to undo")
        snap = self._history[-1]
        if self.mode == "executed" and self.holding is None and snap.holding is None and self.last_move is not None:
            back = self.last_move.start
            n = len(self._history)
            self.move(self.last_move.object, pose=(back.x, back.y, back.yaw))
            del self._history[n - 1 :]
            self.last_move = None
            return
        self._restore(len(self._history) - 1)

    def rewind(self) -> None:
        """Back to the state before the first move still on record, exactly (no arm motion)."""
        self._require()
        if self._history:
            self._restore(0)
        self._n_moves = 0  # placements are sampled as on a freshly loaded scene

    def _restore(self, depth: int) -> None:
        snap = self._history[depth]
        self.data.qpos[:], self.data.qvel[:], self.data.ctrl[:] = snap.qpos, snap.qvel, snap.ctrl
        mujoco.mj_forward(self.built.model, self.data)
        self.scene, self.holding, self._held_from = snap.scene, snap.holding, snap.held_from
        del self._history[depth:]


def upright(quat: np.ndarray, tol_deg: float = 5.0) -> bool:
    """Whether the body's z axis is within ``tol_deg`` of vertical."""
    w, x, y, z = quat
    zz = 1 - 2 * (x * x + y * y)
    return math.degrees(math.acos(max(-1.0, min(1.0, zz)))) <= tol_deg
