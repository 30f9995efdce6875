"""Turn a :class:`~itl_sims.scene.SceneSpec` into an ``MjModel``: Panda + table + cameras + lights + objects.

The spec is composed at run time with ``mujoco.MjSpec``; procedural textures are generated here from the
seeds recorded in the scene description, so the same description always yields the same model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np
from itl_sims.blocks import MAX_OBJECTS
from itl_sims.concepts import TABLE_RGB
from itl_sims.panda import ARM_JOINTS, PARK_QPOS, panda_spec
from itl_sims.scene import IMAGE_SIZE, TABLE_CENTRE_Y, TABLE_HALF, TOP_EXTENT_Y, ObjectSpec, SceneSpec, rng_for
from itl_sims.textures import APPLE_RES, FACE_RES, WEAVE_RES, apple_skin, block_cube_texture, weave

G = mujoco.mjtGeom


def lookat_quat(pos: np.ndarray, target: np.ndarray, up: tuple[float, float, float] = (0.0, 0.0, 1.0)) -> list[float]:
    """Camera orientation looking from ``pos`` at ``target`` (MuJoCo cameras look along their -z)."""
    fwd = np.asarray(target, float) - np.asarray(pos, float)
    fwd /= np.linalg.norm(fwd)
    right = np.cross(fwd, np.asarray(up, float))
    right /= np.linalg.norm(right)
    cam_up = np.cross(right, fwd)
    mat = np.stack([right, cam_up, -fwd], 1)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, mat.ravel())
    return quat.tolist()


CAMERAS = {
    "side": (np.array([0.95, -0.25, 0.42]), np.array([0.0, 0.02, 0.0])),
    "bird": (np.array([-0.55, -0.85, 0.85]), np.array([0.0, 0.05, 0.0])),
}


@dataclass
class BuiltScene:
    """The compiled model and where each scene object lives in it."""

    model: mujoco.MjModel
    qpos_adr: dict[str, int] = field(default_factory=dict)  # free joint of each movable object
    dof_adr: dict[str, int] = field(default_factory=dict)
    body_id: dict[str, int] = field(default_factory=dict)
    geom_ids: dict[str, list[int]] = field(default_factory=dict)
    arm_qadr: np.ndarray = field(default_factory=lambda: np.zeros(0, int))

    def initial_qpos(self, scene: SceneSpec) -> np.ndarray:
        """qpos with the arm parked and every object at its described pose."""
        q = self.model.qpos0.copy()
        q[: len(PARK_QPOS)] = PARK_QPOS
        for o in scene.objects:
            if o.id in self.qpos_adr:
                a = self.qpos_adr[o.id]
                q[a : a + 3] = (o.pose.x, o.pose.y, o.pose.z)
                q[a + 3 : a + 7] = o.pose.quat()
        return q


def _add_table(spec: mujoco.MjSpec) -> None:
    wb = spec.worldbody
    hx, hy = TABLE_HALF
    wb.add_geom(name="table", type=G.mjGEOM_BOX, size=[hx, hy, 0.02], pos=[0, TABLE_CENTRE_Y, -0.02],
                rgba=[*TABLE_RGB, 1], friction=[1.0, 0.005, 0.0001])
    for sx in (-1, 1):
        for sy in (-1, 1):
            wb.add_geom(type=G.mjGEOM_BOX, size=[0.025, 0.025, 0.36], pos=[sx * (hx - 0.05), TABLE_CENTRE_Y + sy * (hy - 0.05), -0.40],
                        rgba=[0.45, 0.33, 0.22, 1], contype=0, conaffinity=0)
    wb.add_geom(name="floor", type=G.mjGEOM_PLANE, size=[3, 3, 0.1], pos=[0, 0, -0.76], rgba=[0.35, 0.37, 0.4, 1],
                contype=0, conaffinity=0)


def _add_cameras_and_lights(spec: mujoco.MjSpec) -> None:
    wb = spec.worldbody
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    spec.visual.headlight.diffuse = [0.25, 0.25, 0.25]
    spec.visual.headlight.specular = [0.0, 0.0, 0.0]
    h, w = IMAGE_SIZE
    spec.visual.global_.offwidth = w
    spec.visual.global_.offheight = h
    # Straight overhead, so shadows fall under the objects and the top view has none.
    wb.add_light(name="sun", type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, pos=[0, 0, 2], dir=[0, 0, -1],
                 diffuse=[0.5, 0.5, 0.5], specular=[0.05, 0.05, 0.05], castshadow=True)
    wb.add_camera(name="top", pos=[0, 0, 1.5], quat=[1, 0, 0, 0], proj=mujoco.mjtProjection.mjPROJ_ORTHOGRAPHIC,
                  fovy=TOP_EXTENT_Y)
    for name, (pos, target) in CAMERAS.items():
        wb.add_camera(name=name, pos=pos.tolist(), quat=lookat_quat(pos, target), fovy=45)


def _texture(spec: mujoco.MjSpec, name: str, img: np.ndarray, cube: bool) -> None:
    h, w = img.shape[:2]
    tex = spec.add_texture(name=name, type=mujoco.mjtTexture.mjTEXTURE_CUBE if cube else mujoco.mjtTexture.mjTEXTURE_2D,
                           width=w, height=h, nchannel=3)
    tex.data = np.ascontiguousarray(img).tobytes()


def _material(spec: mujoco.MjSpec, name: str, texture: str, **kw) -> None:
    textures = [""] * 10
    textures[1] = texture  # mjTEXROLE_RGB
    spec.add_material(name=name, textures=textures, specular=kw.pop("specular", 0.1), shininess=kw.pop("shininess", 0.1), **kw)


def _add_block(spec: mujoco.MjSpec, o: ObjectSpec) -> None:
    p = o.params
    rng = rng_for(p["seed"], 7)
    full = tuple(2 * s for s in o.size)
    _texture(spec, f"{o.id}_tex", block_cube_texture(rng, o.rgba[:3], p["texture"], p["density"], full, p["element"]), cube=True)
    _material(spec, f"{o.id}_mat", f"{o.id}_tex")
    body = spec.worldbody.add_body(name=o.id, pos=[o.pose.x, o.pose.y, o.pose.z], quat=list(o.pose.quat()))
    body.add_freejoint(name=f"{o.id}_joint")
    gtype = G.mjGEOM_BOX if o.geom == "box" else G.mjGEOM_CYLINDER
    size = list(o.size) if o.geom == "box" else [o.size[0], o.size[2], 0]
    body.add_geom(name=f"{o.id}_geom", type=gtype, size=size, material=f"{o.id}_mat", density=400,
                  friction=[1.2, 0.005, 0.0001], condim=4)


def _add_apple(spec: mujoco.MjSpec, o: ObjectSpec) -> None:
    rng = rng_for(o.params["seed"], 7)
    _texture(spec, f"{o.id}_tex", apple_skin(rng, o.labels[0], o.rgba[:3]), cube=True)
    _material(spec, f"{o.id}_mat", f"{o.id}_tex", specular=0.3, shininess=0.4)
    body = spec.worldbody.add_body(name=o.id, pos=[o.pose.x, o.pose.y, o.pose.z], quat=list(o.pose.quat()))
    body.add_freejoint(name=f"{o.id}_joint")
    body.add_geom(name=f"{o.id}_geom", type=G.mjGEOM_ELLIPSOID, size=list(o.size), material=f"{o.id}_mat", density=800,
                  friction=[1.2, 0.02, 0.005], condim=6)
    # stem: a short dark capsule, visual only
    body.add_geom(type=G.mjGEOM_CAPSULE, size=[0.0025, 0.006, 0], pos=[0, 0, o.size[2] + 0.002], rgba=[0.3, 0.2, 0.1, 1],
                  contype=0, conaffinity=0, mass=0)


def _add_basket(spec: mujoco.MjSpec, o: ObjectSpec) -> None:
    _texture(spec, f"{o.id}_tex", weave(rng_for(o.params["seed"], 7)), cube=False)
    _material(spec, f"{o.id}_mat", f"{o.id}_tex", texrepeat=[4, 4], texuniform=True)
    body = spec.worldbody.add_body(name=o.id, pos=[o.pose.x, o.pose.y, 0.0])
    hx, hy, hz = o.size
    wall, floor = o.params["wall"], o.params["floor"]
    kw = {"type": G.mjGEOM_BOX, "material": f"{o.id}_mat"}
    body.add_geom(name=f"{o.id}_floor", size=[hx, hy, floor / 2], pos=[0, 0, floor / 2], **kw)
    for s in (-1, 1):
        body.add_geom(size=[wall / 2, hy, hz / 2], pos=[s * (hx - wall / 2), 0, hz / 2], **kw)
        body.add_geom(size=[hx - wall, wall / 2, hz / 2], pos=[0, s * (hy - wall / 2), hz / 2], **kw)


def _pad_textures(spec: mujoco.MjSpec, scene: SceneSpec) -> None:
    """Unused textures up to the maximum object count, so every scene of a domain has the same texture
    layout and the renderer can reuse its GL context (see :mod:`itl_sims.camera`)."""
    n = sum(o.kind != "basket" for o in scene.objects)
    res = FACE_RES if scene.domain == "blocks" else APPLE_RES
    for i in range(n, MAX_OBJECTS):
        _texture(spec, f"_pad{i}", np.zeros((6 * res, res, 3), np.uint8), cube=True)
    if scene.domain == "fruit" and not any(o.kind == "basket" for o in scene.objects):
        _texture(spec, "_pad_basket", np.zeros((WEAVE_RES, WEAVE_RES, 3), np.uint8), cube=False)


def build(scene: SceneSpec) -> BuiltScene:
    """Compile the scene; objects start at their described poses and the arm parked."""
    spec = panda_spec()
    _add_table(spec)
    _add_cameras_and_lights(spec)
    for o in scene.objects:
        {"block": _add_block, "apple": _add_apple, "basket": _add_basket}[o.kind](spec, o)
    _pad_textures(spec, scene)
    model = spec.compile()
    built = BuiltScene(model=model, arm_qadr=np.array([model.joint(j).qposadr[0] for j in ARM_JOINTS]))
    for o in scene.objects:
        bid = model.body(o.id).id
        built.body_id[o.id] = bid
        built.geom_ids[o.id] = [g for g in range(model.ngeom) if model.geom_bodyid[g] == bid]
        if o.kind != "basket":
            j = model.joint(f"{o.id}_joint")
            built.qpos_adr[o.id] = int(j.qposadr[0])
            built.dof_adr[o.id] = int(j.dofadr[0])
    return built


def yaw_of(quat: np.ndarray) -> float:
    """Yaw of a (w, x, y, z) quaternion, assuming the object is upright."""
    w, x, y, z = quat
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
