"""``itl scene``: files written, same seed -> identical scene.json, bad arguments -> one-line error."""

from __future__ import annotations

import json

import pytest

from itl.cli import main


def test_scene_writes_files_and_is_deterministic(tmp_path, capsys):
    for name in ("a", "b"):
        assert main(["scene", "--domain", "blocks", "--objects", "5", "--seed", "3", "--out", str(tmp_path / name)]) == 0
    a, b = (tmp_path / "a" / "scene.json").read_text(), (tmp_path / "b" / "scene.json").read_text()
    assert a == b
    objs = json.loads(a)["objects"]
    assert len(objs) == 5 and all(len(o["labels"]) == 3 and len(o["bbox"]) == 4 for o in objs)
    assert (tmp_path / "a" / "scene.png").stat().st_size > 1000
    assert sorted(p.name for p in (tmp_path / "a" / "patches").iterdir()) == [f"o{i}.png" for i in range(1, 6)]


def test_fruit_scene_lists_basket(tmp_path):
    assert main(["scene", "--domain", "fruit", "--seed", "1", "--out", str(tmp_path), "--view", "bird"]) == 0
    objs = json.loads((tmp_path / "scene.json").read_text())["objects"]
    assert [o["id"] for o in objs if o["labels"] == ["basket"]] == ["basket"]


@pytest.mark.parametrize("argv", [["--objects", "33"], ["--objects", "2"], ["--seed", "-1"]])
def test_bad_arguments_one_line_error(tmp_path, capsys, argv):
    args = ["scene", "--seed", "1", "--out", str(tmp_path / "x"), *argv]
    assert main(args) == 1
    err = capsys.readouterr().err.strip()
    assert err.startswith("itl scene: error:") and "\n" not in err
