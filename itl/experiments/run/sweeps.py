"""Sensitivity analysis: one experiment per value of any config field, difference curves, p-values.

``--sweep FIELD=V1,V2,...`` names any field of the protocol's config (dashes or underscores); values
are parsed by the field's type (int, float, str, bool, an ``a-b`` range for a pair of ints).  The
thesis's sweeps are aliases: ``tasks-per-scene``, ``objects``, ``quantifier-prob``.
"""

from __future__ import annotations

import dataclasses
import typing
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import pandas as pd

from itl.errors import ItlError
from itl.experiments.protocols.registry import protocol_of
from itl.experiments.report.io import atomic_write_csv
from itl.experiments.report.plots import difference_curves
from itl.experiments.report.statistics import final_paired_test, paired_test
from itl.experiments.run.executors import Executor
from itl.experiments.run.runner import agent_pairs, run_experiment
from itl.inputs import check_counts

SWEEPS: dict[str, tuple[str, list]] = {
    "tasks-per-scene": ("tasks_per_scene", [1, 2, 3]),
    "objects": ("objects", [(4, 6), (6, 8), (8, 10)]),
    "quantifier-prob": ("quantifier_prob", [0.5, 0.7, 0.9]),
}


def _coerce(field_name: str, kind: Any, text: str) -> Any:
    text = text.strip()
    args = typing.get_args(kind)
    if type(None) in args:  # Optional[X]
        if text.lower() == "none":
            return None
        kind = next(a for a in args if a is not type(None))
        args = typing.get_args(kind)
    try:
        if kind is bool:
            if text.lower() not in ("true", "false", "1", "0", "yes", "no"):
                raise ValueError(text)
            return text.lower() in ("true", "1", "yes")
        if kind in (int, float, str):
            return kind(text)
        if typing.get_origin(kind) is tuple and args == (int, int):
            lo, _, hi = text.partition("-")
            return (int(lo), int(hi or lo))
    except ValueError:
        raise ItlError(f"--sweep {field_name}: {text!r} is not a valid {getattr(kind, '__name__', kind)}") from None
    raise ItlError(f"--sweep: field {field_name!r} ({kind}) cannot be swept from the command line")


def parse_sweep(config_class: type, spec: str) -> tuple[str, str, list]:
    """``NAME`` (an alias) or ``FIELD=V1,V2,...`` -> (sweep name, config field, values)."""
    if "=" not in spec:
        if spec not in SWEEPS:
            raise ItlError(f"unknown sweep {spec!r}; expected one of {', '.join(SWEEPS)} or FIELD=V1,V2,...")
        field_name, values = SWEEPS[spec]
        return spec, field_name, list(values)
    name, _, raw = spec.partition("=")
    field_name = name.strip().replace("-", "_")
    hints = typing.get_type_hints(config_class)
    fields = {f.name for f in dataclasses.fields(config_class)}
    if field_name not in fields or field_name in ("runs", "seed", "agents"):
        sweepable = sorted(fields - {"runs", "seed", "agents"})
        raise ItlError(f"--sweep: {name.strip()!r} is not a sweepable setting; expected one of {', '.join(sweepable)}")
    values = [_coerce(field_name, hints[field_name], v) for v in raw.split(",") if v.strip()]
    if not values:
        raise ItlError(f"--sweep {spec!r}: no values")
    return name.strip(), field_name, values


def setting_label(field_name: str, value: object) -> str:
    if isinstance(value, tuple):
        return f"{field_name}={value[0]}-{value[1]}"
    return f"{field_name}={value}"


def run_sweep(config: Any, sweep: str | tuple[str, Sequence[Any]], out: str | Path, workers: int = 1,
              progress: bool = True, pairs: Sequence[tuple[str, str]] | None = None,
              executor: Executor | None = None) -> pd.DataFrame:
    """The experiment at each setting of ``sweep`` (an alias, ``FIELD=V1,...``, or (field, values));
    writes ``sweep.csv`` and difference curves for each compared pair (default: every pair of agents).

    ``p_value``/``mean_difference`` test the whole curves (pairs = run × task index, as the thesis);
    ``p_value_final``/``final_difference`` only the last task's values, paired by run.  Each row starts
    with the protocol's readings of its setting (e.g. ``a_referent``, ``task_theory``).
    """
    if isinstance(sweep, str):
        name, field_name, values = parse_sweep(type(config), sweep)
    else:
        field_name, values = sweep[0], list(sweep[1])
        name = field_name
    comparisons = agent_pairs(config, pairs)
    if not comparisons:
        raise ItlError("a sweep compares agents: run at least two")
    settings = []
    for value in values:
        try:
            settings.append(replace(config, **{field_name: value}))
        except TypeError as exc:
            raise ItlError(f"--sweep: {exc}") from None
        check_counts(settings[-1])  # every setting within the limits before the first one runs
    out = Path(out)
    by_setting: dict[str, pd.DataFrame] = {}
    rows = []
    for value, setting in zip(values, settings, strict=True):
        label = setting_label(field_name, value)
        results = run_experiment(setting, out / label.replace("=", "_"), workers=workers, progress=progress,
                                 executor=executor)
        by_setting[label] = results
        reading = protocol_of(config).reading(setting)  # per setting: a sweep may be over a reading
        for a, b in comparisons:
            for metric in ("cum_reward", "mean_f1"):
                p, diff = paired_test(results, a, b, metric)
                p_final, gap = final_paired_test(results, a, b, metric)
                rows.append({**reading, "sweep": name, "setting": label, "comparison": f"{a}-{b}", "metric": metric,
                             "p_value": p, "mean_difference": diff, "final_difference": gap, "p_value_final": p_final})
    table = pd.DataFrame(rows)
    atomic_write_csv(out / "sweep.csv", table)
    for i, (a, b) in enumerate(comparisons):
        path = out / ("differences.png" if i == 0 else f"differences_{a}-{b}.png")
        difference_curves(by_setting, path, agent_a=a, agent_b=b, title=f"π_{a} − π_{b}, sweep over {name}")
    return table
