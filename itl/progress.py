"""Progress bars: tqdm's widget bar in a Jupyter kernel that has ipywidgets, its text bar everywhere else.

``tqdm.auto`` picks the flavour at import time and, in a kernel without ipywidgets, prints a red
"TqdmWarning: IProgress not found" into the notebook, even when every bar is disabled.  Choosing per
bar, and the widget flavour only for a bar that is shown and can be drawn, keeps notebooks quiet.
"""

from __future__ import annotations

import sys
from importlib.util import find_spec
from typing import Any

from tqdm.std import tqdm as text_bar


def widgets_available() -> bool:
    """True in a Jupyter kernel (the test tqdm itself uses) that can import ipywidgets."""
    return "ipykernel.zmqshell" in sys.modules and find_spec("ipywidgets") is not None


def progress_bar(*, disable: bool = False, **kwargs: Any) -> text_bar:
    """A tqdm bar (keyword arguments as :class:`tqdm.tqdm`); a disabled bar is always the silent text one."""
    if not disable and widgets_available():
        from tqdm.notebook import tqdm as widget_bar

        return widget_bar(disable=disable, **kwargs)
    return text_bar(disable=disable, **kwargs)
