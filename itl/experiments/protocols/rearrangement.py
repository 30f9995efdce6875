"""The rearrangement protocol (thesis ch. 6; docs/method.md, Protocols): "Move r1 <rel> r2." with corrections.

One run = one stream of move tasks, one task per scene, sampled from (seed, run) alone and played by
every agent from the same initial scene (the environment puts a world back after each episode).  A
task ends with "You have executed the task correctly." or after ``max_attempts`` corrections.  Rows are
tidy, one per run × agent × task; the trace prints every turn with its reward (``[r=...]``), from which
``turns.csv`` is derived (:func:`turns_from_trace`).

Readings recorded with every result: ``priors`` (texture base weights: default 0.5, optimistic 0.7,
pessimistic 0.3, for all agents), ``questions`` (``eig``, the default: π_sem and π_base decide between
"Before that, show me r_show." and acting by Q = θ·[I, E[R]] (docs/method.md, Dialogue), through
:mod:`itl.interaction.question_policy`; ``never`` (formerly ``none``): no agent asks; ``fixed``: a fixed
non-EIG policy asks r_direct and r_indirect under their own quantifiers once per task,
:class:`~itl.interaction.question_policy.FixedQuestions`), ``task_theory`` and ``support_fallback`` as in
chapter 4; with ``eig`` also ``theta`` and the dialogue switches ``entropy``, ``act_value``,
``eig_samples``.  π_corr never asks.  ``f1`` (``final``, the default: the last plan; ``first``: the plan at the
task's first decision; ``mean``: over its decisions) is recorded only when it is not ``final``.

θ: ``thesis`` (default: θ_sem = [0.2, 1.5] for an agent deciding with ξ_sem, θ_base = [0.2, 1.0] with
ξ_base — the thesis's learned values of chapter 5, as it gives the chapter-6 agents no θ of their own and
trains none for rearrangement) or ``file`` (``theta_values``: agent → θ, e.g. the theta.json of
``itl train dialogue``).  c_point / c_ref are both the teacher's realised question costs and the C̃ of
decisions.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pandas as pd
from itl_sims.concepts import TEXTURES

from itl.belief import DEFAULT_TAU
from itl.dialogue.costs import Costs
from itl.dialogue.policy import CandidateScore, Decision
from itl.errors import ItlError
from itl.experiments.protocols.base import (
    ACT_EIG,
    ACT_VALUE,
    AGENTS,
    C_POINT,
    C_REF,
    EIG_SAMPLES,
    ENTROPY,
    ENTROPY_SCOPE,
    F1,
    FEATURIZER,
    FEATURIZER_DIR,
    MAX_ATTEMPTS,
    MOVE_QUANTIFIERS,
    NEW_SYMBOL_LABEL,
    OBJECTS,
    PRIOR_SETTING,
    PRIOR_SETTINGS,
    QUANTIFIER_PROB,
    QUESTION_POLICY,
    RUNS,
    SCENES,
    SEED,
    SUPPORT_FALLBACK,
    TASK_THEORY,
    TASKS,
    TAU,
    THETA,
    THETA_VALUES,
    ProtocolConfig,
    finish_rows,
    ids,
    reading_text,
)
from itl.experiments.protocols.registry import Protocol, agent_tasks, check_scene_source, register
from itl.grounding.fallback import SupportFallback, derive_seed
from itl.interaction.agent import PRESETS, Agent
from itl.interaction.env import make_env
from itl.interaction.move_tasks import sample_move_task, true_sets
from itl.interaction.question_policy import QuestionPolicy, make_question_policy
from itl.interaction.rollout import Episode, Hook, Turn
from itl.interaction.scenes import WorldFactory, world_factory
from itl.interaction.scoring import rearrangement_f1, task_f1
from itl.interaction.tasks import RearrangementTask, Stream
from itl.interaction.teacher import SimulatedTeacher
from itl.interaction.world import World
from itl.language.lexicon import Lexicon
from itl.language.messages import Message, render
from itl.number_text import fixed

THETA_SOURCES = ("thesis", "file")
TRAIN_HINT = " (θ is learned by `itl train dialogue`; pass its theta.json)"
READING_FIELDS = ("priors", "questions", "task_theory", "support_fallback")
EIG_READING_FIELDS = ("theta", "entropy", "act_value", "eig_samples")
LATER_READINGS: dict[str, str] = {"act_eig": "pairs", "basket": "grounded"}  # field -> the value before it existed
LATER_EIG_READINGS = ("act_eig",)  # read only by the EIG question policy

RESULT_COLUMNS = ["run", "agent", "task", "scene", "instruction", "relation", "predicted_direct",
                  "predicted_landmarks", "truth_direct", "truth_landmarks", "attempts", "questions", "plans",
                  "correct", "reward", "f1", "cum_reward", "mean_f1", "vocabulary"]
TURN_COLUMNS = ["run", "agent", "task", "turn", "speaker", "utterance", "reward"]


def texture_priors(setting: str) -> dict[str, float]:
    """Base weights of the three textures for a prior setting (docs/method.md, Readings `priors`)."""
    if setting not in PRIOR_SETTINGS:
        raise ItlError(f"priors must be one of {', '.join(PRIOR_SETTINGS)}, not {setting!r}")
    return dict.fromkeys(TEXTURES, PRIOR_SETTINGS[setting])


def asks(agent: str) -> bool:
    """Whether a preset takes decisions (π_corr does not: it never asks)."""
    spec = PRESETS[agent]
    return spec.asks_questions and spec.decision is not None


def question_policy(config: object, run: int, agent: str) -> QuestionPolicy:
    """The agent's question policy under ``config.questions`` (a fresh one per run and agent)."""
    theta = config.theta_values[agent] if config.theta == "file" and config.questions == "eig" and asks(agent) else None
    return make_question_policy(config.questions, PRESETS[agent], theta=theta, entropy=config.entropy,
                                act_value=config.act_value, eig_samples=config.eig_samples,
                                act_eig=getattr(config, "act_eig", "mean"),
                                costs=Costs(config.c_point, config.c_ref), seed=derive_seed(config.seed, run * 100),
                                entropy_scope=config.entropy_scope)


@dataclass(frozen=True)
class Chapter6Settings(ProtocolConfig):
    """What the rearrangement and the fruit protocol share: agents, grounding, corrections and the EIG
    question policy's readings."""

    previous_reading: ClassVar[Mapping[str, str]] = {"f1": "final", "act_eig": LATER_READINGS["act_eig"],
                                                     "entropy_scope": "all", "new_symbol_label": "prior"}  # folders from before the readings

    agents: tuple[str, ...] = AGENTS.field(("sem", "base", "corr"))
    featurizer: str = FEATURIZER.field()
    tau: float = TAU.field(DEFAULT_TAU)
    seed: int = SEED.field()
    priors: str = PRIOR_SETTING.field()
    questions: str = QUESTION_POLICY.field()
    task_theory: str = TASK_THEORY.field()
    support_fallback: str = SUPPORT_FALLBACK.field()
    max_attempts: int = MAX_ATTEMPTS.field()
    theta: str = THETA.field("thesis", choices=THETA_SOURCES, hints={"train": TRAIN_HINT})
    theta_values: dict[str, list[float]] = THETA_VALUES.field()
    entropy: str = ENTROPY.field()
    act_value: str = ACT_VALUE.field()
    act_eig: str = ACT_EIG.field()
    eig_samples: int = EIG_SAMPLES.field()
    c_point: float = C_POINT.field()
    c_ref: float = C_REF.field()
    f1: str = F1.field()
    entropy_scope: str = ENTROPY_SCOPE.field()
    new_symbol_label: str = NEW_SYMBOL_LABEL.field()

    def theta_agents(self) -> list[str]:
        """Only the agents that decide by the EIG policy need a θ."""
        return [a for a in self.agents if a in PRESETS and asks(a)] if self.questions == "eig" else []

    def reading_names(self) -> tuple[str, ...]:
        return self.reading_fields + (EIG_READING_FIELDS if self.questions == "eig" else ()) + self.optional_readings()

    def optional_readings(self) -> tuple[str, ...]:
        # a reading added later shows only when it departs from what the code did before it existed, so
        # that the earlier outputs stay as they were; entropy_scope only with the EIG policy (no other computes H)
        later = tuple(k for k, v in LATER_READINGS.items() if getattr(self, k, v) != v
                      and (k not in LATER_EIG_READINGS or self.questions == "eig"))
        return tuple(k for k in super().optional_readings() if k != "entropy_scope" or self.questions == "eig") + later


@dataclass(frozen=True)
class RearrangementConfig(Chapter6Settings):
    """The protocol's parameters and their defaults (docs/method.md, Protocols and Readings)."""

    reading_fields: ClassVar[tuple[str, ...]] = READING_FIELDS
    previous_reading: ClassVar[Mapping[str, str]] = {**Chapter6Settings.previous_reading,
                                                     "move_quantifiers": "protocol"}

    runs: int = RUNS.field()
    tasks: int = TASKS.field()
    objects: tuple[int, int] = OBJECTS.field(least=2)
    quantifier_prob: float = QUANTIFIER_PROB.field()
    featurizer_dir: str | None = FEATURIZER_DIR.field()
    scenes: str = SCENES.field()
    move_quantifiers: str = MOVE_QUANTIFIERS.field()  # the instructions' quantifiers: as "Show me r." | the code's


def make_stream(config: RearrangementConfig, run: int, factory: WorldFactory | None = None) -> Stream:
    """One scene per task; a scene with no valid task is replaced by the next draw (from the same RNG)."""
    factory = factory or world_factory(config.scenes, config.featurizer, config.featurizer_dir)
    rng = np.random.default_rng([config.seed, run, 6])
    lo, hi = config.objects
    worlds: dict[int, World] = {}
    tasks: list[RearrangementTask] = []
    draws = 0
    while len(tasks) < config.tasks:
        draws += 1
        if draws > 10 * config.tasks + 10:
            raise ItlError(f"run {run}: could not sample {config.tasks} feasible move tasks")
        scene_id = len(tasks)
        world = factory(scene_id, int(rng.integers(2**31 - 1)), int(rng.integers(lo, hi + 1)))
        task = sample_move_task(world, len(tasks), rng, config.quantifier_prob,
                                quantifiers=getattr(config, "move_quantifiers", "protocol"))
        if task is None:
            continue
        worlds[scene_id] = world
        tasks.append(task)
    return Stream(worlds, tasks)


def describe_world(world: World) -> str:
    from itl.experiments.protocols.resolution import describe_labels

    return "; ".join(f"{o} {' '.join(describe_labels(world, o))}" for o in world.objects)


class MoveTrace(Hook):
    """The protocol's trace of one episode: every utterance with its reward (``[r=...]``) and every EIG
    decision's candidates; ``turns`` as (speaker, text, reward); ``on_turn`` (speaker, text, reward, info)
    sees each utterance as it happens (the episode recorder draws frames)."""

    def __init__(self, lexicon: Lexicon | None = None, on_turn: Callable[[str, str, float, dict], None] | None = None):
        self.lexicon, self.notify = lexicon, on_turn
        self.lines: list[str] = []
        self.turns: list[tuple] = []

    def _say(self, speaker: str, text: str, reward: float, info: dict) -> None:
        self.turns.append((speaker, text, reward))
        if self.notify:
            self.notify(speaker, text, 0.0 if speaker == "learner" else reward, info)

    def on_begin(self, episode: Episode, instruction: Message, info: dict) -> None:
        text = render(instruction, self.lexicon)
        self.lines.append(f"Teacher: {text}")
        self._say("teacher", text, 0.0, info)

    def on_move(self, episode: Episode, said: object, decision: Decision | None) -> None:
        if decision is not None:
            self.lines.append(decision_text(decision, self.lexicon))

    def on_turn(self, episode: Episode, turn: Turn) -> None:
        said_text = _say(turn.said, self.lexicon)
        if "placement_failed" in turn.info:
            said_text += "  (no collision-free place: put back)"
        silent = turn.reply is None
        self.lines.append(f"Learner: {said_text}" + (f"  [r={turn.reward:g}]" if silent and turn.reward else ""))
        self._say("learner", said_text, turn.reward if silent else 0.0, turn.info)
        if not silent:
            reply_text = render(turn.reply, self.lexicon)
            self.lines.append(f"Teacher: {reply_text}  [r={turn.reward:g}]")
            self._say("teacher", reply_text, turn.reward, turn.info)


def play(agent: Agent, env: object, lexicon: Lexicon | None = None,
         on_turn: Callable[[str, str, float, dict], None] | None = None, f1: str = "first"
         ) -> tuple[dict, list[str], list[tuple]]:
    """One episode: the environment's next task, played until the teacher ends it.  ``on_turn``
    (speaker, text, reward, info) sees every utterance as it happens (the episode recorder draws frames).
    Returns (the task's scores, trace lines, turns as (speaker, text, reward)).  ``predicted`` and
    ``truth`` are the last plan's; ``f1`` is scored on the plan of the reading ``f1``: the first decision's,
    the last plan, or the mean over the task's decisions."""
    trace = MoveTrace(lexicon, on_turn)
    episode = Episode(agent, env, [trace])
    turns = episode.play()
    task, world = episode.task, env.world
    session = agent.session
    plan = session.plan if session is not None else None
    predicted = (plan.direct, plan.landmarks) if plan is not None else (frozenset(), frozenset())
    truth = true_sets(task, world, predicted)
    scores = {"predicted": predicted, "truth": truth, "reward": sum(t.reward for t in turns),
              "correct": int(bool(turns[-1].info.get("correct", False))),
              "f1": task_f1(f1, rearrangement_f1(predicted, truth), agent.predictions if session is not None else [],
                            lambda p: rearrangement_f1(p, true_sets(task, world, p))),
              "attempts": session.attempts if session else 0, "questions": len(agent.asked) if session else 0,
              "plans": session.plans if session else 0}
    return scores, trace.lines, trace.turns


def decision_text(decision: Decision, lexicon: Lexicon | None = None) -> str:
    """One trace line: every candidate's Q (I, E[R]) of an EIG decision ("show me r_show" as r_show), the
    chosen one starred."""
    from itl.language.generator import generate

    def item(c: CandidateScore) -> str:
        name = "act" if c.action is decision.candidates[0].action else generate(c.action.ref, lexicon)
        mark = "*" if c is decision.chosen else ""
        return f"{mark}{name} {fixed(c.q)} (I {fixed(c.info_gain)}, E[R] {fixed(c.expected_reward)})"

    return f"  [Q: {' | '.join(item(c) for c in decision.candidates)}]"


def _say(said: object, lexicon: Lexicon | None) -> str:
    from itl.interaction.actions import Pick, Place
    from itl.language.vocabulary import RELATION_PHRASES

    if isinstance(said, Pick):
        return f"(picks up {said.object})"
    if isinstance(said, Place):
        where = "inside" if said.relation == "inside" else " ".join(RELATION_PHRASES[said.relation])
        return f"(puts it down {where} {said.landmark})"
    return render(said, lexicon)


class AgentRunner:
    """One agent playing a stream task by task (its belief, its environment, its rows and trace)."""

    def __init__(self, config: object, run: int, agent_name: str, stream: Stream, costs: Costs,
                 lexicon: Lexicon | None = None, priors: dict[str, float] | None = None):
        fallback = SupportFallback(config.support_fallback, derive_seed(config.seed, run))  # same for every agent
        self.agent = Agent.make(agent_name, tau=config.tau,
                                priors=texture_priors(config.priors) if priors is None else priors,
                                task_theory=config.task_theory, fallback=fallback,
                                questions=question_policy(config, run, agent_name),
                                new_symbol_label=config.new_symbol_label)
        self.env = make_env(stream, SimulatedTeacher(), costs=costs, max_attempts=config.max_attempts)
        self.run, self.name, self.stream, self.lexicon = run, agent_name, stream, lexicon
        self.f1: str = config.f1
        self.rows: list[dict] = []
        self.trace = [f"=== run {run} · agent π_{agent_name} · {reading_text(config)}"]

    def play_next(self) -> None:
        task = self.stream.tasks[len(self.rows)]
        world = self.stream.worlds[task.scene_id]
        self.trace.append(f"--- task {task.index} · scene {task.scene_id}: {describe_world(world)}")
        scores, lines, _ = play(self.agent, self.env, self.lexicon, f1=self.f1)
        self.trace += lines
        objs = world.objects
        self.rows.append({
            "run": self.run, "agent": self.name, "task": task.index, "scene": task.scene_id,
            "instruction": task.text, "relation": task.relation,
            "predicted_direct": ids(objs, scores["predicted"][0]),
            "predicted_landmarks": ids(objs, scores["predicted"][1]),
            "truth_direct": ids(objs, scores["truth"][0]), "truth_landmarks": ids(objs, scores["truth"][1]),
            "attempts": scores["attempts"], "questions": scores["questions"], "plans": scores["plans"],
            "correct": scores["correct"], "reward": round(scores["reward"], 10), "f1": scores["f1"],
            "vocabulary": len(self.agent.belief.vocabulary) if self.agent.belief else 0})

    def finish(self) -> list[dict]:
        return finish_rows(self.rows, digits=10)


def play_stream(config: object, run: int, stream: Stream, costs: Costs, on_task: Callable[[], None] | None = None,
                lexicon: Lexicon | None = None, priors: dict[str, float] | None = None) -> tuple[list[dict], str]:
    """Every agent through the stream, task-major (each scene is loaded into the simulator once per task,
    not once per agent); rows and trace agent by agent."""
    runners = [AgentRunner(config, run, name, stream, costs, lexicon, priors) for name in config.agents]
    for _ in stream.tasks:
        for r in runners:
            r.play_next()
            if on_task:
                on_task()
    rows = [row for r in runners for row in r.finish()]
    return rows, "\n".join(line for r in runners for line in [*r.trace, ""])


def run_once(config: RearrangementConfig, run: int, factory: WorldFactory | None = None,
             on_task: Callable[[], None] | None = None) -> tuple[pd.DataFrame, str]:
    stream = make_stream(config, run, factory)
    rows, trace = play_stream(config, run, stream, Costs(config.c_point, config.c_ref), on_task)
    return pd.DataFrame(rows, columns=RESULT_COLUMNS), trace


_HEADER = re.compile(r"^=== run (\d+) · agent π_(\w+)")
_TASK = re.compile(r"^--- task (\d+)")
_TURN = re.compile(r"^(Teacher|Learner): (.*?)(?:  \[r=([-+0-9.e]+)\])?$")


def turns_from_trace(text: str) -> pd.DataFrame:
    """One row per turn (run, agent, task, turn, speaker, utterance, reward) from a protocol trace."""
    rows = []
    run = agent = task = None
    turn = 0
    for line in text.splitlines():
        if m := _HEADER.match(line):
            run, agent = int(m[1]), m[2]
        elif m := _TASK.match(line):
            task, turn = int(m[1]), 0
        elif (m := _TURN.match(line)) and task is not None:
            rows.append({"run": run, "agent": agent, "task": task, "turn": turn, "speaker": m[1].lower(),
                         "utterance": m[2], "reward": float(m[3]) if m[3] else 0.0})
            turn += 1
    return pd.DataFrame(rows, columns=TURN_COLUMNS)


def _run(config: RearrangementConfig, run: int, trained: object, on_task: Callable[[], None] | None
         ) -> tuple[pd.DataFrame, str]:
    return run_once(config, run, on_task=on_task)



PROTOCOL = register(Protocol(
    name="rearrangement",
    config=RearrangementConfig,
    columns=tuple(RESULT_COLUMNS),
    run=_run,
    units=agent_tasks,
    preflight=check_scene_source,
    title=lambda c: f"rearrangement: {c.runs} runs × {c.tasks} tasks ({reading_text(c)})",
    reading=RearrangementConfig.reading,
))
