"""Finite models: a set of objects plus extensions of unary and binary predicates.

A model is both what the simulator shows the teacher (SCENE.json, with ground-truth labels) and
what the learner enumerates as a possible world.  The world is closed: a ground atom not listed is
false; `object` is true of every object.  Loading validates everything and reports the first
problem as a SceneDescriptionError naming the key and index.  A scene holds at most
:data:`itl.inputs.MAX_SCENE_OBJECTS` objects.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from itl.errors import ArityError, SceneDescriptionError
from itl.inputs import InputError, check_scene_size
from itl.logic.atoms import atom_key
from itl.logic.formula import OBJECT, Atom
from itl.logic.signature import merge_signature
from itl.logic.symbols import is_variable_name

_NAME = re.compile(r"^[a-z][A-Za-z0-9_]*$")
NAME_RULE = "start with a lower-case letter and hold only letters, digits and underscores"
"""Object, label and relation names: ProbLog constants (an upper-case or ``_`` start is a ProbLog variable)."""
SPATIAL_RELATIONS: tuple[str, ...] = ("left", "right", "front", "behind", "above", "below")
"""The spatial relation symbols (one table; sims keeps its geometry keyed by the same names, see
:mod:`itl_sims.relations` for the definitions on the top-down image)."""
MOVE_RELATIONS: tuple[str, ...] = ("left", "right", "front", "behind")
"""The relations a sampled "Move r1 <rel> r2." task uses (left, right, front, behind).
``above`` / ``below`` coincide with ``behind`` / ``front`` on the top-down image; they are not sampled,
so task streams draw from the same four relations as before they existed."""


@dataclass(frozen=True)
class Model:
    """Objects (ordered as in the scene) and predicate extensions; immutable."""

    objects: tuple[str, ...]
    unary: Mapping[str, frozenset[str]] = field(default_factory=dict)
    binary: Mapping[str, frozenset[tuple[str, str]]] = field(default_factory=dict)
    _object_set: frozenset[str] = field(init=False, repr=False, compare=False, default=frozenset())

    def __post_init__(self) -> None:
        if not self.objects:
            raise SceneDescriptionError("empty scene: a model needs at least one object")
        if len(set(self.objects)) != len(self.objects):
            dup = next(o for i, o in enumerate(self.objects) if o in self.objects[:i])
            raise SceneDescriptionError(f"object {dup!r} is listed twice")
        for pred in set(self.unary) & set(self.binary):
            raise ArityError(f"predicate '{pred}' is used both as a property and as a relation")
        if OBJECT in self.binary:
            raise ArityError(f"predicate '{OBJECT}' is unary but is given as a relation")
        object.__setattr__(self, "_object_set", frozenset(self.objects))

    @property
    def signature(self) -> dict[str, int]:
        sig = {p: 1 for p in self.unary}
        sig.update({p: 2 for p in self.binary})
        sig[OBJECT] = 1
        return sig

    def holds(self, pred: str, args: tuple[str, ...]) -> bool:
        """Truth of a ground atom; unknown predicates are false (closed world)."""
        for a in args:
            if a not in self._object_set:
                raise SceneDescriptionError(f"{pred}({', '.join(args)}): {a!r} is not an object of the scene")
        if pred == OBJECT:
            return len(args) == 1
        if len(args) == 1:
            return args[0] in self.unary.get(pred, ())
        if len(args) == 2:
            return (args[0], args[1]) in self.binary.get(pred, ())
        return False

    def true_atoms(self) -> frozenset[str]:
        """Keys (``red(o1)``, ``left(o1,o2)``) of every true atom except `object`."""
        out = {atom_key(p, o) for p, ext in self.unary.items() for o in ext}
        out |= {atom_key(p, a, b) for p, ext in self.binary.items() for a, b in ext}
        return frozenset(out)

    def relation_facts(self, relations: Iterable[str] | None = None) -> dict[str, bool]:
        """Every ground binary atom over the objects for the given relations, with its truth value."""
        rels = sorted(self.binary) if relations is None else list(relations)
        return {atom_key(r, a, b): (a, b) in self.binary.get(r, ()) for r in rels for a in self.objects
                for b in self.objects}

    @classmethod
    def from_atoms(cls, objects: Iterable[str], atoms: Iterable[Atom | str]) -> Model:
        """Build a model from the ground atoms that are true (Atom objects or keys like ``left(o1,o2)``)."""
        unary: dict[str, set[str]] = {}
        binary: dict[str, set[tuple[str, str]]] = {}
        sig: dict[str, int] = {}
        for atom in atoms:
            pred, args = _split(atom)
            if pred == OBJECT:
                continue
            merge_signature(sig, pred, len(args))
            if len(args) == 1:
                unary.setdefault(pred, set()).add(args[0])
            elif len(args) == 2:
                binary.setdefault(pred, set()).add((args[0], args[1]))
            else:
                raise ArityError(f"predicate '{pred}' has {len(args)} arguments; only 1 or 2 are supported")
        return cls(tuple(objects), {p: frozenset(v) for p, v in unary.items()},
                   {p: frozenset(v) for p, v in binary.items()})


def _split(atom: Atom | str) -> tuple[str, tuple[str, ...]]:
    if isinstance(atom, Atom):
        return atom.pred, tuple(t.name for t in atom.args)
    match = re.fullmatch(r"\s*([A-Za-z][A-Za-z0-9_]*)\s*(?:\((.*)\))?\s*", atom)
    if not match:
        raise SceneDescriptionError(f"malformed ground atom {atom!r}")
    args = tuple(a.strip() for a in match.group(2).split(",")) if match.group(2) else ()
    return match.group(1), args


def _require_list(value: Any, where: str) -> list[Any]:
    if not isinstance(value, list):
        raise SceneDescriptionError(f"{where} must be a list, not {type(value).__name__}")
    return value


def _require_name(value: Any, where: str, what: str) -> str:
    if not isinstance(value, str) or not _NAME.match(value):
        raise SceneDescriptionError(f"{where}: {value!r} is not a valid {what} name (names must {NAME_RULE})")
    return value


def _check_box(box: list, where: str) -> None:
    """Image coordinates: finite, non-negative, x0 <= x1 and y0 <= y1 (else every relation test is silently false)."""
    for name, v in zip(("x0", "y0", "x1", "y1"), box, strict=True):
        if isinstance(v, bool) or not math.isfinite(v) or v < 0:
            raise SceneDescriptionError(f"{where}: {name} is {v!r}; coordinates must be finite and non-negative")
    if box[0] > box[2] or box[1] > box[3]:
        raise SceneDescriptionError(f"{where}: {box!r} is not [x0, y0, x1, y1] with x0 <= x1 and y0 <= y1")


def _from_records(data: dict) -> dict:
    """The ``itl scene`` format (``{"domain", "seed", "objects": [{"id", "labels", "bbox", ...}]}``) as the
    logical one: labels from the records, spatial relations from the top-down boxes (as the experiments do)."""
    from itl_sims.relations import holds

    unknown = sorted(set(data) - {"domain", "seed", "objects"})
    if unknown:
        raise SceneDescriptionError(f"unknown scene key {unknown[0]!r} (an itl scene file has domain, seed, objects)")
    ids, labels, boxes = [], {}, {}
    for i, rec in enumerate(data["objects"]):
        if not isinstance(rec, dict) or "id" not in rec:
            raise SceneDescriptionError(f"objects[{i}] must be an object id or an itl scene record with an 'id'")
        ids.append(rec["id"])
        labels[rec["id"]] = rec.get("labels", [])
        box = rec.get("bbox")
        if not (isinstance(box, list) and len(box) == 4 and all(isinstance(v, int | float) for v in box)):
            raise SceneDescriptionError(f"objects[{i}].bbox must be four numbers [x0, y0, x1, y1]")
        _check_box(box, f"objects[{i}] ({rec['id']!r}).bbox")
        boxes[rec["id"]] = box
    if any(not isinstance(o, str) for o in ids):
        raise SceneDescriptionError("objects[].id must be strings")
    relations = {}
    for rel in SPATIAL_RELATIONS + (("inside",) if data.get("domain") == "fruit" else ()):
        pairs = [[a, b] for a in ids for b in ids if a != b and holds(rel, boxes[a], boxes[b])]
        if pairs:
            relations[rel] = pairs
    return {"objects": ids, "labels": labels, "relations": relations}


def model_from_scene(data: Any) -> Model:
    """Validate a parsed SCENE.json object and build its model (see module docstring).

    Also reads the file ``itl scene`` writes (object records with boxes): one scene format for all commands.
    """
    if not isinstance(data, dict):
        raise SceneDescriptionError(f"scene must be a JSON object, not {type(data).__name__}")
    if isinstance(data.get("objects"), list):
        try:  # before the relations over every pair of objects are computed
            check_scene_size(len(data["objects"]))
        except InputError as exc:
            raise SceneDescriptionError(str(exc)) from None
    if isinstance(data.get("objects"), list) and any(isinstance(o, dict) for o in data["objects"]):
        data = _from_records(data)
    unknown = sorted(set(data) - {"objects", "labels", "relations"})
    if unknown:
        raise SceneDescriptionError(f"unknown scene key {unknown[0]!r} (expected objects, labels, relations)")
    if "objects" not in data:
        raise SceneDescriptionError("scene has no 'objects' list")
    objects = _require_list(data["objects"], "'objects'")
    if not objects:
        raise SceneDescriptionError("empty scene: 'objects' is empty")
    seen: set[str] = set()
    for i, obj in enumerate(objects):
        _require_name(obj, f"objects[{i}]", "object")
        if is_variable_name(obj):
            raise SceneDescriptionError(f"objects[{i}]: {obj!r} is spelt like a variable (x, y, z, x1, ...); use e.g. 'o1'")
        if obj in seen:
            raise SceneDescriptionError(f"objects[{i}]: object {obj!r} is listed twice")
        seen.add(obj)

    labels = data.get("labels", {})
    if not isinstance(labels, dict):
        raise SceneDescriptionError(f"'labels' must be an object mapping object ids to label lists, not {type(labels).__name__}")
    unary: dict[str, set[str]] = {}
    for obj, names in labels.items():
        if obj not in seen:
            raise SceneDescriptionError(f"labels[{obj!r}]: {obj!r} is not in 'objects'")
        for i, name in enumerate(_require_list(names, f"labels[{obj!r}]")):
            _require_name(name, f"labels[{obj!r}][{i}]", "predicate")
            if name != OBJECT:
                unary.setdefault(name, set()).add(obj)

    relations = data.get("relations", {})
    if not isinstance(relations, dict):
        raise SceneDescriptionError(f"'relations' must be an object mapping relation names to pairs, not {type(relations).__name__}")
    binary: dict[str, set[tuple[str, str]]] = {}
    for rel, pairs in relations.items():
        _require_name(rel, f"relations[{rel!r}]", "relation")
        if rel in unary or rel == OBJECT:
            raise ArityError(f"relations[{rel!r}]: predicate '{rel}' is also used as a label (unary)")
        ext = binary.setdefault(rel, set())
        for i, pair in enumerate(_require_list(pairs, f"relations[{rel!r}]")):
            where = f"relations[{rel!r}][{i}]"
            if not isinstance(pair, list) or len(pair) != 2:
                raise SceneDescriptionError(f"{where} must be a pair [a, b], not {pair!r}")
            for obj in pair:
                if obj not in seen:
                    raise SceneDescriptionError(f"{where}: {obj!r} is not in 'objects'")
            ext.add((pair[0], pair[1]))
    return Model(tuple(objects), {p: frozenset(v) for p, v in unary.items()},
                 {p: frozenset(v) for p, v in binary.items()})


def load_scene(path: str | Path) -> Model:
    """Read SCENE.json; malformed JSON or content raises SceneDescriptionError naming the file."""
    from itl.inputs import load_json, read_text

    path = Path(path)
    text = read_text(path, "scene")
    try:
        data = load_json(text, f"scene {path}")
    except json.JSONDecodeError as exc:
        raise SceneDescriptionError(f"{path}: invalid JSON at line {exc.lineno}, column {exc.colno}: {exc.msg}") from None
    try:
        return model_from_scene(data)
    except SceneDescriptionError as exc:
        raise SceneDescriptionError(f"{path}: {exc}") from None
    except ArityError as exc:
        raise ArityError(f"{path}: {exc}") from None

