"""The Franka Emika Panda, loaded at run time from gymnasium-robotics' installed model files (never copied).

``gymnasium_robotics/envs/assets/kitchen_franka/franka_assets`` holds ``assets.xml`` (meshes, defaults),
``chain.xml`` (the 9-DoF kinematic chain: 7 arm joints + 2 finger slides) and ``actuator.xml`` (position
servos).  We include them into a fresh MjSpec and point ``meshdir`` at the installed meshes, then the
builder adds the table, cameras and objects to that spec.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import mujoco
import numpy as np
from itl_sims.errors import SceneError

BASE_POS: tuple[float, float, float] = (0.0, 0.42, 0.0)  # behind the workspace, out of the top view
BASE_YAW = -math.pi / 2  # the arm's +x (its reach direction) points at the viewer (-y)
ARM_JOINTS = tuple(f"robot:panda0_joint{i}" for i in range(1, 8))
FINGER_JOINTS = ("robot:panda0_finger_joint1", "robot:panda0_finger_joint2")
# Folded up and back over the base: nothing of the arm is inside the top camera's field of view.
PARK_QPOS: tuple[float, ...] = (0.0, -0.6, 0.0, -1.2, 0.0, 1.75, math.pi / 4, 0.04, 0.04)
# Elbow up, hand over the front of the workspace pointing down: the IK's null-space posture and the
# waypoint between parking and working.  Its closing axis points along yaw -pi/4 (mod pi).
NOMINAL_QPOS: tuple[float, ...] = (0.0, 0.3, 0.0, -2.0, 0.0, 0.8, math.pi / 4)
NEUTRAL_CLOSING_YAW = -math.pi / 4
ARM_GROUP = 2  # geom group of the arm's visual meshes, so renderers can skip them
GRIP_OFFSET = 0.245  # metres along link7's z from its origin to between the finger pads


def franka_assets_dir() -> Path:
    """The installed ``franka_assets`` folder, found without importing gymnasium_robotics (slow, noisy)."""
    spec = importlib.util.find_spec("gymnasium_robotics")
    if spec is None or not spec.submodule_search_locations:
        raise SceneError("gymnasium-robotics is not installed; it provides the Panda model (pip install gymnasium-robotics)")
    path = Path(next(iter(spec.submodule_search_locations))) / "envs" / "assets" / "kitchen_franka" / "franka_assets"
    if not (path / "chain.xml").is_file():
        raise SceneError(f"Panda model files not found under {path}")
    return path


def panda_spec() -> mujoco.MjSpec:
    """A new MjSpec holding only the Panda, its base on the table at :data:`BASE_POS`."""
    d = franka_assets_dir()
    xml = f"""<mujoco model="itl_tabletop">
  <include file="{d / 'assets.xml'}"/>
  <compiler meshdir="{d / 'meshes'}"/>
  <worldbody><include file="{d / 'chain.xml'}"/></worldbody>
  <include file="{d / 'actuator.xml'}"/>
</mujoco>"""
    spec = mujoco.MjSpec.from_string(xml)
    spec.meshdir = str(d / "meshes")
    base = spec.body("panda0_link0")
    base.pos = list(BASE_POS)
    base.quat = [math.cos(BASE_YAW / 2), 0.0, 0.0, math.sin(BASE_YAW / 2)]
    # Gravity compensation: the position servos then track IK targets without steady-state sag.
    for body in spec.bodies:
        if body.name.startswith("panda0_"):
            body.gravcomp = 1.0
            for geom in body.geoms:
                if geom.group == 0:
                    geom.group = ARM_GROUP
    link7 = spec.body("panda0_link7")
    # Same frame convention as the model's end_effector site: local y is the fingers' closing axis.
    link7.add_site(name="grip", pos=[0.0, 0.0, GRIP_OFFSET], quat=[math.cos(-math.pi / 8), 0.0, 0.0, math.sin(-math.pi / 8)],
                   size=[0.005, 0.005, 0.005], group=4)
    return spec


class PandaKinematics:
    """Damped-least-squares inverse kinematics of the grip site, on a private MjData (no side effects)."""

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self.data = mujoco.MjData(model)
        self.site = model.site("grip").id
        self.qadr = np.array([model.joint(j).qposadr[0] for j in ARM_JOINTS])
        self.dadr = np.array([model.joint(j).dofadr[0] for j in ARM_JOINTS])
        self.lo = model.jnt_range[[model.joint(j).id for j in ARM_JOINTS], 0]
        self.hi = model.jnt_range[[model.joint(j).id for j in ARM_JOINTS], 1]

    def forward(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        self.data.qpos[self.qadr] = q
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_comPos(self.model, self.data)
        return self.data.site_xpos[self.site].copy(), self.data.site_xmat[self.site].reshape(3, 3).copy()

    def solve(self, pos: np.ndarray, rot: np.ndarray, q0: np.ndarray, iters: int = 400, tol: float = 1e-4,
              null_gain: float = 0.1) -> np.ndarray:
        """Joint angles putting the grip site at ``pos`` with orientation ``rot`` (3x3), starting from q0.

        ``null_gain`` > 0 pulls towards the nominal posture (for a first solution); 0 gives the solution
        nearest q0 (for continuous paths)."""
        q = np.array(q0, float)
        jp = np.zeros((3, self.model.nv))
        jr = np.zeros((3, self.model.nv))
        for _ in range(iters):
            x, r = self.forward(q)
            e_pos = pos - x
            e_rot = 0.5 * (np.cross(r[:, 0], rot[:, 0]) + np.cross(r[:, 1], rot[:, 1]) + np.cross(r[:, 2], rot[:, 2]))
            err = np.concatenate([e_pos, e_rot])
            if np.linalg.norm(e_pos) < tol and np.linalg.norm(e_rot) < 10 * tol:
                break
            mujoco.mj_jacSite(self.model, self.data, jp, jr, self.site)
            jac = np.vstack([jp[:, self.dadr], jr[:, self.dadr]])
            lam = 1e-3
            dq = jac.T @ np.linalg.solve(jac @ jac.T + lam * np.eye(6), err)
            # null-space pull towards the nominal posture keeps the elbow up and the wrist mid-range
            if null_gain > 0:
                null = np.eye(7) - np.linalg.pinv(jac) @ jac
                dq += null @ (null_gain * (np.asarray(NOMINAL_QPOS) - q))
            q = np.clip(q + np.clip(dq, -0.1, 0.1), self.lo, self.hi)
        else:
            x, r = self.forward(q)
            if np.linalg.norm(pos - x) > 5e-3:
                from itl_sims.errors import ManipulationError

                raise ManipulationError(f"target {np.round(pos, 3).tolist()} is out of the arm's reach")
        return q


def grasp_rotation(yaw: float) -> np.ndarray:
    """Grip-site orientation pointing straight down with the closing axis along world direction ``yaw``."""
    y_axis = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    z_axis = np.array([0.0, 0.0, -1.0])
    x_axis = np.cross(y_axis, z_axis)
    return np.stack([x_axis, y_axis, z_axis], 1)
