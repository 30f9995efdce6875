"""MuJoCo tabletop simulation for the learner: blocks and fruit scenes, rendering, patches, manipulation.

Scene *description* (:mod:`itl_sims.blocks`, :mod:`itl_sims.fruit`: a seeded :class:`~itl_sims.scene.SceneSpec` of object
records) is kept apart from *physics* (:mod:`itl_sims.builder` turns a spec into an ``MjModel``), as in dm_control.
The Gymnasium-style entry point is :class:`itl_sims.env.TabletopEnv`.

Offscreen rendering needs a GL backend; MuJoCo reads ``MUJOCO_GL`` when it is first imported, so we pick EGL
here unless the user chose one.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
