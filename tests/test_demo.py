"""``itl demo``: its default stream shows π_sem and π_base answering differently; a bad --out fails first."""

from __future__ import annotations

import pandas as pd
import pytest

from itl.cli import demo_cmd, main
from itl.experiments.protocols import resolution
from itl.files import check_output_folder

PREFIX = 5  # the default stream's first tasks: the first difference is within them, and they run in seconds


def test_default_stream_prefix_is_the_default_streams_start():
    """A shorter --tasks plays the first tasks of the default stream, so the test below speaks for the default.

    The order of the stream's random draws does not depend on the scene source; synthetic scenes keep it fast."""
    full = resolution.make_stream(demo_cmd.demo_config(scenes="synthetic"), 0)
    short = resolution.make_stream(demo_cmd.demo_config(tasks=PREFIX, scenes="synthetic"), 0)
    assert len(full.tasks) == demo_cmd.DEMO_TASKS
    assert [t.text for t in short.tasks] == [t.text for t in full.tasks[:PREFIX]]
    assert [t.satisfiers for t in short.tasks] == [t.satisfiers for t in full.tasks[:PREFIX]]


def test_demo_agents_differ_and_the_output_marks_it(tmp_path, capsys):
    assert main(["demo", "--tasks", str(PREFIX), "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    results = pd.read_csv(tmp_path / "results.csv", keep_default_na=False)
    answers = results.pivot(index="task", columns="agent", values="predicted")
    differ = [t for t in answers.index if answers.loc[t, "sem"] != answers.loc[t, "base"]]
    assert differ, "π_sem and π_base answer every task of the demo's default stream alike"
    table = [line for line in printed.splitlines() if line[:4].strip().isdigit()]
    assert len(table) == PREFIX
    marked = [int(line[:4]) - 1 for line in table if line.endswith("≠")]
    assert marked == differ
    assert f"the answers differ on {len(differ)} of {PREFIX} tasks" in printed
    assert printed.rstrip().splitlines()[-1] == demo_cmd.NEXT_STEPS
    for name in ("curves.png", "referents.png", "traces.txt", "summary.txt"):
        assert (tmp_path / name).stat().st_size > 0


@pytest.mark.parametrize("out", ["/proc/itl-demo-test", "file/sub", "file"])
def test_unwritable_out_fails_before_any_work(tmp_path, capsys, monkeypatch, out):
    (tmp_path / "file").write_text("x")
    calls: list[object] = []
    monkeypatch.setattr(resolution, "make_stream", lambda *a, **k: calls.append(a) or pytest.fail("work started"))
    target = out if out.startswith("/") else str(tmp_path / out)
    assert main(["demo", "--out", target]) == 1
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"itl demo: error: --out {target}:") and "\n" not in err
    assert calls == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_check_output_folder_removes_what_it_created_on_failure(tmp_path, monkeypatch):
    import itl.files

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(itl.files.tempfile, "mkstemp", refuse)
    with pytest.raises(itl.files.ItlError, match="cannot write there"):
        check_output_folder(tmp_path / "a" / "b")
    assert list(tmp_path.iterdir()) == []
    monkeypatch.undo()
    assert check_output_folder(tmp_path / "a" / "b") == tmp_path / "a" / "b"
    assert list((tmp_path / "a" / "b").iterdir()) == []
