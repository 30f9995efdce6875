"""Offscreen rendering with one GL context per process.

``mujoco.Renderer`` creates a GL context per instance (~0.5 s) and uploads every mesh (the Panda's are
~136k faces) into a new ``MjrContext``; scenes are rebuilt at every reset, so we keep one GL context and
reuse an ``MjrContext`` between models with the same meshes and texture layout, re-uploading only the
(procedural) textures with ``mjr_uploadTexture``.
"""

from __future__ import annotations

import os

import mujoco
import numpy as np
from itl_sims.panda import ARM_GROUP
from itl_sims.scene import IMAGE_SIZE

VIEWS = ("top", "side", "bird")
_GL: mujoco.GLContext | None = None
_GL_SIZE = (1280, 960)
_CONTEXTS: dict[tuple, mujoco.MjrContext] = {}
_MAX_CONTEXTS = 12


def _signature(m: mujoco.MjModel) -> tuple:
    """What an MjrContext depends on besides texture contents."""
    g, q = m.vis.global_, m.vis.quality
    return (m.nmesh, tuple(m.mesh_vertnum), tuple(m.mesh_facenum), tuple(m.tex_type), tuple(m.tex_width),
            tuple(m.tex_height), tuple(m.tex_nchannel), m.nhfield, m.nskin, m.nflex, g.offwidth, g.offheight,
            q.offsamples, q.shadowsize)


def _context(model: mujoco.MjModel) -> mujoco.MjrContext:
    key = _signature(model)
    con = _CONTEXTS.get(key)
    if con is None:
        if len(_CONTEXTS) >= _MAX_CONTEXTS:
            _CONTEXTS.pop(next(iter(_CONTEXTS))).free()
        con = _CONTEXTS[key] = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150)
    else:
        for i in range(model.ntex):
            mujoco.mjr_uploadTexture(model, con, i)
    return con


def _gl() -> mujoco.GLContext:
    global _GL
    if _GL is None:
        # sims/__init__ sets MUJOCO_GL=egl, but if mujoco was imported first it picked its default backend
        if os.environ.get("MUJOCO_GL", "egl").lower() == "egl":
            from mujoco.egl import GLContext
        else:
            GLContext = mujoco.GLContext
        _GL = GLContext(*_GL_SIZE)
    _GL.make_current()
    return _GL


class SceneRenderer:
    """Renders RGB images and segmentation (body id per pixel) from the model's named cameras."""

    def __init__(self, model: mujoco.MjModel, image_size: tuple[int, int] = IMAGE_SIZE):
        self.model = model
        self.height, self.width = image_size
        if self.width > model.vis.global_.offwidth or self.height > model.vis.global_.offheight:
            raise ValueError(f"image size {image_size} exceeds the model's offscreen buffer")
        _gl()
        self._con = _context(model)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._con)
        self._scn = mujoco.MjvScene(model, maxgeom=2000)
        self._opt = mujoco.MjvOption()
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._rect = mujoco.MjrRect(0, 0, self.width, self.height)

    def _draw(self, data: mujoco.MjData, view: str, segment: bool, show_arm: bool = True) -> np.ndarray:
        cam_id = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, view)
        if cam_id < 0:
            raise ValueError(f"unknown view {view!r}; expected one of {', '.join(VIEWS)}")
        _gl()
        self._cam.fixedcamid = cam_id
        self._opt.geomgroup[ARM_GROUP] = show_arm
        mujoco.mjv_updateScene(self.model, data, self._opt, None, self._cam, mujoco.mjtCatBit.mjCAT_ALL, self._scn)
        # the overhead light's shadows fall under the objects in the top view; skipping them is 3x faster
        self._scn.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = view != "top"
        self._scn.flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = segment
        self._scn.flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = segment
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._con)
        mujoco.mjr_render(self._rect, self._scn, self._con)
        img = np.empty((self.height, self.width, 3), np.uint8)
        mujoco.mjr_readPixels(img, None, self._rect, self._con)
        return np.flipud(img)

    def render(self, data: mujoco.MjData, view: str = "top", show_arm: bool = True) -> np.ndarray:
        """RGB image (H, W, 3) uint8.  ``show_arm=False`` skips the arm's meshes (5x faster in software GL);
        the env uses it for the top view while the arm is parked, where it is out of view anyway."""
        return np.ascontiguousarray(self._draw(data, view, segment=False, show_arm=show_arm))

    def segmentation(self, data: mujoco.MjData, view: str = "top") -> np.ndarray:
        """Body id per pixel (H, W) int, -1 where nothing (sky) is seen."""
        img = self._draw(data, view, segment=True).astype(np.int64)
        seg = img[..., 0] + (img[..., 1] << 8) + (img[..., 2] << 16) - 1
        out = np.full(seg.shape, -1, np.int64)
        valid = (seg >= 0) & (seg < self._scn.ngeom)
        lut = np.array([self._scn.geoms[i].objid if self._scn.geoms[i].objtype == mujoco.mjtObj.mjOBJ_GEOM else -1
                        for i in range(self._scn.ngeom)], np.int64)
        geom = np.where(valid, lut[np.clip(seg, 0, max(self._scn.ngeom - 1, 0))], -1)
        out[geom >= 0] = self.model.geom_bodyid[geom[geom >= 0]]
        return out

    def close(self) -> None:
        """Contexts are cached for the next scene; nothing to free per renderer."""
        self._con = None
