"""The reference-resolution protocol (thesis §4.4): one run = one task stream seen by every agent.

A run samples its scenes and tasks from ``seed`` and the run index alone, so every agent faces the
identical stream and the same seed reproduces the same CSV.  Rows are tidy: one per run × agent × task.
Each agent plays the stream through one :class:`~itl.interaction.env.ConversationEnv`.

The protocol's readings (docs/method.md, Readings; defaults = the thesis) are config fields, recorded in every
results folder's config.json and printed with the summary: ``a_referent`` (``set``: "Show me a φ."
asks for all satisfiers; ``member``: for one) travels with each task to the teacher, the scoring and
the learner; ``task_theory`` (``stored``: Update(b, Φ(t)) at the start of each task; ``hypothetical``:
Φ(t) only selects the MAP referent) is how every agent reads the instruction.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from itl_sims.concepts import COLOURS, SHAPES, TEXTURES

from itl.analysis.readings import A_REFERENTS, TASK_THEORIES
from itl.belief import DEFAULT_TAU
from itl.errors import ItlError
from itl.experiments.protocols.registry import Protocol, agent_tasks, check_scene_source, register
from itl.experiments.run.config_codec import ConfigCodec
from itl.grounding.fallback import FALLBACK_RULES, SupportFallback, derive_seed
from itl.interaction.agent import PRESETS, Agent
from itl.interaction.env import make_env
from itl.interaction.rollout import Episode, Hook, Turn
from itl.interaction.scenes import WorldFactory, world_factory
from itl.interaction.scoring import cumulative_reward, running_mean
from itl.interaction.tasks import ReferenceTask, Stream, sample_task
from itl.interaction.teacher import SimulatedTeacher, Teacher
from itl.interaction.world import World
from itl.language.messages import Message, render

READING_FIELDS = ("a_referent", "task_theory", "support_fallback")  # the readings this protocol implements (docs/method.md, Readings)
# what a results folder written before a reading existed used (config.json without the field)
PREVIOUS_READING = {"a_referent": "member", "task_theory": "hypothetical", "support_fallback": "first"}

RESULT_COLUMNS = ["run", "agent", "task", "scene", "instruction", "quantifier", "predicted", "truth", "correct",
                  "reward", "f1", "cum_reward", "mean_f1", "vocabulary"]


@dataclass(frozen=True)
class ResolutionConfig(ConfigCodec):
    """The protocol's parameters and their defaults (docs/method.md, Protocols and Readings)."""

    runs: int = 5
    tasks: int = 60
    tasks_per_scene: int = 2
    objects: tuple[int, int] = (6, 8)
    quantifier_prob: float = 0.7
    agents: tuple[str, ...] = ("sem", "base")
    featurizer: str = "default"
    featurizer_dir: str | None = None
    scenes: str = "sim"
    tau: float = DEFAULT_TAU
    seed: int = 0
    priors: dict[str, float] = field(default_factory=dict)
    a_referent: str = "set"  # readings; the thesis's first
    task_theory: str = "stored"
    support_fallback: str = "random"  # reading; "first" = memory order
    feature_noise: float = 0.0  # σ of the seeded Gaussian perception noise (itl.grounding.featurizers.feature_noise)
    relational: float = 0.0  # probability that an instruction's expression carries a PP (itl.interaction.tasks)

    def __post_init__(self) -> None:
        lo, hi = self.objects
        problems = []
        if self.a_referent not in A_REFERENTS:
            problems.append(f"a-referent {self.a_referent!r} is not one of {', '.join(A_REFERENTS)}")
        if self.task_theory not in TASK_THEORIES:
            problems.append(f"task-theory {self.task_theory!r} is not one of {', '.join(TASK_THEORIES)}")
        if self.support_fallback not in FALLBACK_RULES:
            problems.append(f"support fallback {self.support_fallback!r} is not one of {', '.join(FALLBACK_RULES)}")
        if not (isinstance(self.feature_noise, int | float) and math.isfinite(self.feature_noise)
                and self.feature_noise >= 0):
            problems.append(f"feature noise {self.feature_noise!r} must be a non-negative number")
        if self.runs < 1 or self.tasks < 1 or self.tasks_per_scene < 1:
            problems.append("runs, tasks and tasks per scene must be positive")
        if not 1 <= lo <= hi:
            problems.append(f"objects range {lo}-{hi} is empty or not positive")
        if not 0.0 <= self.quantifier_prob <= 1.0:
            problems.append(f"quantifier probability {self.quantifier_prob} is not in [0, 1]")
        if not (isinstance(self.relational, int | float) and 0.0 <= self.relational <= 1.0):
            problems.append(f"relational probability {self.relational!r} is not in [0, 1]")
        unknown = [a for a in self.agents if a not in PRESETS]
        if unknown or not self.agents:
            problems.append(f"unknown agents {unknown}; expected some of {', '.join(PRESETS)}")
        twice = sorted({a for a in self.agents if self.agents.count(a) > 1})
        if twice:
            problems.append(f"agents {', '.join(twice)} named more than once")
        if not isinstance(self.seed, int) or self.seed < 0:
            problems.append(f"seed must be a non-negative integer, got {self.seed}")
        unused = sorted(set(self.priors) - set(COLOURS + SHAPES + TEXTURES))
        if unused:  # a misspelt symbol would otherwise leave its prior at the default, silently
            problems.append(f"priors for {', '.join(unused)}: no task of this protocol uses "
                            f"{'it' if len(unused) == 1 else 'them'} (its symbols: {', '.join(COLOURS + SHAPES + TEXTURES)})")
        if problems:
            raise ItlError("; ".join(problems))

    @classmethod
    def from_dict(cls, d: dict) -> ResolutionConfig:
        d = dict(d)
        for k, v in PREVIOUS_READING.items():  # folders written before the option: what the code did then
            d.setdefault(k, v)
        return super().from_dict(d)

    def reading(self) -> dict[str, str]:
        """The protocol's readings (docs/method.md, Readings) as field → value, e.g. {"a_referent": "set", ...}."""
        return {k: str(getattr(self, k)) for k in READING_FIELDS}


def reading_text(config: ResolutionConfig) -> str:
    """``a-referent=set, task-theory=stored``: the reading a results folder was made with (as CLI options)."""
    return ", ".join(f"{k.replace('_', '-')}={v}" for k, v in config.reading().items())


def make_stream(config: ResolutionConfig, run: int, factory: WorldFactory | None = None, *,
                symbols: Collection[str] | None = None, salt: tuple[int, ...] = (), tasks: int | None = None) -> Stream:
    """Scenes and tasks of run ``run``, determined by (config.seed, run) alone (any config with the
    stream's fields will do).  ``symbols`` restricts the task vocabulary, ``salt`` makes another stream
    of the same run (the dialogue protocol's training stream), ``tasks`` overrides config.tasks."""
    factory = factory or world_factory(config.scenes, config.featurizer, config.featurizer_dir,
                                       feature_noise=config.feature_noise)
    rng = np.random.default_rng([config.seed, run, *salt])
    n_tasks = config.tasks if tasks is None else tasks
    lo, hi = config.objects
    worlds: dict[int, World] = {}
    tasks: list[ReferenceTask] = []
    for scene_id in range(math.ceil(n_tasks / config.tasks_per_scene)):
        n = int(rng.integers(lo, hi + 1))
        world = factory(scene_id, int(rng.integers(2**31 - 1)), n)
        worlds[scene_id] = world
        for _ in range(config.tasks_per_scene):
            if len(tasks) < n_tasks:
                tasks.append(sample_task(world, len(tasks), rng, config.quantifier_prob,
                                         a_referent=config.a_referent, symbols=symbols,
                                         relational=getattr(config, "relational", 0.0)))
    return Stream(worlds, tasks)


def describe_labels(world: World, obj: str) -> list[str]:
    """An object's true labels in the generator's order: texture, colour, shape, then the rest."""
    rank = {p: i for i, p in enumerate(TEXTURES + COLOURS + SHAPES)}
    labels = [p for p, ext in world.model.unary.items() if obj in ext]
    return sorted(labels, key=lambda p: (rank.get(p, len(rank)), p))


def _ids(objects: tuple[str, ...], items: frozenset[str]) -> str:
    return " ".join(sorted(items, key=objects.index))


class ResolutionTrace(Hook):
    """The protocol's trace: each new scene's labels, then every exchange as spoken."""

    def __init__(self, lines: list[str], stream: Stream):
        self.lines, self.stream = lines, stream
        self.rejected = 0

    def on_begin(self, episode: Episode, instruction: Message, info: dict) -> None:
        task = info["task"]
        world = self.stream.worlds[task.scene_id]
        if info["new_scene"]:
            self.lines.append(f"--- scene {task.scene_id}: " + "; ".join(
                f"{o} {' '.join(describe_labels(world, o))}" for o in world.objects))
        self.lines.append(f"Teacher: {render(instruction)}")
        self.rejected = episode.agent.rejected

    def on_turn(self, episode: Episode, turn: Turn) -> None:
        self.lines += [f"Learner: {render(turn.said)}", f"Teacher: {render(turn.reply)}"]
        if turn.ends and episode.agent.rejected > self.rejected:  # only a head-only agent misreads into a contradiction
            self.lines.append(f"(head-only reading: {episode.agent.rejected - self.rejected} of this task's analyses "
                              "contradicted Δ, not stored)")


def run_agent(config: ResolutionConfig, run: int, agent_name: str, stream: Stream,
              on_task: Callable[[], None] | None = None, teacher: Teacher | None = None) -> tuple[list[dict], list[str]]:
    """Play one agent through the stream; returns result rows and trace lines."""
    fallback = SupportFallback(config.support_fallback, derive_seed(config.seed, run))  # same for every agent
    agent = Agent.make(agent_name, tau=config.tau, priors=config.priors, task_theory=config.task_theory,
                       a_referent=config.a_referent, fallback=fallback)
    env = make_env(stream, teacher if teacher is not None else SimulatedTeacher())
    rows: list[dict] = []
    trace = [f"=== run {run} · agent π_{agent_name} · {reading_text(config)}"]
    hooks = [ResolutionTrace(trace, stream)]
    for _ in stream.tasks:
        episode = Episode(agent, env, hooks)
        last = episode.play()[-1]
        task, world = episode.task, stream.worlds[episode.task.scene_id]
        rows.append({"run": run, "agent": agent_name, "task": task.index, "scene": task.scene_id,
                     "instruction": task.text, "quantifier": task.ref.quantifier.symbol,
                     "predicted": _ids(world.objects, frozenset(last.said.pointing)),
                     "truth": _ids(world.objects, last.info["truth"]), "correct": int(last.info["correct"]),
                     "reward": int(last.reward), "f1": last.info["f1"],
                     "vocabulary": len(agent.belief.vocabulary) if agent.belief else 0})
        if on_task:
            on_task()
    cr = cumulative_reward([r["reward"] for r in rows])
    mf = running_mean([r["f1"] for r in rows])
    for r, c, m in zip(rows, cr, mf, strict=True):
        r["cum_reward"], r["mean_f1"] = float(c), float(m)
    return rows, trace


def run_once(config: ResolutionConfig, run: int, factory: WorldFactory | None = None,
             on_task: Callable[[], None] | None = None) -> tuple[pd.DataFrame, str]:
    """All agents on run ``run``'s stream: (results rows, conversation trace text)."""
    stream = make_stream(config, run, factory)
    rows: list[dict] = []
    trace: list[str] = []
    for agent_name in config.agents:
        r, t = run_agent(config, run, agent_name, stream, on_task)
        rows += r
        trace += t + [""]
    return pd.DataFrame(rows, columns=RESULT_COLUMNS), "\n".join(trace)


def _run(config: ResolutionConfig, run: int, trained: object, on_task: Callable[[], None] | None) -> tuple[pd.DataFrame, str]:
    return run_once(config, run, on_task=on_task)



PROTOCOL = register(Protocol(
    name="resolution",
    config=ResolutionConfig,
    columns=tuple(RESULT_COLUMNS),
    run=_run,
    units=agent_tasks,
    preflight=check_scene_source,
    title=lambda c: f"reference resolution: {c.runs} runs × {c.tasks} tasks ({reading_text(c)})",
    reading=ResolutionConfig.reading,
))
