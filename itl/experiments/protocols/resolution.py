"""The reference-resolution protocol (thesis §4.4): one run = one task stream seen by every agent.

A run samples its scenes and tasks from ``seed`` and the run index alone, so every agent faces the
identical stream and the same seed reproduces the same CSV.  Rows are tidy: one per run × agent × task.
Each agent plays the stream through one :class:`~itl.interaction.env.ConversationEnv`.

The protocol's readings (docs/method.md, Readings; defaults = the thesis) are config fields, recorded in every
results folder's config.json and printed with the summary: ``a_referent`` (``set``: "Show me a φ."
asks for all satisfiers; ``member``: for one) travels with each task to the teacher, the scoring and
the learner; ``task_theory`` (``stored``: Update(b, Φ(t)) at the start of each task; ``hypothetical``:
Φ(t) only selects the MAP referent) is how every agent reads the instruction.

F1 is that of the learner's one pointing: it decides once per task, without questions, so its prediction at
the first decision is its final one (the ``f1`` reading of the other protocols, first = final here, needs no
field).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pandas as pd
from itl_sims.concepts import COLOURS, SHAPES, TEXTURES

from itl.belief import DEFAULT_TAU
from itl.experiments.protocols.base import (
    A_REFERENT,
    AGENTS,
    FEATURE_NOISE,
    FEATURIZER,
    FEATURIZER_DIR,
    NEW_SYMBOL_LABEL,
    OBJECTS,
    QUANTIFIER_PROB,
    RELATIONAL,
    RUNS,
    SCENES,
    SEED,
    SUPPORT_FALLBACK,
    SYMBOL_PRIORS,
    TASK_THEORY,
    TASKS,
    TASKS_PER_SCENE,
    TAU,
    ProtocolConfig,
    finish_rows,
    ids,
    reading_text,
)
from itl.experiments.protocols.registry import Protocol, agent_tasks, check_scene_source, register
from itl.grounding.fallback import SupportFallback, derive_seed
from itl.interaction.agent import Agent
from itl.interaction.env import make_env
from itl.interaction.rollout import Episode, Hook, Turn
from itl.interaction.scenes import WorldFactory, world_factory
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
class ResolutionConfig(ProtocolConfig):
    """The protocol's parameters and their defaults (docs/method.md, Protocols and Readings)."""

    reading_fields: ClassVar[tuple[str, ...]] = READING_FIELDS
    previous_reading: ClassVar[Mapping[str, str]] = {**PREVIOUS_READING, "new_symbol_label": "prior"}  # and a later option

    runs: int = RUNS.field()
    tasks: int = TASKS.field()
    tasks_per_scene: int = TASKS_PER_SCENE.field()
    objects: tuple[int, int] = OBJECTS.field()
    quantifier_prob: float = QUANTIFIER_PROB.field()
    agents: tuple[str, ...] = AGENTS.field(("sem", "base"))
    featurizer: str = FEATURIZER.field()
    featurizer_dir: str | None = FEATURIZER_DIR.field()
    scenes: str = SCENES.field()
    tau: float = TAU.field(DEFAULT_TAU)
    seed: int = SEED.field()
    priors: dict[str, float] = SYMBOL_PRIORS.field()
    a_referent: str = A_REFERENT.field()  # readings; the thesis's first
    task_theory: str = TASK_THEORY.field()
    support_fallback: str = SUPPORT_FALLBACK.field()  # reading; "first" = memory order
    feature_noise: float = FEATURE_NOISE.field()  # σ of the seeded Gaussian perception noise (itl.grounding.featurizers.feature_noise)
    relational: float = RELATIONAL.field()  # probability that an instruction's expression carries a PP (itl.interaction.tasks)
    new_symbol_label: str = NEW_SYMBOL_LABEL.field()  # earlier objects' label for a new symbol (itl.belief.config)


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
                       a_referent=config.a_referent, fallback=fallback, new_symbol_label=config.new_symbol_label)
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
                     "predicted": ids(world.objects, frozenset(last.said.pointing)),
                     "truth": ids(world.objects, last.info["truth"]), "correct": int(last.info["correct"]),
                     "reward": int(last.reward), "f1": last.info["f1"],
                     "vocabulary": len(agent.belief.vocabulary) if agent.belief else 0})
        if on_task:
            on_task()
    return finish_rows(rows), trace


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
