"""Scene loading: valid scenes build the right model; malformed ones say what and where."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from itl.errors import ArityError, SceneDescriptionError
from itl.logic.model import Model, load_scene, model_from_scene

SMALL = Path(__file__).parent / "data" / "scene_small.json"


def test_small_scene_loads() -> None:
    m = load_scene(SMALL)
    data = json.loads(SMALL.read_text())
    assert m.objects == tuple(data["objects"])
    for obj, labels in data["labels"].items():
        for label in labels:
            assert m.holds(label, (obj,))
    for rel, pairs in data["relations"].items():
        for a, b in pairs:
            assert m.holds(rel, (a, b))
    assert not m.holds("left", ("o2", "o1"))
    assert all(m.holds("object", (o,)) for o in m.objects)
    assert m.signature["left"] == 2 and m.signature["red"] == 1


def test_relations_are_optional() -> None:
    m = model_from_scene({"objects": ["o1"], "labels": {"o1": ["red"]}})
    assert m.true_atoms() == {"red(o1)"}


@pytest.mark.parametrize(
    ("data", "fragment"),
    [
        ([], "JSON object"),
        ({}, "'objects'"),
        ({"objects": []}, "empty scene"),
        ({"objects": "o1"}, "'objects' must be a list"),
        ({"objects": ["o1", "o1"]}, "objects[1]"),
        ({"objects": ["o1", 3]}, "objects[1]"),
        ({"objects": ["x1"]}, "variable"),
        ({"objects": ["o1"], "labels": {"o2": ["red"]}}, "labels['o2']"),
        ({"objects": ["o1"], "labels": {"o1": "red"}}, "labels['o1']"),
        ({"objects": ["o1"], "labels": {"o1": ["red", "bad name"]}}, "labels['o1'][1]"),
        ({"objects": ["o1"], "relations": {"left": [["o1"]]}}, "relations['left'][0]"),
        ({"objects": ["o1"], "relations": {"left": [["o1", "o7"]]}}, "'o7'"),
        ({"objects": ["o1"], "colours": {}}, "colours"),
    ],
)
def test_malformed_scenes(data, fragment: str) -> None:
    with pytest.raises(SceneDescriptionError) as info:
        model_from_scene(data)
    assert fragment in str(info.value)


def test_label_used_as_relation_is_an_arity_clash() -> None:
    with pytest.raises(ArityError, match="left"):
        model_from_scene({"objects": ["o1"], "labels": {"o1": ["left"]}, "relations": {"left": [["o1", "o1"]]}})


def test_bad_json_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "scene.json"
    path.write_text('{"objects": ["o1",]}')
    with pytest.raises(SceneDescriptionError) as info:
        load_scene(path)
    assert "scene.json" in str(info.value) and "line 1" in str(info.value)


def test_from_atoms_round_trips_true_atoms() -> None:
    m = Model.from_atoms(["o1", "o2"], ["red(o1)", "left(o1,o2)"])
    assert m.true_atoms() == {"red(o1)", "left(o1,o2)"}
    with pytest.raises(SceneDescriptionError, match="empty"):
        Model(())
