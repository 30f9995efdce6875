"""Progress bars stay silent in a notebook kernel without ipywidgets when progress is off."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# a Python process that looks like a Jupyter kernel to tqdm (ipykernel.zmqshell imported, IPython loaded)
KERNEL_LIKE = """
import sys, types, warnings
import IPython
sys.modules.setdefault("ipykernel.zmqshell", types.ModuleType("ipykernel.zmqshell"))
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    import itl.experiments.run.runner
    from itl.progress import progress_bar, widgets_available
    bar = progress_bar(total=3, disable=True)
    bar.update(3)
    bar.close()
print(type(bar).__module__, widgets_available())
print("|".join(f"{w.category.__name__}: {w.message}" for w in caught if "tqdm" in w.category.__module__))
"""


def test_disabled_bar_in_a_kernel_emits_no_tqdm_warning() -> None:
    proc = subprocess.run([sys.executable, "-c", KERNEL_LIKE], capture_output=True, text=True, cwd=ROOT, check=True)
    module_line, warnings_line = proc.stdout.splitlines()
    assert module_line.split()[0] == "tqdm.std"  # never the widget flavour for a bar that is not shown
    assert warnings_line == "", warnings_line
    assert "TqdmWarning" not in proc.stderr and "IProgress" not in proc.stderr, proc.stderr


def test_shown_bar_outside_a_kernel_is_the_text_bar(capsys) -> None:
    from itl.progress import progress_bar, widgets_available

    assert not widgets_available()  # pytest is no Jupyter kernel
    bar = progress_bar(total=2, desc="x")
    bar.update(2)
    bar.close()
    assert type(bar).__module__ == "tqdm.std"
    assert "2/2" in capsys.readouterr().err
