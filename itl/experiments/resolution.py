"""The reference-resolution experiment (thesis §4.4): one run = one task stream seen by every agent.

A run samples its scenes and tasks from ``seed`` and the run index alone, so every agent faces the
identical stream and the same seed reproduces the same CSV.  Rows are tidy: one per run × agent × task.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import numpy as np
import pandas as pd

from itl.agents.reference import AGENT_KINDS, ReferenceAgent
from itl.errors import ItlError
from itl.experiments.metrics import cumulative_reward, running_mean, set_f1
from itl.experiments.scenes import COLOURS, SHAPES, TEXTURES, WorldFactory, world_factory
from itl.language.messages import Correct, render
from itl.tasks.reference import ReferenceTask, sample_task
from itl.teacher import Teacher
from itl.world import World

RESULT_COLUMNS = ["run", "agent", "task", "scene", "instruction", "quantifier", "predicted", "truth", "correct",
                  "reward", "f1", "cum_reward", "mean_f1", "vocabulary"]


@dataclass(frozen=True)
class ResolutionConfig:
    """The protocol's parameters (DESIGN §9/§11 defaults)."""

    runs: int = 5
    tasks: int = 60
    tasks_per_scene: int = 2
    objects: tuple[int, int] = (6, 8)
    quantifier_prob: float = 0.7
    agents: tuple[str, ...] = ("sem", "base")
    featurizer: str = "default"
    featurizer_dir: str | None = None
    scenes: str = "sim"
    tau: float = 0.65
    seed: int = 0
    priors: dict[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        lo, hi = self.objects
        problems = []
        if self.runs < 1 or self.tasks < 1 or self.tasks_per_scene < 1:
            problems.append("runs, tasks and tasks per scene must be positive")
        if not 1 <= lo <= hi:
            problems.append(f"objects range {lo}-{hi} is empty or not positive")
        if not 0.0 <= self.quantifier_prob <= 1.0:
            problems.append(f"quantifier probability {self.quantifier_prob} is not in [0, 1]")
        unknown = [a for a in self.agents if a not in AGENT_KINDS]
        if unknown or not self.agents:
            problems.append(f"unknown agents {unknown}; expected some of {', '.join(AGENT_KINDS)}")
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

    def to_dict(self) -> dict:
        d = asdict(self)
        d["objects"] = list(self.objects)
        d["agents"] = list(self.agents)
        return d

    @classmethod
    def from_dict(cls, d: dict) -> ResolutionConfig:
        d = dict(d)
        d["objects"] = tuple(d["objects"])
        d["agents"] = tuple(d["agents"])
        return cls(**d)


@dataclass(frozen=True)
class Stream:
    """The scenes and tasks of one run, shared by all agents."""

    worlds: dict[int, World]
    tasks: list[ReferenceTask]


def make_stream(config: ResolutionConfig, run: int, factory: WorldFactory | None = None) -> Stream:
    """Scenes and tasks of run ``run``, determined by (config.seed, run) alone."""
    factory = factory or world_factory(config.scenes, config.featurizer, config.featurizer_dir)
    rng = np.random.default_rng([config.seed, run])
    lo, hi = config.objects
    worlds: dict[int, World] = {}
    tasks: list[ReferenceTask] = []
    for scene_id in range(math.ceil(config.tasks / config.tasks_per_scene)):
        n = int(rng.integers(lo, hi + 1))
        world = factory(scene_id, int(rng.integers(2**31 - 1)), n)
        worlds[scene_id] = world
        for _ in range(config.tasks_per_scene):
            if len(tasks) < config.tasks:
                tasks.append(sample_task(world, len(tasks), rng, config.quantifier_prob))
    return Stream(worlds, tasks)


def describe_labels(world: World, obj: str) -> list[str]:
    """An object's true labels in the generator's order: texture, colour, shape, then the rest."""
    rank = {p: i for i, p in enumerate(TEXTURES + COLOURS + SHAPES)}
    labels = [p for p, ext in world.model.unary.items() if obj in ext]
    return sorted(labels, key=lambda p: (rank.get(p, len(rank)), p))


def _ids(objects: tuple[str, ...], items: frozenset[str]) -> str:
    return " ".join(sorted(items, key=objects.index))


def run_agent(config: ResolutionConfig, run: int, agent_name: str, stream: Stream,
              on_task: Callable[[], None] | None = None) -> tuple[list[dict], list[str]]:
    """Play one agent through the stream; returns result rows and trace lines."""
    agent = ReferenceAgent.make(agent_name, tau=config.tau, priors=config.priors)
    rows: list[dict] = []
    trace = [f"=== run {run} · agent π_{agent_name}"]
    scene = None
    for task in stream.tasks:
        world = stream.worlds[task.scene_id]
        if task.scene_id != scene:
            scene = task.scene_id
            agent.start_scene(world)
            trace.append(f"--- scene {scene}: " + "; ".join(
                f"{o} {' '.join(describe_labels(world, o))}" for o in world.objects))
        teacher = Teacher(world.model)
        answer = agent.answer(task.ref)
        pointed = frozenset(answer.pointing)
        feedback = teacher.feedback(task.ref, pointed)
        correct = isinstance(feedback, Correct)
        trace += [f"Teacher: {task.text}", f"Learner: {render(answer)}", f"Teacher: {render(feedback)}"]
        agent.observe(task.ref, answer.pointing, feedback, source=task.text)
        if task.ref.quantifier.kind == "a":
            f1 = 1.0 if len(pointed) == 1 and pointed <= task.satisfiers else 0.0
        else:
            f1 = set_f1(pointed, task.satisfiers)
        rows.append({"run": run, "agent": agent_name, "task": task.index, "scene": task.scene_id,
                     "instruction": task.text, "quantifier": task.ref.quantifier.symbol,
                     "predicted": _ids(world.objects, pointed), "truth": _ids(world.objects, task.satisfiers),
                     "correct": int(correct), "reward": 1 if correct else -1, "f1": f1,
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
