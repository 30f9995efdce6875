"""The fruit protocol (thesis §6.4, Table 6.4): "Put the two granny smiths inside the basket."

Four fixed environments (:data:`ENVIRONMENTS`: seeded layouts, exactly two granny smiths each among
golden delicious, russet, red delicious and bramley apples) are played in every order: one run = one
ordering of the four environments (4! = 24 orderings; ``orderings=6`` keeps the six that start with the
first environment, one reading of the thesis's "6").  The learner's ``granny_smith`` base weight per
apple is the simulated detector score (sims/fruit.py, in [0.4, 0.7]; in E3 and E4 a bramley outscores a
granny smith), questions cost c_point = 0.2, c_ref = 0.6 (realised and in decisions), and a task allows 5
attempts.  Questions are decided as in the rearrangement protocol (``questions="eig"`` by default: π_sem
and π_base ask "Before that, show me r_show." when Q = θ·[I, E[R]] says so; θ from the thesis or a file).  ``table_6_4.csv``
gives cR and mF1 (%) as mean ± 95% CI over the runs' final values, beside the thesis's.  ``basket``:
``grounded`` (the basket grounded by its simulated detector scores 0.95 / 0.05, uncertain like any object)
or ``fixed`` (known: the learner is told which object is the basket, so it is certain in b and never
asked about).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import pandas as pd

from itl.dialogue.costs import Costs
from itl.experiments.protocols.base import (
    BASKET,
    C_POINT,
    C_REF,
    OPTIONAL_READINGS,
    RUNS,
    Setting,
    one_of,
    reading_text,
)
from itl.experiments.protocols.rearrangement import RESULT_COLUMNS, Chapter6Settings, play_stream
from itl.experiments.protocols.registry import Protocol, agent_tasks, register
from itl.experiments.report.findings import METRIC_NAMES, TABLE_6_4
from itl.experiments.report.statistics import mean_ci
from itl.interaction.move_tasks import PutTask
from itl.interaction.tasks import Stream
from itl.interaction.world import World
from itl.language.generator import describe
from itl.language.lexicon import Lexicon
from itl.logic.quantifiers import Quantifier

ENVIRONMENTS: tuple[tuple[int, tuple[str, ...]], ...] = (  # (layout seed, varieties); the basket is added
    (101, ("granny_smith", "granny_smith", "golden_delicious", "russet", "red_delicious")),
    (102, ("granny_smith", "bramley", "granny_smith", "golden_delicious", "red_delicious")),
    (106, ("bramley", "granny_smith", "russet", "golden_delicious", "granny_smith", "red_delicious")),
    (105, ("granny_smith", "bramley", "bramley", "russet", "granny_smith")),
)
FRUIT_COSTS = Costs(point=0.2, ref=0.6)
ORDERINGS = ("all", "6")
READING_FIELDS = ("orderings", "questions", "task_theory", "support_fallback")


def orderings(which: str) -> list[tuple[int, ...]]:
    """Environment orders: all 24 permutations, or the 6 that start with environment 0."""
    perms = list(itertools.permutations(range(len(ENVIRONMENTS))))
    return perms if which == "all" else [p for p in perms if p[0] == 0]


ORDERINGS_SETTING = Setting("orderings", one_of, default="all", choices=ORDERINGS)


def _confusion(s: Setting, value: object, config: object, params: object) -> list[str]:
    from itl.grounding.confusion import check_confusion

    return check_confusion(value)


CONFUSION = Setting("confusion", _confusion, default=0.95)  # itl.grounding.confusion; 0: perception as rendered;
# 0.95 is calibrated to the thesis's one figure, π_corr needing about 3 attempts per task (docs/method.md, Readings)


@dataclass(frozen=True)
class FruitConfig(Chapter6Settings):
    reading_fields: ClassVar[tuple[str, ...]] = READING_FIELDS
    previous_reading: ClassVar[Mapping[str, Any]] = {**OPTIONAL_READINGS, "confusion": 0.0}  # folders from before the readings

    runs: int = RUNS.field(24)  # one per ordering
    orderings: str = ORDERINGS_SETTING.field()
    basket: str = BASKET.field()
    c_point: float = C_POINT.field(FRUIT_COSTS.point)  # the thesis's fruit costs (§6.4)
    c_ref: float = C_REF.field(FRUIT_COSTS.ref)
    confusion: float = CONFUSION.field()

    def optional_readings(self) -> tuple[str, ...]:
        """``confusion`` is a reading only when set (results at 0 read exactly as before it existed)."""
        return super().optional_readings() + (("confusion",) if self.confusion else ())

    @property
    def tasks(self) -> int:
        return len(ENVIRONMENTS)

    def problems(self) -> list[str]:
        n = len(orderings(self.orderings)) if self.orderings in ORDERINGS else None
        return [f"{self.runs} runs but only {n} orderings"] if n is not None and self.runs > n else []


def put_granny_smiths() -> object:
    return describe(Quantifier("the", 2), ["granny_smith"], lexicon=Lexicon.default("fruit")).to_refexpr()


def make_stream(config: FruitConfig, run: int) -> Stream:
    """Run ``run``'s ordering of the four environments, one "Put ..." task each."""
    from itl_sims.env import TabletopEnv

    from itl.interaction.scenes import fruit_world

    lexicon = Lexicon.default("fruit")
    env = TabletopEnv("fruit")
    order = orderings(config.orderings)[run]
    worlds, tasks = {}, []
    for i, e in enumerate(order):
        seed, varieties = ENVIRONMENTS[e]
        worlds[i] = confused(fruit_world(i, seed, varieties, config.featurizer, env=env), config, run, e)
        tasks.append(PutTask.put(i, i, put_granny_smiths(), lexicon, known_landmark=config.basket == "fixed"))
    return Stream(worlds, tasks)


def confused(world: World, config: FruitConfig, run: int, environment: int) -> World:
    """``world`` with its apples' embeddings and detector scores confused by ``config.confusion``
    (:mod:`itl.grounding.confusion`), seeded by (seed, run, environment)."""
    if not config.confusion:
        return world
    from itl_sims.concepts import BASKET

    from itl.grounding.confusion import confuse, confuse_scores

    baskets = world.model.unary.get(BASKET, frozenset())
    apples = [o not in baskets for o in world.objects]
    key = (config.seed, run, environment)
    atoms = [f"granny_smith({o})" for o, a in zip(world.objects, apples, strict=True) if a]
    scores = confuse_scores([world.detector[k] for k in atoms], config.confusion, key)
    return world.perceived(confuse(world.embeddings, apples, config.confusion, key),
                           {**world.detector, **dict(zip(atoms, scores, strict=True))})


def run_once(config: FruitConfig, run: int, on_task: Callable[[], None] | None = None) -> tuple[pd.DataFrame, str]:
    stream = make_stream(config, run)
    order = " ".join(f"E{e + 1}" for e in orderings(config.orderings)[run])
    rows, trace = play_stream(config, run, stream, Costs(config.c_point, config.c_ref), on_task, lexicon=Lexicon.default("fruit"), priors={})
    return pd.DataFrame(rows, columns=RESULT_COLUMNS), f"# ordering {order}\n{trace}"


def _run(config: FruitConfig, run: int, trained: object, on_task: Callable[[], None] | None) -> tuple[pd.DataFrame, str]:
    return run_once(config, run, on_task)


PROTOCOL = register(Protocol(
    name="fruit",
    config=FruitConfig,
    columns=tuple(RESULT_COLUMNS),
    run=_run,
    units=agent_tasks,
    title=lambda c: f"fruit: {c.runs} orderings × {c.tasks} environments ({reading_text(c)})",
    reading=FruitConfig.reading,
))

TABLE_6_4_COLUMNS = ["agent", "metric", "mean", "ci95", "runs", "thesis_mean", "thesis_ci95", "thesis_marked",
                     "finding", "finding_matched", "questions"]
ATTEMPTS = "attempts"  # per task: the corrections received + 1
ABOUT_THREE = (2.5, 3.5)  # the thesis's "on average ... 3 attempts" for π_corr, read as within half an attempt
FINDINGS_6_4 = {"cR": "π_sem's cR highest, its CI apart from the others'",
                "mF1": "mF1 not different: the agents' CIs overlap",
                ATTEMPTS: "calibrated, not a finding: --confusion is set so that π_corr needs about 3 attempts "
                          "per task (2.5-3.5)"}
CALIBRATED = "calibrated"  # finding_matched of a value the protocol was tuned to reach


def _apart(lo_hi: dict[str, tuple[float, float]], agent: str) -> bool | str:
    """cR: π_sem's interval above every other agent's ("" without π_sem or another agent)."""
    if "sem" not in lo_hi or len(lo_hi) < 2:
        return ""
    others = [hi for a, (_, hi) in lo_hi.items() if a != "sem"]
    if agent == "sem":
        return bool(lo_hi["sem"][0] > max(others))
    return bool(lo_hi[agent][1] < lo_hi["sem"][0])


def _overlap(lo_hi: dict[str, tuple[float, float]], agent: str) -> bool | str:
    """mF1: the agent's interval meets every other agent's."""
    lo, hi = lo_hi[agent]
    others = [(a, b) for k, (a, b) in lo_hi.items() if k != agent]
    return bool(all(lo <= b and a <= hi for a, b in others)) if others else ""


def table_6_4(results: pd.DataFrame, questions: str) -> pd.DataFrame:
    """cR and mF1 (%) at the last task and attempts per task, mean ± 95% CI over runs, per agent, beside the
    thesis's values, with the thesis's finding on each row and whether ours matches it."""
    last = results[results["task"] == results["task"].max()]
    per_run_attempts = (results.assign(a=results["attempts"] + 1).groupby(["agent", "run"])["a"].mean())
    thesis = {(v.agent, v.metric): v for v in TABLE_6_4}
    agents = sorted(last["agent"].unique(), key=["corr", "base", "sem"].index if set(
        last["agent"]) <= {"corr", "base", "sem"} else str)
    values: dict[str, dict[str, tuple[float, float, int]]] = {}
    for metric in ("cum_reward", "mean_f1", ATTEMPTS):
        values[metric] = {}
        for agent in agents:
            if metric == ATTEMPTS:
                v = per_run_attempts.loc[agent].to_numpy(dtype=float)
            else:
                v = last[last["agent"] == agent][metric].to_numpy(dtype=float) * (100.0 if metric == "mean_f1" else 1.0)
            mean, half = mean_ci(v)
            values[metric][agent] = (float(mean), float(half), len(v))
    rows = []
    for agent in agents:
        for metric, by_agent in values.items():
            name = METRIC_NAMES.get(metric, metric)
            mean, half, n = by_agent[agent]
            lo_hi = {a: (m - h, m + h) for a, (m, h, _) in by_agent.items()}
            if name == "cR":
                matched = _apart(lo_hi, agent)
            elif name == "mF1":
                matched = _overlap(lo_hi, agent)
            else:
                matched = (CALIBRATED if ABOUT_THREE[0] <= mean <= ABOUT_THREE[1] else False) if agent == "corr" else ""
            t = thesis.get((agent, metric))
            thesis_mean = t.mean if t else (3.0 if (agent, name) == ("corr", ATTEMPTS) else float("nan"))
            rows.append({"agent": agent, "metric": name, "mean": mean, "ci95": half, "runs": n,
                         "thesis_mean": thesis_mean, "thesis_ci95": t.ci if t else float("nan"),
                         "thesis_marked": bool(t.marked) if t else "",
                         "finding": FINDINGS_6_4[name] if matched != "" else "", "finding_matched": matched,
                         "questions": questions})
    return pd.DataFrame(rows, columns=TABLE_6_4_COLUMNS)
