"""Pick and place: a fast kinematic mode and an executed mode in which the Panda really moves.

Kinematic: the picked object is set aside out of view and placed by writing its free joint (no dynamics).
Executed: damped-least-squares IK gives joint targets for a scripted grasp (approach above, descend,
close the fingers, lift, carry, descend, open, retreat, park); the arm's position servos track min-jerk
interpolations of those targets under full physics, and the block is held by friction between the finger
pads.  Both are deterministic (MuJoCo is deterministic for a fixed model and initial state).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np
from itl_sims.errors import ManipulationError
from itl_sims.panda import ARM_JOINTS, NEUTRAL_CLOSING_YAW, NOMINAL_QPOS, PARK_QPOS, PandaKinematics, grasp_rotation
from itl_sims.scene import ObjectSpec, Pose

HOLD_POS = (0.0, 0.60, 0.60)  # where a kinematically held object waits, outside every view's workspace
APPROACH = 0.12  # metres above the grasp point
FINGER_OPEN, FINGER_CLOSED = 0.04, 0.0


@dataclass
class Trace:
    """What an executed move did: simulated seconds and the number of physics steps."""

    sim_time: float = 0.0
    steps: int = 0


def set_object_pose(model: mujoco.MjModel, data: mujoco.MjData, qadr: int, dadr: int, pose: Pose) -> None:
    data.qpos[qadr : qadr + 3] = (pose.x, pose.y, pose.z)
    data.qpos[qadr + 3 : qadr + 7] = pose.quat()
    data.qvel[dadr : dadr + 6] = 0.0


def _min_jerk(s: float) -> float:
    return 10 * s**3 - 15 * s**4 + 6 * s**5


class ArmController:
    """Drives the Panda's position actuators along IK waypoints under physics."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData):
        self.model, self.data = model, data
        self.ik = PandaKinematics(model)
        self.act_arm = np.array([model.actuator(j.removeprefix("robot:")).id for j in ARM_JOINTS])
        self.act_fingers = np.array([model.actuator("r_gripper_finger_joint").id, model.actuator("l_gripper_finger_joint").id])
        self.qadr = self.ik.qadr
        kp = model.actuator_gainprm[self.act_arm, 0]
        self.lead = model.dof_damping[self.ik.dadr] / kp  # seconds of lead per unit joint velocity
        self.trace = Trace()
        self.on_step: Callable[[float], None] | None = None  # called with the simulated time after each physics step
        self.finger = float(data.ctrl[self.act_fingers[0]])  # keep holding what a previous pick grasped

    def q(self) -> np.ndarray:
        return self.data.qpos[self.qadr].copy()

    def _run(self, q_from: np.ndarray, q_to: np.ndarray, duration: float, settle: float = 0.15) -> None:
        """Track a min-jerk joint path, then hold until the arm has converged (or ``settle`` + 1 s passed).

        The servo target leads the desired path by damping * velocity / kp: the model's joints are heavily
        damped, and without this feed-forward the arm lags the path by ~0.4 rad and sweeps into objects."""
        dt = self.model.opt.timestep
        n = max(1, int(duration / dt))
        steps = 0
        for i in range(n):
            u = (i + 1) / n
            s = _min_jerk(u)
            ds = (30 * u**2 - 60 * u**3 + 30 * u**4) / (n * dt)
            self.data.ctrl[self.act_arm] = q_from + s * (q_to - q_from) + self.lead * ds * (q_to - q_from)
            self.data.ctrl[self.act_fingers] = self.finger
            mujoco.mj_step(self.model, self.data)
            steps += 1
            self._tick()
        self.data.ctrl[self.act_arm] = q_to
        for i in range(int((settle + 1.0) / dt)):
            mujoco.mj_step(self.model, self.data)
            steps += 1
            self._tick()
            if i * dt >= settle and np.max(np.abs(self.data.qpos[self.qadr] - q_to)) < 2e-3:
                break
        self.trace.steps += steps
        self.trace.sim_time += steps * dt

    def _tick(self) -> None:
        if self.on_step is not None:
            self.on_step(float(self.data.time))

    def move_joints(self, q_to: np.ndarray, speed: float = 1.0) -> None:
        """Joint-space move with duration from the largest joint displacement (rad/s)."""
        q_from = self.data.ctrl[self.act_arm].copy()
        duration = max(0.4, float(np.max(np.abs(q_to - q_from))) / speed)
        self._run(q_from, q_to, duration)

    def move_line(self, start: np.ndarray, end: np.ndarray, rot: np.ndarray, duration: float, pieces: int = 6) -> None:
        """Straight Cartesian segment of the grip site, as IK solutions at a few points along it."""
        q = self.data.ctrl[self.act_arm].copy()
        for k in range(1, pieces + 1):
            target = start + (end - start) * k / pieces
            q_next = self.ik.solve(target, rot, q, null_gain=0.0)
            self._run(q, q_next, duration / pieces, settle=0.0)
            q = q_next

    def gripper(self, width: float, duration: float = 0.8) -> None:
        self.finger = width
        q = self.data.ctrl[self.act_arm].copy()
        dt = self.model.opt.timestep
        for _ in range(int(duration / dt)):
            self.data.ctrl[self.act_fingers] = width
            mujoco.mj_step(self.model, self.data)
            self._tick()
        self.trace.steps += int(duration / dt)
        self.trace.sim_time += int(duration / dt) * dt
        del q


def grasp_angle(obj: ObjectSpec, neighbours: list[ObjectSpec]) -> float:
    """Closing-axis direction for the fingers: across the short side (rectangles), else the clearest side."""
    yaw = obj.pose.yaw
    if obj.geom == "box" and obj.size[0] > 1.3 * obj.size[1]:
        candidates = [yaw + math.pi / 2]
    elif obj.geom == "box":
        candidates = [yaw, yaw + math.pi / 2]
    else:
        candidates = [k * math.pi / 4 for k in range(4)]

    def clearance(a: float) -> float:
        d = np.array([math.cos(a), math.sin(a)])
        c = np.array([obj.pose.x, obj.pose.y])
        best = 1.0
        for o in neighbours:
            v = np.array([o.pose.x, o.pose.y]) - c
            along = abs(v @ d)
            across = abs(v[0] * d[1] - v[1] * d[0])
            if across < 0.06:  # neighbour lies in the fingers' sweep
                best = min(best, along)
        return best

    def wrap(a: float) -> float:  # the closing axis is symmetric; keep the wrist near its neutral angle
        return (a - NEUTRAL_CLOSING_YAW + math.pi / 2) % math.pi - math.pi / 2 + NEUTRAL_CLOSING_YAW

    return wrap(max(candidates, key=lambda a: (round(clearance(a), 3), -abs(wrap(a) - NEUTRAL_CLOSING_YAW))))


def execute_pick(ctrl: ArmController, obj: ObjectSpec, pose: Pose, neighbours: list[ObjectSpec]) -> float:
    """Grasp ``obj`` (currently at ``pose``) and lift it; returns the closing angle used."""
    angle = grasp_angle(obj.with_pose(pose), neighbours)
    rot = grasp_rotation(angle)
    grasp = np.array([pose.x, pose.y, max(pose.z, 0.018)])
    above = grasp + [0, 0, APPROACH]
    ctrl.gripper(FINGER_OPEN, duration=0.1)
    ctrl.move_joints(np.asarray(NOMINAL_QPOS))
    ctrl.move_joints(ctrl.ik.solve(above, rot, np.asarray(NOMINAL_QPOS)))
    ctrl.move_line(above, grasp, rot, duration=1.0)
    ctrl.gripper(FINGER_CLOSED, duration=0.8)
    ctrl.move_line(grasp, above, rot, duration=1.0)
    return angle


def execute_place(ctrl: ArmController, obj: ObjectSpec, start_pose: Pose, angle: float, target: Pose) -> None:
    """Carry the held object to ``target`` (its yaw offset to the fingers preserved), release, park."""
    rot = grasp_rotation(angle + (target.yaw - start_pose.yaw))
    grip_above_centre = max(start_pose.z, 0.018) - start_pose.z  # as grasped in execute_pick
    place = np.array([target.x, target.y, target.z + grip_above_centre + 0.004])
    above = place + [0, 0, APPROACH]
    ctrl.move_joints(ctrl.ik.solve(above, rot, ctrl.data.ctrl[ctrl.act_arm].copy()))
    ctrl.move_line(above, place, rot, duration=1.0)
    ctrl.gripper(FINGER_OPEN, duration=0.6)
    ctrl.move_line(place, above, rot, duration=0.8)
    ctrl.move_joints(np.asarray(NOMINAL_QPOS))
    ctrl.move_joints(np.asarray(PARK_QPOS[:7]))


def check_grasped(model: mujoco.MjModel, data: mujoco.MjData, obj_id: str, z_before: float) -> None:
    z = float(data.xpos[model.body(obj_id).id][2])
    if z < z_before + 0.5 * APPROACH:
        raise ManipulationError(f"grasp of {obj_id} failed (object did not lift)")
