"""The JSON form of a protocol's config dataclass: what ``config.json`` holds and resumes compare.

JSON has no tuples, so ``to_dict`` writes every tuple (agents, the objects range, θ values) as a list and
``from_dict`` turns the fields annotated as tuples back into tuples; comparing a folder's config with the
current one then compares like with like.  One mixin for every protocol instead of one hand-written pair
of methods each.
"""

from __future__ import annotations

from dataclasses import asdict, fields
from typing import Any, TypeVar

T = TypeVar("T", bound="ConfigCodec")


def _lists(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _lists(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_lists(v) for v in value]
    return value


class ConfigCodec:
    """``to_dict`` / ``from_dict`` for a (frozen) config dataclass."""

    __slots__ = ()

    def to_dict(self) -> dict:
        return _lists(asdict(self))  # type: ignore[call-overload]

    @classmethod
    def from_dict(cls: type[T], d: dict) -> T:
        d = dict(d)
        for f in fields(cls):  # type: ignore[arg-type]
            if str(f.type).startswith("tuple") and isinstance(d.get(f.name), list):
                d[f.name] = tuple(d[f.name])
        return cls(**d)
