"""Lifelong memory on disk: round trip, atomic writes, clear errors on bad files."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from itl.belief import Belief, MemoryFileError
from itl.belief import persistence as pers
from itl.logic.formula import And, Atom, Const, Count, Not

X = [[1.0, 0.1], [0.2, 1.0], [0.9, 0.3]]


def atom(p: str, o: str) -> Atom:
    return Atom(p, (Const(o),))


def trained() -> Belief:
    b = Belief(["o1", "o2", "o3"], X, tau=0.7, priors={"dotted": 0.3})
    b.update(And((atom("red", "o1"), Not(atom("red", "o2")))), source="the red one")
    b.new_scene(["o4", "o5"], [[0.8, 0.2], [0.1, 0.9]], relations=["left(o4,o5)"])
    b.update(Count((atom("cube", "o4"), atom("cube", "o5")), "==", 1), source="the one cube")
    return b


def predictions(b: Belief) -> tuple:
    return (b.vocabulary, b.labels(), b.grounded_weights, b.marginals(), b.marginals("base"),
            b.map_assignment(), b.entropy(), b.program(resolved=True))


def test_save_load_gives_identical_predictions(tmp_path) -> None:
    b = trained()
    path = tmp_path / "memory.json"
    b.save(path)
    loaded = Belief.load(path)
    assert predictions(loaded) == predictions(b)
    assert loaded.memory.same_as(b.memory) and loaded.config == b.config
    # continue the lifelong memory in a new scene: same as continuing the original
    new = ([f"n{i}" for i in range(3)], [[0.5, 0.5], [1.0, 0.0], [0.0, 1.0]])
    cont = Belief.load(path, *new)
    b.new_scene(*new)
    assert predictions(cont) == predictions(b)


def test_file_is_open_json(tmp_path) -> None:
    path = tmp_path / "m.json"
    trained().save(path, scene=False)
    doc = json.loads(path.read_text())
    assert doc["format"] == "itl-belief" and doc["version"] == 1
    assert doc["vocabulary"] == ["red", "cube"] and doc["config"]["priors"] == {"dotted": 0.3}  # exact: a configured prior read back
    assert "scene" not in doc
    with pytest.raises(MemoryFileError, match="holds no scene"):
        Belief.load(path)


@pytest.mark.parametrize("where", ["dump", "fsync", "replace"])
def test_interrupted_save_leaves_old_file_loadable(tmp_path, monkeypatch, where) -> None:
    path = tmp_path / "memory.json"
    old = trained()
    old.save(path)
    old_bytes = path.read_bytes()
    newer = trained()
    newer.update(atom("cube", "o4"), source="more")

    def crash(*_a, **_k):
        raise OSError("simulated crash")

    if where == "dump":
        real = pers.json.dumps
        monkeypatch.setattr(pers.json, "dumps", lambda *a, **k: real(*a, **k)[:50] + crash())
    elif where == "fsync":
        monkeypatch.setattr(pers.os, "fsync", crash)
    else:
        monkeypatch.setattr(pers.os, "replace", crash)
    with pytest.raises(OSError, match="simulated"):
        newer.save(path)
    monkeypatch.undo()
    assert path.read_bytes() == old_bytes  # exact: the file a failed save must leave untouched
    assert predictions(Belief.load(path)) == predictions(old)
    assert [p.name for p in tmp_path.iterdir()] == ["memory.json"]  # no temp file left behind


@pytest.mark.parametrize("content, problem", [
    (b'{"format": "itl-belief", "version": 1, "config": {', "corrupted or not JSON"),
    (b"\xff\xfe\x00garbage", "not UTF-8"),
    (b'{"name": "a package.json"}', "not an itl belief memory"),
    (b"[1, 2, 3]", "not an itl belief memory"),
    (b'{"format": "itl-belief", "version": 99}', "unsupported version"),
    (b'{"format": "itl-belief", "version": 1, "config": {}, "vocabulary": [], "memory": {}}', "malformed content"),
])
def test_corrupted_or_foreign_file_fails_clearly(tmp_path, content, problem) -> None:
    path = tmp_path / "bad.json"
    path.write_bytes(content)
    with pytest.raises(MemoryFileError, match=problem) as info:
        Belief.load(path)
    assert str(path) in str(info.value)


def test_tampered_content_is_rejected(tmp_path) -> None:
    path = tmp_path / "m.json"
    trained().save(path)
    doc = json.loads(path.read_text())
    doc["memory"]["past"][0]["x"] = [0.0, 0.0]
    path.write_text(json.dumps(doc))
    with pytest.raises(MemoryFileError, match="zero embedding"):
        Belief.load(path)
    doc["memory"]["past"][0]["x"] = [1.0]
    path.write_text(json.dumps(doc))
    with pytest.raises(MemoryFileError, match="expected 2"):
        Belief.load(path)
    path.write_text(json.dumps(doc).replace("1.0", "NaN", 1))
    with pytest.raises(MemoryFileError):
        Belief.load(path)


def test_missing_file(tmp_path) -> None:
    with pytest.raises(MemoryFileError, match="no such file"):
        Belief.load(tmp_path / "nope.json")


def test_floats_round_trip_bit_exactly(tmp_path) -> None:
    rng = np.random.default_rng(0)
    b = Belief(["o1", "o2"], rng.normal(size=(2, 5)))
    b.update(atom("red", "o1"))
    path = tmp_path / "m.json"
    b.save(path)
    assert np.array_equal(Belief.load(path).embeddings, b.embeddings)
    assert os.path.getsize(path) > 0
