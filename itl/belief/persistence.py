"""Lifelong memory on disk: one JSON document, written atomically, validated on load.

Format (``"format": "itl-belief", "version": 1``)::

    {"format": "itl-belief", "version": 1,
     "config": {"tau": 0.65, "default_prior": 0.5, "priors": {"plain": 0.7},
                "support_fallback": "random", "fallback_seed": 17},
     "vocabulary": ["red", "cube"],
     "memory": {"symbols": [...], "dim": 2, "scene": 0, "past": [entry...], "current": [entry...]},
     "scene": {"objects": [...], "relations": [...], "rules": [{"origin": ..., "text": ...}],
               "delta": [{"source": "...", "formula": <formula tree>}]}}      # optional

an entry being ``{"scene": 0, "object": "o1", "x": [...], "y": [...]}`` (y in vocabulary order).
``support_fallback``/``fallback_seed`` (the tie rule of an empty support set) were added later within
version 1: a file without them was written when the rule was always ``first``, so it loads as ``first``
(seed 0) — replaying its Δ then rebuilds exactly the prototypes it was saved with.  ``new_symbol_label``
(how earlier entries are labelled for a new symbol) is written only when it is not ``prior``: a file without
it was labelled that way, and files of the default reading stay as they were.
Floats are written with ``repr`` (shortest round-trip text), so a load reproduces every bit.

Writes go to a temporary file in the same directory, are flushed and fsync'ed, then ``os.replace``d
over the target (atomic on POSIX and Windows), and the directory is fsync'ed: a crash at any point
leaves either the old file or the new one, never a torn mixture.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any

from itl.belief.config import BeliefConfig
from itl.belief.program import RuleSource
from itl.errors import ItlError
from itl.files import atomic_write_text
from itl.grounding.support import SupportMemory
from itl.logic.formula import (
    FALSE,
    TRUE,
    And,
    Atom,
    Bottom,
    Const,
    Count,
    Formula,
    Iff,
    Implies,
    Not,
    Or,
    Top,
    fold,
)

FORMAT = "itl-belief"
VERSION = 1


class MemoryFileError(ItlError):
    """A memory file that cannot be loaded: not JSON, not an itl memory, or inconsistent content."""

    def __init__(self, path: str | os.PathLike[str], problem: str):
        self.path, self.problem = str(path), problem
        super().__init__(f"{self.path}: {problem}")


# ---- formula trees <-> JSON ---------------------------------------------------------------------------

_TAG = {Top: "true", Bottom: "false", Not: "not", And: "and", Or: "or", Implies: "implies", Iff: "iff", Count: "count"}


def formula_to_json(f: Formula) -> Any:
    """A ground propositional formula as nested lists: ``["and", ...]``, ``["atom", "red", "o1"]``."""
    return fold(f, _node_json)


def _node_json(f: Formula, children: tuple[Any, ...]) -> Any:
    if isinstance(f, Atom):
        return ["atom", f.pred, *[str(t) for t in f.args]]
    tag = _TAG.get(type(f))
    if tag is None:
        raise TypeError(f"cannot save a {type(f).__name__} node: Δ holds ground propositional formulas")
    return [tag, f.op, f.k, *children] if isinstance(f, Count) else [tag, *children]


def formula_from_json(data: Any) -> Formula:
    if not isinstance(data, list) or not data or not isinstance(data[0], str):
        raise ValueError(f"malformed formula node {data!r}")
    tag, rest = data[0], data[1:]
    if tag == "atom":
        if not rest or not all(isinstance(a, str) for a in rest):
            raise ValueError(f"malformed atom {data!r}")
        return Atom(rest[0], tuple(Const(a) for a in rest[1:]))
    if tag == "true" and not rest:
        return TRUE
    if tag == "false" and not rest:
        return FALSE
    if tag == "not" and len(rest) == 1:
        return Not(formula_from_json(rest[0]))
    if tag in ("and", "or"):
        args = tuple(formula_from_json(a) for a in rest)
        return And(args) if tag == "and" else Or(args)
    if tag in ("implies", "iff") and len(rest) == 2:
        left, right = formula_from_json(rest[0]), formula_from_json(rest[1])
        return Implies(left, right) if tag == "implies" else Iff(left, right)
    if tag == "count" and len(rest) >= 2 and isinstance(rest[1], int):
        return Count(tuple(formula_from_json(a) for a in rest[2:]), rest[0], rest[1])
    raise ValueError(f"malformed formula node {data!r}")


# ---- belief <-> document ------------------------------------------------------------------------------

def belief_document(belief: Any, *, scene: bool = True) -> dict[str, Any]:
    cfg = belief.config
    doc: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "config": {"tau": cfg.tau, "default_prior": cfg.default_prior, "priors": dict(cfg.priors),
                   "support_fallback": cfg.support_fallback, "fallback_seed": cfg.fallback_seed,
                   **({} if cfg.new_symbol_label == "prior" else {"new_symbol_label": cfg.new_symbol_label}),
                   **({} if cfg.circuit_order == "components" else {"circuit_order": cfg.circuit_order})},
        "vocabulary": list(belief.vocabulary),
        "memory": belief.memory.to_dict(),
    }
    if scene:
        doc["scene"] = {
            "objects": list(belief.objects),
            "relations": sorted(belief.relations),
            "rules": [{"origin": r.origin, "text": r.text, "name": r.name} for r in belief.rules()],
            "delta": [{"source": src, "formula": formula_to_json(f)} for f, src in belief.delta],
        }
    return doc


def save_belief(belief: Any, path: str | os.PathLike[str], *, scene: bool = True) -> None:
    text = json.dumps(belief_document(belief, scene=scene), indent=1, allow_nan=False)
    atomic_write_text(path, text + "\n")


def read_document(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Parse and check the envelope of a memory file; MemoryFileError names what is wrong."""
    from itl.inputs import MAX_NESTING, InputError, read_bytes

    try:
        raw = read_bytes(path, "memory")
    except InputError as exc:
        raise MemoryFileError(path, str(exc).split(": ", 1)[-1]) from None
    except FileNotFoundError:
        raise MemoryFileError(path, "no such file") from None
    except IsADirectoryError:
        raise MemoryFileError(path, "is a directory, not a memory file") from None
    try:
        from itl.inputs import load_json

        doc = load_json(raw.decode("utf-8"), "memory", MAX_NESTING + 16, parse_constant=_reject_constant)
    except UnicodeDecodeError as exc:
        raise MemoryFileError(path, f"not UTF-8 text (byte {exc.start}); not an itl memory file") from None
    except json.JSONDecodeError as exc:
        raise MemoryFileError(path, f"corrupted or not JSON: {exc.msg} at line {exc.lineno}, column {exc.colno}") from None
    except InputError as exc:
        raise MemoryFileError(path, str(exc).split(": ", 1)[-1]) from None
    except ValueError as exc:
        raise MemoryFileError(path, str(exc)) from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        found = doc.get("format") if isinstance(doc, dict) else type(doc).__name__
        raise MemoryFileError(path, f"not an itl belief memory (expected \"format\": \"{FORMAT}\", found {found!r})")
    if doc.get("version") != VERSION:
        raise MemoryFileError(path, f"unsupported version {doc.get('version')!r} (this itl reads version {VERSION})")
    for key in ("config", "vocabulary", "memory"):
        if key not in doc:
            raise MemoryFileError(path, f"missing key {key!r}")
    return doc


def _list(doc: dict, key: str) -> list:
    value = doc[key]
    if not isinstance(value, list):
        raise ValueError(f"{key!r} must be a list, not {type(value).__name__}")
    return value


def _item(entry: Any, key: str, where: str) -> Any:
    if not isinstance(entry, dict):
        raise ValueError(f"{where} must be an object, not {type(entry).__name__}")
    if key not in entry:
        raise ValueError(f"{where} has no {key!r}")
    return entry[key]


def _string(value: Any, where: str) -> str:
    if not isinstance(value, str):
        raise ValueError(f"{where} must be a string, not {type(value).__name__}")
    return value


def _text(entry: Any, key: str, where: str) -> str:
    return _string(_item(entry, key, where), f"{where}.{key}")


def _name(entry: Any, where: str) -> str | None:
    """A rule block's optional name (files from before named blocks have none)."""
    name = entry.get("name") if isinstance(entry, dict) else None
    return None if name is None else _string(name, f"{where}.name")


def _source(entry: Any, i: int) -> str | None:
    src = _item(entry, "source", f"delta[{i}]")
    return None if src is None else _string(src, f"delta[{i}].source")


def _reject_constant(name: str) -> Any:
    raise ValueError(f"invalid number {name} (NaN/Infinity are not allowed)")


@dataclass(frozen=True)
class SavedScene:
    objects: list[str]
    relations: list[str]
    rules: list[RuleSource]
    delta: list[tuple[Formula, str | None]]


@dataclass(frozen=True)
class SavedBelief:
    """A memory file's content, checked: what :meth:`itl.belief.Belief.load` rebuilds a belief from."""

    config: BeliefConfig
    memory: SupportMemory
    scene: SavedScene | None


def read_belief(path: str | os.PathLike[str]) -> SavedBelief:
    """Read and validate a memory file; MemoryFileError names what is wrong."""
    doc = read_document(path)
    try:
        c = doc["config"]
        if not isinstance(c, dict):
            raise ValueError("'config' must be an object")
        cfg = BeliefConfig(tau=c["tau"], default_prior=c["default_prior"], priors=dict(c.get("priors", {})),
                           support_fallback=c.get("support_fallback", "first"),  # older files: always first
                           fallback_seed=c.get("fallback_seed", 0),
                           new_symbol_label=c.get("new_symbol_label", "prior"),  # older files: the base weight
                           circuit_order=c.get("circuit_order", "components"))
        memory = SupportMemory.from_dict(doc["memory"])
        if list(memory.symbols) != list(doc["vocabulary"]):
            raise ValueError("'vocabulary' does not match the memory's symbols")
    except ItlError as exc:
        raise MemoryFileError(path, str(exc)) from None
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        what = f"missing key {exc}" if isinstance(exc, KeyError) else str(exc)
        raise MemoryFileError(path, f"malformed content: {what}") from None
    if "scene" not in doc:
        return SavedBelief(cfg, memory, None)
    try:
        sc = doc["scene"]
        if not isinstance(sc, dict):
            raise ValueError("'scene' must be an object")
        if list(_list(sc, "objects")) != list(memory.scene_objects):
            raise ValueError("scene objects do not match the memory's current entries")
        saved_rules = [RuleSource(_text(r, "text", f"rules[{i}]"), _text(r, "origin", f"rules[{i}]"),
                                  _name(r, f"rules[{i}]")) for i, r in enumerate(_list(sc, "rules"))]
        delta = [(formula_from_json(_item(d, "formula", f"delta[{i}]")), _source(d, i))
                 for i, d in enumerate(_list(sc, "delta"))]
        rels = [_string(r, f"relations[{i}]") for i, r in enumerate(_list(sc, "relations"))]
        scene = SavedScene(list(sc["objects"]), rels, saved_rules, delta)
    except (KeyError, TypeError, ValueError, AttributeError, RecursionError) as exc:
        what = f"missing key {exc}" if isinstance(exc, KeyError) else str(exc)
        raise MemoryFileError(path, f"malformed scene: {what}") from None
    return SavedBelief(cfg, memory, scene)
