"""The dialogue protocol (thesis ch. 5; docs/method.md, Protocols): four agents that may ask before acting.

One run: (train phase, with ``theta="train"``) every agent learns θ by SARSA on its own copy of a
training stream restricted to V_train = {plain, cube, red, green, blue}; then every agent, starting
unaware again, plays the evaluation stream (all 13 symbols) with its θ, greedily.  Streams come from
(seed, run) alone, so every agent faces the identical tasks and the same seed gives the same CSVs.

Outputs beyond the generic runner's: ``turns.csv`` (one row per turn: the action in English, its Q, I,
E[R], C̃, the answer), ``theta.csv`` (θ per run × agent), ``theta_trajectory.csv`` (θ after every
training task), ``stats.csv`` laid out like Table 5.1 with the thesis's p-values beside ours, and
``table_5_2.txt`` (the four agents' conversations on one task, like Table 5.2).

The row's ``f1`` follows the reading ``f1``: the final pointing (``final``, the default), R̂ at the task's
first decision, before any question (``first``), or the mean over the task's decisions (``mean``).

θ sources: ``train`` (above), ``thesis`` (θ_sem = [0.2, 1.5], θ_base = [0.2, 1.0]; the thesis gives none
for the mixed agents: π_mix1, deciding with ξ_sem, takes θ_sem and π_mix2 θ_base — our choice), or
``file`` (``theta_values``: agent → θ, e.g. a ``theta.json`` of ``itl train dialogue``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np
import pandas as pd

from itl.belief import DEFAULT_TAU
from itl.dialogue.actions import action_kind, action_text
from itl.dialogue.costs import Costs
from itl.dialogue.policy import THESIS_THETA
from itl.dialogue.sarsa import TRAINER_DEFAULTS, SarsaParams, Trainer, make_trainer
from itl.errors import ItlError
from itl.experiments.protocols.base import (
    A_REFERENT,
    ACT_VALUE,
    AGENTS,
    C_POINT,
    C_REF,
    EIG_SAMPLES,
    ENTROPY,
    ENTROPY_SCOPE,
    F1,
    FEATURE_NOISE,
    FEATURIZER,
    FEATURIZER_DIR,
    NEW_SYMBOL_LABEL,
    OBJECTS,
    OPTIONAL_READINGS,
    QUANTIFIER_PROB,
    QUESTION_SET,
    RUNS,
    SCENES,
    SEED,
    SUPPORT_FALLBACK,
    SYMBOL_PRIORS,
    TASKS,
    TASKS_PER_SCENE,
    TAU,
    THETA,
    THETA_VALUES,
    TRAIN_TASKS,
    TRAINER,
    Choices,
    ProtocolConfig,
    finish_rows,
    ids,
    reading_text,
)
from itl.experiments.protocols.registry import Protocol, agent_tasks, check_scene_source, register
from itl.experiments.protocols.thesis_example import PROBE_SALT, THESIS_5_2_INSTRUCTION, probe_stream
from itl.experiments.report.io import atomic_write_csv, atomic_write_text
from itl.grounding.fallback import SupportFallback, derive_seed
from itl.interaction.agent import PRESETS, Agent
from itl.interaction.env import make_env
from itl.interaction.ground_truth import GroundTruth
from itl.interaction.question_policy import make_question_policy
from itl.interaction.rollout import Episode, Sarsa, Turn, exchange_text
from itl.interaction.scenes import Labels, world_factory
from itl.interaction.scoring import reference_f1, task_f1
from itl.interaction.tasks import ReferenceTask, Stream
from itl.interaction.teacher import SimulatedTeacher
from itl.interaction.world import World
from itl.language.messages import PointAnswer, render
from itl.number_text import fixed

V_TRAIN = ("plain", "cube", "red", "green", "blue")  # the training vocabulary (thesis ch. 5)
THETA_SOURCES = ("train", "thesis", "file")
READING_FIELDS = ("questions", "entropy", "act_value", "eig_samples", "theta")
TRAIN_SALT = (1,)  # the training stream of run k: rng([seed, k, 1])

RESULT_COLUMNS = ["run", "agent", "task", "scene", "instruction", "quantifier", "predicted", "truth", "correct",
                  "act_reward", "questions", "question_cost", "reward", "f1", "cum_reward", "mean_f1", "vocabulary"]
TURN_COLUMNS = ["run", "agent", "task", "turn", "kind", "action", "q", "info_gain", "expected_reward",
                "expected_cost", "answers", "candidates", "updates", "entropy", "explored", "reply", "reward"]
PROBE_COLUMNS = [c for c in RESULT_COLUMNS if c not in ("cum_reward", "mean_f1")]  # one task: no running scores
PROBE_SCENE = 10_000  # the probe's scene id, apart from the stream's
THETA_COLUMNS = ["run", "agent", "source", "theta_info", "theta_reward"]  # + "trainer" unless the default trained
SUMMARY_COLUMNS = ["agent", "trainer", "runs", "theta_info_mean", "theta_info_sd", "theta_reward_mean",
                   "theta_reward_sd", "thesis_theta_info", "thesis_theta_reward"]
TRAJECTORY_COLUMNS = ["run", "agent", "task", "turns", "theta_info", "theta_reward"]


def _dialogue_agents() -> tuple[str, ...]:
    return tuple(a for a in PRESETS if a != "corr")


@dataclass(frozen=True)
class DialogueConfig(ProtocolConfig):
    """The protocol's parameters and their defaults (docs/method.md, Protocols and Readings)."""

    reading_fields: ClassVar[tuple[str, ...]] = READING_FIELDS
    previous_reading: ClassVar[Mapping[str, str]] = {**OPTIONAL_READINGS, "trainer": "plain"}  # folders from before

    runs: int = RUNS.field()
    tasks: int = TASKS.field()
    tasks_per_scene: int = TASKS_PER_SCENE.field()
    objects: tuple[int, int] = OBJECTS.field()
    quantifier_prob: float = QUANTIFIER_PROB.field()
    agents: tuple[str, ...] = AGENTS.field(("sem", "base", "mix1", "mix2"), choices=Choices(_dialogue_agents))
    featurizer: str = FEATURIZER.field()
    featurizer_dir: str | None = FEATURIZER_DIR.field()
    scenes: str = SCENES.field()
    tau: float = TAU.field(DEFAULT_TAU)
    seed: int = SEED.field()
    priors: dict[str, float] = SYMBOL_PRIORS.field()
    support_fallback: str = SUPPORT_FALLBACK.field()
    feature_noise: float = FEATURE_NOISE.field()
    a_referent: str = A_REFERENT.field()
    theta: str = THETA.field("train", choices=THETA_SOURCES)
    theta_values: dict[str, list[float]] = THETA_VALUES.field()
    train_tasks: int = TRAIN_TASKS.field()
    trainer: str = TRAINER.field()
    questions: str = QUESTION_SET.field()
    entropy: str = ENTROPY.field()
    act_value: str = ACT_VALUE.field()
    eig_samples: int = EIG_SAMPLES.field()
    c_point: float = C_POINT.field()
    c_ref: float = C_REF.field()
    f1: str = F1.field()
    entropy_scope: str = ENTROPY_SCOPE.field()
    new_symbol_label: str = NEW_SYMBOL_LABEL.field()
    alpha: float | None = None  # SARSA, None: the trainer's own (checked together by SarsaParams)
    gamma: float | None = None
    epsilon: float | None = None

    def problems(self) -> list[str]:
        if self.trainer not in TRAINER_DEFAULTS:
            return []  # named by the trainer setting's own check
        try:
            params = self.sarsa_params()
        except ItlError as exc:
            return [str(exc)]
        if self.trainer == "algorithm2" and params.alpha > 1:
            return [f"trainer algorithm2 needs α ≤ 1 (its step cannot overshoot only then), got α = {params.alpha}"]
        return []

    def __post_init__(self) -> None:
        own = TRAINER_DEFAULTS.get(self.trainer)
        for name in ("alpha", "gamma", "epsilon"):  # unset: the trainer's own, stored as the value it is
            if own is not None and getattr(self, name) is None:
                object.__setattr__(self, name, getattr(own, name))
        super().__post_init__()

    def sarsa_params(self) -> SarsaParams:
        """α, γ, ε as given, else the trainer's own (``code``: the authors' config)."""
        own = TRAINER_DEFAULTS[self.trainer]
        return SarsaParams(own.alpha if self.alpha is None else self.alpha,
                           own.gamma if self.gamma is None else self.gamma,
                           own.epsilon if self.epsilon is None else self.epsilon)

    def trainer_named(self) -> bool:
        """Whether results name the trainer: θ trained by another than the default (whose outputs predate it)."""
        return self.theta == "train" and self.trainer != self.previous_reading["trainer"]  # unnamed: as before

    def optional_readings(self) -> tuple[str, ...]:
        return super().optional_readings() + (("trainer",) if self.trainer_named() else ())


def teacher_seed(config: DialogueConfig, run: int, task: int, salt: tuple[int, ...] = ()) -> int:
    """The teacher's RNG seed for one task (which true satisfier "show me a φ" points at)."""
    return int(np.random.SeedSequence([config.seed, run, *salt, task]).generate_state(1)[0])


def make_agent(config: DialogueConfig, run: int, name: str, theta, epsilon: float = 0.0, salt: int = 0) -> Agent:
    """A fresh, unaware agent of preset ``name`` with the EIG question policy of θ."""
    fallback = SupportFallback(config.support_fallback, derive_seed(config.seed, run))
    questions = make_question_policy("eig", PRESETS[name], theta=theta, entropy=config.entropy,
                                     act_value=config.act_value, eig_samples=config.eig_samples,
                                     costs=Costs(config.c_point, config.c_ref), a_referent=config.a_referent,
                                     seed=derive_seed(config.seed, run * 100 + salt), epsilon=epsilon,
                                     entropy_scope=config.entropy_scope)
    return Agent.make(name, tau=config.tau, priors=config.priors, task_theory="stored", a_referent=config.a_referent,
                      fallback=fallback, questions=questions, question_set=config.questions,
                      new_symbol_label=config.new_symbol_label)


def play_task(agent: Agent, env: object, seed: int, trainer: Trainer | None = None) -> list[Turn]:
    """One task of the dialogue protocol (learning θ by SARSA with ``trainer``); the exchange is Δ's source."""
    return Episode(agent, env, [Sarsa(trainer)] if trainer is not None else [], source=exchange_text).play(seed=seed)


def _env(config: DialogueConfig, stream: Stream):  # noqa: ANN202 - a wrapped ConversationEnv
    return make_env(stream, SimulatedTeacher(), costs=Costs(config.c_point, config.c_ref))


# ---- training --------------------------------------------------------------------------------------

def train_agent(config: DialogueConfig, run: int, name: str, stream: Stream | None = None,
                on_task: Callable[[], None] | None = None) -> tuple[list[float], pd.DataFrame]:
    """SARSA (the config's trainer, from its θ0) for one agent on run ``run``'s training stream: (θ, trajectory
    rows)."""
    from itl.experiments.protocols.resolution import make_stream

    stream = stream or make_stream(config, run, symbols=V_TRAIN, salt=TRAIN_SALT, tasks=config.train_tasks)
    params = config.sarsa_params()
    agent = make_agent(config, run, name, TRAINER_DEFAULTS[config.trainer].theta0, params.epsilon, salt=1)
    trainer = make_trainer(config.trainer, agent.questions.policy, params, seed=derive_seed(config.seed, run * 100 + 2))
    env = _env(config, stream)
    rows = []
    for task in stream.tasks:
        turns = play_task(agent, env, teacher_seed(config, run, task.index, TRAIN_SALT), trainer)
        t = trainer.policy.theta
        rows.append({"run": run, "agent": name, "task": task.index, "turns": len(turns),
                     "theta_info": float(t[0]), "theta_reward": float(t[1])})
        if on_task:
            on_task()
    return [float(x) for x in trainer.policy.theta], pd.DataFrame(rows, columns=TRAJECTORY_COLUMNS)


def _train(config: DialogueConfig, run: int, on_task: Callable[[], None] | None = None) -> dict | None:
    if config.theta != "train":
        return None
    from itl.experiments.protocols.resolution import make_stream

    stream = make_stream(config, run, symbols=V_TRAIN, salt=TRAIN_SALT, tasks=config.train_tasks)
    out = {}
    for name in config.agents:
        theta, trajectory = train_agent(config, run, name, stream, on_task=on_task)
        out[name] = {"theta": theta, "trajectory": trajectory}
    return out


def theta_for(config: DialogueConfig, name: str, trained: dict | None) -> list[float]:
    if config.theta == "train":
        if trained is None:
            raise ItlError("theta=train but the train phase produced nothing")
        return list(trained[name]["theta"])
    if config.theta == "thesis":
        return list(THESIS_THETA[PRESETS[name].decision])  # by decision analysis: π_mix1 θ_sem, π_mix2 θ_base
    return list(config.theta_values[name])


# ---- evaluation ------------------------------------------------------------------------------------

def turn_rows(run: int, agent: str, task: int, turns: list[Turn]) -> list[dict]:
    rows = []
    for t in turns:
        c = t.decision.chosen
        rows.append({"run": run, "agent": agent, "task": task, "turn": t.index, "kind": action_kind(c.action),
                     "action": action_text(c.action), "q": c.q, "info_gain": c.info_gain,
                     "expected_reward": c.expected_reward, "expected_cost": c.expected_cost, "answers": c.answers,
                     "candidates": len(t.decision.candidates), "updates": t.decision.updates,
                     "entropy": t.decision.entropy, "explored": int(t.decision.explored),
                     "reply": render(t.reply) if t.reply is not None else "", "reward": t.reward})
    return rows


def dialogue_f1(reading: str, task: ReferenceTask, world: World, step: dict, agent: Agent) -> float:
    """The task's F1 under the reading ``f1``: of R̂ at the agent's first decision (``first``), of the final
    pointing as the environment scored it (``final``), or the mean over the task's decisions (``mean``), each
    against the true satisfiers as the environment scores."""
    truth = GroundTruth(world.model).satisfiers(task.ref)
    return task_f1(reading, float(step.get("f1", 0.0)), agent.predictions,
                   lambda pointed: reference_f1(task.ref, pointed, truth, task.a_referent))


def run_agent(config: DialogueConfig, run: int, name: str, theta, stream: Stream,
              on_task: Callable[[], None] | None = None, after: Callable[[Agent], None] | None = None
              ) -> tuple[list[dict], list[dict], list[str]]:
    """One agent on the evaluation stream: result rows, turn rows, trace lines; ``after`` then gets the
    agent as the evaluation left it (the Table 5.2 probe)."""
    from itl.experiments.protocols.resolution import describe_labels

    agent = make_agent(config, run, name, theta)
    env = _env(config, stream)
    rows, turn_table = [], []
    trace = [f"=== run {run} · agent π_{name} · θ = [{theta[0]:.3f}, {theta[1]:.3f}] · {reading_text(config)}"]
    for task in stream.tasks:
        world = stream.worlds[task.scene_id]
        if task.index == 0 or stream.tasks[task.index - 1].scene_id != task.scene_id:
            trace.append(f"--- scene {task.scene_id}: " + "; ".join(
                f"{o} {' '.join(describe_labels(world, o))}" for o in world.objects))
        row, turns, lines = _play(config, run, name, agent, env, task, world)
        rows.append(row)
        trace += lines
        turn_table += turns
        if on_task:
            on_task()
    if after is not None:
        after(agent)
    return finish_rows(rows), turn_table, trace


def _play(config: DialogueConfig, run: int, name: str, agent: Agent, env: object, task: ReferenceTask,
          world: World, salt: tuple[int, ...] = ()) -> tuple[dict, list[dict], list[str]]:
    """One task played by ``agent``: its result row, turn rows and trace lines."""
    turns = play_task(agent, env, teacher_seed(config, run, task.index, salt))
    step = turns[-1].info
    trace = [f"Teacher: {task.text}"]
    for t in turns:
        c = t.decision.chosen
        trace.append(f"Learner: {render(t.said)}   [Q {fixed(c.q)} · I {fixed(c.info_gain)} · E[R] "
                     f"{fixed(c.expected_reward)}{' · explored' if t.decision.explored else ''}]")
        trace.append(f"Teacher: {render(t.reply) if t.reply is not None else '(silence)'}")
    last = turns[-1]
    asked = [t for t in turns if not isinstance(t.said, PointAnswer)]
    act_reward = last.reward if isinstance(last.said, PointAnswer) else 0.0
    pointed = last.said.pointing if isinstance(last.said, PointAnswer) else ()
    row = {"run": run, "agent": name, "task": task.index, "scene": task.scene_id,
           "instruction": task.text, "quantifier": task.ref.quantifier.symbol,
           "predicted": ids(world.objects, pointed), "truth": ids(world.objects, task.satisfiers),
           "correct": int(bool(step.get("correct", False))), "act_reward": act_reward,
           "questions": len(asked), "question_cost": -sum(t.reward for t in asked),
           "reward": sum(t.reward for t in turns), "f1": dialogue_f1(config.f1, task, world, step, agent),
           "vocabulary": len(agent.belief.vocabulary) if agent.belief else 0}
    return row, turn_rows(run, name, task.index, turns), trace


def play_probe(config: DialogueConfig, run: int, name: str, agent: Agent, stream: Stream
               ) -> tuple[dict, list[dict]]:
    """The thesis's Table 5.2 task (``stream``: :func:`thesis_example.probe_stream`) played by ``agent``
    after its evaluation."""
    task = stream.tasks[0]
    row, turns, _ = _play(config, run, name, agent, _env(config, stream), task, stream.worlds[PROBE_SCENE],
                          salt=(PROBE_SALT,))
    return row, turns


def run_once(config: DialogueConfig, run: int, trained: dict | None = None,
             on_task: Callable[[], None] | None = None, probe_labels: Labels | None = None
             ) -> tuple[pd.DataFrame, str, dict[str, pd.DataFrame]]:
    from itl.experiments.protocols.resolution import make_stream

    factory = world_factory(config.scenes, config.featurizer, config.featurizer_dir,
                            feature_noise=config.feature_noise)
    stream = make_stream(config, run, factory)
    probe_scene = probe_stream(factory, config.seed, run, index=config.tasks, scene_id=PROBE_SCENE,
                               a_referent=config.a_referent, labels=probe_labels)
    rows, turns, trace, thetas, probe_rows, probe_turns = [], [], [], [], [], []
    for name in config.agents:
        theta = theta_for(config, name, trained)

        def probe(agent: Agent, name: str = name) -> None:
            row, turn_list = play_probe(config, run, name, agent, probe_scene)
            probe_rows.append(row)
            probe_turns.extend(turn_list)

        r, t, tr = run_agent(config, run, name, theta, stream, on_task, after=probe)
        rows += r
        turns += t
        trace += tr + [""]
        thetas.append({"run": run, "agent": name, "source": config.theta, "theta_info": theta[0],
                       "theta_reward": theta[1], "trainer": config.trainer})
    trajectory = (pd.concat([trained[a]["trajectory"] for a in config.agents], ignore_index=True)
                  if trained else pd.DataFrame(columns=TRAJECTORY_COLUMNS))
    theta_columns = THETA_COLUMNS + (["trainer"] if config.trainer_named() else [])
    tables = {"turns": pd.DataFrame(turns, columns=TURN_COLUMNS), "theta": pd.DataFrame(thetas, columns=theta_columns),
              "theta_trajectory": trajectory, "table_5_2_results": pd.DataFrame(probe_rows, columns=PROBE_COLUMNS),
              "table_5_2_turns": pd.DataFrame(probe_turns, columns=TURN_COLUMNS)}
    return pd.DataFrame(rows, columns=RESULT_COLUMNS), "\n".join(trace), tables


def _run(config: DialogueConfig, run: int, trained: object, on_task: Callable[[], None] | None):
    return run_once(config, run, trained, on_task)  # type: ignore[arg-type]


# ---- reports ----------------------------------------------------------------------------------------

def table_5_1(results: pd.DataFrame, config: DialogueConfig) -> pd.DataFrame:
    """Table 5.1's comparisons (and Fig. 5.2's cR > 0 claims) among the agents that ran, thesis p beside ours."""
    from itl.experiments.report.findings import MAIN, TABLE_5_1, findings_table

    ran = set(config.agents)
    findings = [f for f in TABLE_5_1 if set(f.comparison.split("-")) <= ran]
    return findings_table(findings, {MAIN: results}, reading_text(config), table="5.1")




def conversation_task(turns: pd.DataFrame, results: pd.DataFrame) -> tuple[int, int]:
    """(run, task) of the Table 5.2 example: the thesis's own instruction where a stream has it (the
    first run and task that do), else the first `the n` task (n ≥ 2) of the first run on which the
    agents' outcomes differ, else the first such task, else task 0."""
    thesis = results[results["instruction"].str.strip() == THESIS_5_2_INSTRUCTION]
    if len(thesis):
        run, task = min(zip(thesis["run"], thesis["task"], strict=True))
        return int(run), int(task)
    first = results[results["run"] == results["run"].min()]
    plural = first[first["quantifier"].str.match(r"_the_([2-9]|\d\d)_q")]
    for candidates in (plural, first):
        for task, g in candidates.groupby("task", sort=True):
            if g["correct"].nunique() > 1 or g["questions"].nunique() > 1:
                return int(first["run"].iloc[0]), int(task)
    pick = plural if len(plural) else first
    return int(pick["run"].iloc[0]), int(pick["task"].min())


def conversations_text(turns: pd.DataFrame, results: pd.DataFrame, run: int, task: int) -> str:
    """The agents' conversations on one task, like thesis Table 5.2; a first line says so when the task's
    instruction is the thesis's own."""
    rows = results[(results["run"] == run) & (results["task"] == task)]
    lines = [f"The thesis's Table 5.2 instruction, \"{THESIS_5_2_INSTRUCTION}\", as our agents played it."
             ] if rows["instruction"].iloc[0].strip() == THESIS_5_2_INSTRUCTION else []
    lines += [f"Table 5.2 (ours): run {run}, task {task}, scene {rows['scene'].iloc[0]}: "
              f"\"{rows['instruction'].iloc[0]}\" (true referent: {rows['truth'].iloc[0]})", ""]
    for _, r in rows.iterrows():
        lines.append(f"π_{r['agent']}  (reward {r['reward']:+.2f}, F1 {r['f1']:.2f}, {r['questions']} questions)")
        lines.append(f"  T: {r['instruction']}")
        for _, t in turns[(turns["run"] == run) & (turns["agent"] == r["agent"]) & (turns["task"] == task)].iterrows():
            lines.append(f"  L: {t['action']}")
            lines.append(f"  T: {t['reply']}")
        lines.append("")
    return "\n".join(lines)


def probe_text(turns: pd.DataFrame, results: pd.DataFrame, run: int, tasks: int,
               scene: str = "a scene of its run with exactly two starry green cubes") -> str:
    """Every agent's conversation on the thesis's Table 5.2 task in run ``run``, then each agent's outcome
    over all runs (:mod:`itl.experiments.protocols.thesis_example`); ``scene`` says which scene it is."""
    lines = [f"Each agent plays the thesis's Table 5.2 task once after its {tasks} evaluation tasks (not scored "
             f"with them), on {scene}.", ""]
    lines.append(conversations_text(turns, results, run, int(results["task"].iloc[0])))
    lines.append("Over the runs (mean): reward, F1 of the reference prediction, questions, correct")
    for agent, g in results.groupby("agent", sort=False):
        lines.append(f"  π_{agent}: {g['reward'].mean():+.2f}, {g['f1'].mean():.2f}, {g['questions'].mean():.1f}, "
                     f"{g['correct'].mean():.2f} ({len(g)} runs)")
    return "\n".join(lines) + "\n"


def _report(out: Path, config: DialogueConfig, results: pd.DataFrame) -> None:
    atomic_write_csv(out / "stats.csv", table_5_1(results, config))
    turns = pd.read_csv(out / "turns.csv", keep_default_na=False)
    run, task = conversation_task(turns, results)
    atomic_write_text(out / "table_5_2.txt", conversations_text(turns, results, run, task))
    probe = pd.read_csv(out / "table_5_2_results.csv", keep_default_na=False)
    if len(probe):
        probe_turns = pd.read_csv(out / "table_5_2_turns.csv", keep_default_na=False)
        first = int(probe["run"].min())
        atomic_write_text(out / "table_5_2_thesis.txt", probe_text(probe_turns, probe, first, config.tasks))
    trajectory = pd.read_csv(out / "theta_trajectory.csv", keep_default_na=False)
    if len(trajectory):
        from itl.dialogue.plots import theta_trajectory_plot

        theta_trajectory_plot(trajectory, out / "theta_trajectory.png", trainer=config.trainer)
    if config.theta == "train":
        atomic_write_csv(out / "theta_summary.csv", theta_summary(pd.read_csv(out / "theta.csv"), config.trainer))


def theta_summary(theta: pd.DataFrame, trainer: str) -> pd.DataFrame:
    """θ's mean and sample sd over runs per agent (``theta.csv``'s rows), the thesis's θ beside them (it gives
    θ for π_sem and π_base only)."""
    rows = []
    for agent, g in theta.groupby("agent", sort=False):
        thesis = THESIS_THETA.get(str(agent), (float("nan"), float("nan")))
        rows.append({"agent": agent, "trainer": trainer, "runs": len(g),
                     "theta_info_mean": g["theta_info"].mean(), "theta_info_sd": g["theta_info"].std(ddof=1),
                     "theta_reward_mean": g["theta_reward"].mean(), "theta_reward_sd": g["theta_reward"].std(ddof=1),
                     "thesis_theta_info": thesis[0], "thesis_theta_reward": thesis[1]})
    return pd.DataFrame(rows, columns=SUMMARY_COLUMNS)


@dataclass(frozen=True)
class TrainConfig:
    """``itl train dialogue``: one job per agent (job ``run`` = index into ``agents``), each the run-0
    training of ``dialogue`` (a :class:`DialogueConfig` as a dict) — the same θ the experiment's run 0
    learns with that seed."""

    dialogue: dict
    agents: tuple[str, ...]

    @property
    def runs(self) -> int:
        return len(self.agents)

    @property
    def seed(self) -> int:
        return int(self.dialogue["seed"])

    def to_dict(self) -> dict:
        return {"dialogue": dict(self.dialogue), "agents": list(self.agents)}

    @classmethod
    def from_dict(cls, d: dict) -> TrainConfig:
        return cls(dict(d["dialogue"]), tuple(d["agents"]))


def _train_job(config: TrainConfig, run: int, trained: object, on_task: Callable[[], None] | None):
    cfg = DialogueConfig.from_dict(config.dialogue)
    name = config.agents[run]
    theta, trajectory = train_agent(cfg, 0, name, on_task=on_task)
    return trajectory, f"π_{name}: θ = [{theta[0]:.6f}, {theta[1]:.6f}] after {cfg.train_tasks} training tasks"



PROTOCOL = register(Protocol(
    name="dialogue",
    config=DialogueConfig,
    columns=tuple(RESULT_COLUMNS),
    run=_run,
    units=agent_tasks,
    train_units=lambda c: c.train_tasks * len(c.agents) if c.theta == "train" else 0,
    train=_train,
    preflight=check_scene_source,
    title=lambda c: f"dialogue: {c.runs} runs × {c.tasks} tasks (θ: {c.theta}; {reading_text(c)})",
    reading=DialogueConfig.reading,
    tables=("turns", "theta", "theta_trajectory", "table_5_2_results", "table_5_2_turns"),
    report=_report,
))

TRAIN_PROTOCOL = register(Protocol(
    name="dialogue-train",
    config=TrainConfig,
    columns=tuple(TRAJECTORY_COLUMNS),
    run=_train_job,
    units=lambda c: int(c.dialogue["train_tasks"]),
    title=lambda c: "dialogue training",
))
