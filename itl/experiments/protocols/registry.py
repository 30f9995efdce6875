"""The registry of experiment protocols: what the generic runner needs to know about each one.

A protocol declares its config dataclass (validating itself in ``__post_init__``, with ``to_dict`` /
``from_dict`` and at least ``runs``, ``seed`` and ``agents``), its result columns (one tidy row per
run × agent × task, with ``run``, ``agent``, ``task``, ``cum_reward`` and ``mean_f1``), optional extra
per-run tables (``tables``: ``run`` then returns (rows, trace, {name: frame})) and a ``report`` hook
writing protocol-specific outputs after the merge, an optional
train phase run once per run before evaluation, and ``run``, which plays every agent through run
``run`` and returns (rows, trace text).  ``run`` and ``train`` must be importable top-level functions
so that a job can be executed in another process or on another machine.

Protocols register themselves when their module is imported; :func:`get_protocol` imports the
built-in ones on demand (dialogue, rearrangement and fruit will be added to ``BUILTIN``).  ``reading``
names the protocol's interpretive choices (option → value); the runner writes them beside every
statistic, so a stats table says which reading produced it.
"""

from __future__ import annotations

import dataclasses
import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import pandas as pd

from itl.errors import ItlError

BUILTIN: dict[str, str] = {"resolution": "itl.experiments.protocols.resolution", "dialogue": "itl.experiments.protocols.dialogue",
                           "dialogue-train": "itl.experiments.protocols.dialogue",
                           "rearrangement": "itl.experiments.protocols.rearrangement", "fruit": "itl.experiments.protocols.fruit"}

RunFn = Callable[[Any, int, Any, Callable[[], None] | None], tuple[pd.DataFrame, str]]
TrainFn = Callable[[Any, int, Callable[[], None] | None], Any]


@dataclass(frozen=True)
class Protocol:
    """One experiment protocol (see the module docstring)."""

    name: str
    config: type
    columns: tuple[str, ...]
    run: RunFn  # (config, run index, trained state or None, on_task callback) -> (rows, trace)
    units: Callable[[Any], int]  # result rows (agent-tasks) per run: progress units and the completeness check
    train: TrainFn | None = None  # (config, run index, on_task) -> trained state, passed to ``run``
    train_units: Callable[[Any], int] = lambda c: 0  # progress units of the train phase per run (``on_task`` calls)
    preflight: Callable[[Any], None] | None = None  # checks that need no output folder (e.g. featurizer)
    title: Callable[[Any], str] = lambda c: ""
    reading: Callable[[Any], dict[str, str]] = lambda c: {}  # the config's named readings (docs/method.md, Readings)
    tables: tuple[str, ...] = ()  # extra per-run tables ``run`` returns third; merged into out/<name>.csv
    report: Callable[[Any, Any, pd.DataFrame], None] | None = None  # (out, config, results): extra outputs

    def make_config(self, data: dict[str, Any]) -> Any:
        return self.config.from_dict(data)

    def field_names(self) -> list[str]:
        return [f.name for f in dataclasses.fields(self.config)]


def agent_tasks(config: Any) -> int:
    """Progress units of a run, one per agent × task: the ``units`` of the built-in protocols."""
    return config.tasks * len(config.agents)


def check_scene_source(config: Any) -> None:
    """Preflight of the scene-based protocols: a bad scene source or featurizer fails before anything is written."""
    from itl.interaction.scenes import world_factory

    world_factory(config.scenes, config.featurizer, config.featurizer_dir)


_REGISTRY: dict[str, Protocol] = {}


def register(protocol: Protocol) -> Protocol:
    """Add ``protocol`` to the registry (re-registering the same name replaces it)."""
    _REGISTRY[protocol.name] = protocol
    return protocol


def get_protocol(name: str) -> Protocol:
    if name not in _REGISTRY and name in BUILTIN:
        importlib.import_module(BUILTIN[name])
    if name not in _REGISTRY:
        raise ItlError(f"unknown protocol {name!r}; expected one of {', '.join(protocol_names())}")
    return _REGISTRY[name]


def protocol_names() -> list[str]:
    return sorted(set(_REGISTRY) | set(BUILTIN))


def protocol_of(config: Any) -> Protocol:
    """The protocol whose config class ``config`` is an instance of."""
    for name in protocol_names():
        proto = get_protocol(name)
        if isinstance(config, proto.config):
            return proto
    raise ItlError(f"{type(config).__name__} is not the config of a registered protocol")
