"""Whether the chat shows pictures inline: only inside a Jupyter kernel, and never by importing IPython
to ask (its import fails in a process started without standard input, as CI and cron start them)."""

from __future__ import annotations

import subprocess
import sys
import types

from itl.chat.stage import in_notebook


def test_a_kernel_is_recognised_by_its_loaded_ipython(monkeypatch) -> None:
    fake = types.ModuleType("IPython")
    fake.get_ipython = lambda: types.SimpleNamespace(kernel=object())  # what ipykernel's shell carries
    monkeypatch.setitem(sys.modules, "IPython", fake)
    assert in_notebook()
    fake.get_ipython = lambda: types.SimpleNamespace()  # a terminal IPython: no kernel
    assert not in_notebook()
    fake.get_ipython = lambda: None  # IPython imported by some library, no shell running
    assert not in_notebook()
    monkeypatch.delitem(sys.modules, "IPython")
    assert not in_notebook()


def test_a_session_starts_in_a_process_without_standard_input(tmp_path) -> None:
    code = ("import sys; from itl.chat import Session; s = Session(out=sys.argv[1]); "
            "print('IPython' in sys.modules, s.stage.display)")
    proc = subprocess.run([sys.executable, "-c", code, str(tmp_path)], stdin=subprocess.DEVNULL,
                          capture_output=True, text=True, timeout=300, close_fds=True,
                          preexec_fn=lambda: __import__("os").close(0))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split()[-2:] == ["False", "False"]
