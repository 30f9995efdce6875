"""Test-wide settings: offscreen MuJoCo, hypothesis without wall-clock deadlines, and a standard input.

Under CI (``CI=true``) hypothesis is derandomized so that a run is reproducible; locally every run
draws new examples.

A process started with no standard input (fd 0 closed, as CI and cron start it) has
``sys.__stdin__ = None``; pytest's stand-in for stdin then fails every ``.encoding`` lookup, which
IPython's import makes (the notebook tests import it).  The suite reads nothing from stdin, so an
empty one is given instead.
"""

import os
import sys

from hypothesis import HealthCheck, settings

os.environ.setdefault("MUJOCO_GL", "egl")
if sys.__stdin__ is None:
    sys.__stdin__ = open(os.devnull)  # noqa: SIM115 -- lives as long as the test process

settings.register_profile("local", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("ci", deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("ci" if os.environ.get("CI") == "true" else "local")
