"""The conversation as an environment, in Gymnasium's style: one episode = one task (docs/method.md, Protocols).

    env = ConversationEnv(stream, SimulatedTeacher())
    instruction, info = env.reset(seed=0)              # the teacher's "Show me r." / "Move r1 left of r2."
    reply, reward, terminated, truncated, info = env.step(learner_message)

``reset`` moves to the next task of the stream (or ``options={"task": i}``); the teacher's RNG for the
task is seeded by ``seed`` (default: the task index).  ``info["percept"]`` is what the learner may
see (objects, embeddings, observed relations, picture; ``info["new_scene"]`` says Δ must reset;
``info["a_referent"]`` what "Show me a φ." asks for, one satisfier or all, docs/method.md, Readings;
``info["known_landmark"]`` the referent of a landmark the learner is told, the basket when it is fixed);
``info["task"]`` and ``info["truth"]`` are for scoring and logging, never for the learner.

The loop only talks to the :class:`~itl.interaction.teacher.Teacher` protocol and scores with
:mod:`itl.interaction.scoring`, so a human teacher replaces the simulated one without touching it.
A task that carries no ground truth (:class:`itl.chat.HumanTask`: the person's own words) is judged by
the teacher's reply alone: ``info["correct"]`` is the person's "Correct.", ``truth`` and ``f1`` are None.
Which replies are valid, when an episode ends (``terminated``: after the learner's answer to "Show me
r.", or after "You have executed the task correctly."), the reward and what follows a correction are the
task kind's turn rules (:mod:`itl.interaction.turns`); the environment only applies them.  Limits are
wrappers, as Gymnasium's ``TimeLimit``: :class:`AttemptLimit` truncates an episode after ``max_attempts``
corrections, :class:`TurnLimit` after ``max_turns`` steps; :func:`make_env` builds the environment with
both (5 and 200, the protocols' limits).  During rearrangement the environment performs the learner's
pick / place in the world, and undoes the move after a correction.  A person judging a move must see it first: :meth:`perform`
carries the pick / place out before the ``step`` that asks the teacher.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from itl_sims.errors import PlacementError

from itl.dialogue.costs import DEFAULT_COSTS, Costs
from itl.errors import ItlError
from itl.interaction.actions import Pick, Place
from itl.interaction.tasks import ReferenceTask, Stream, Task
from itl.interaction.teacher import SimulatedTeacher, Teacher
from itl.interaction.turns import TaskRules, rules_for
from itl.interaction.world import World
from itl.language.generator import generate
from itl.language.messages import Message
from itl.logic.formula import RefExpr
from itl.logic.semantics import candidates, first_referent_set


@dataclass(frozen=True)
class Percept:
    """What the learner perceives of the scene: never the ground-truth properties."""

    scene_id: int
    objects: tuple[str, ...]
    embeddings: np.ndarray
    relations: tuple[str, ...]
    image: np.ndarray | None = None
    boxes: dict[str, tuple[float, float, float, float]] = field(default_factory=dict)  # segmentation, pixels
    priors: dict[str, float] = field(default_factory=dict)  # a detector's scores per atom key (fruit)

    @classmethod
    def of(cls, world: World) -> Percept:
        return cls(world.scene_id, world.objects, world.embeddings, tuple(world.relation_atoms()), world.image,
                   world.bboxes, dict(world.detector))


def known_landmark(landmark: RefExpr, world: World) -> tuple[str, ...]:
    """The true referent of a known landmark (the basket), in scene order."""
    found = first_referent_set(landmark.quantifier, candidates(landmark, world.model), world.objects)
    if not found:
        raise ItlError(f"the known landmark {generate(landmark)!r} has no referent in scene {world.scene_id}")
    return tuple(o for o in world.objects if o in found)


class ConversationEnv:
    """Episodes of teacher–learner conversation over a task stream; see the module docstring."""

    def __init__(self, stream: Stream, teacher: Teacher | None = None, *, costs: Costs = DEFAULT_COSTS,
                 restore: bool = True):
        if not isinstance(teacher or SimulatedTeacher(), Teacher):
            raise TypeError(f"{teacher!r} does not implement the Teacher protocol (begin, respond)")
        self.stream = stream
        self.teacher: Teacher = teacher if teacher is not None else SimulatedTeacher()
        self.costs = costs
        self.restore = restore  # put a rearranged world back when its episode ends (every agent starts alike)
        self._next = 0
        self._scene: int | None = None
        self.task: Task | None = None
        self.rules: TaskRules | None = None
        self.world: World | None = None
        self.turns = self.attempts = 0
        self.done = True
        self._performed: tuple[Pick | Place, str | None] | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Message, dict]:
        """Start the next task (``options["task"]``: a task index instead); returns (instruction, info)."""
        options = dict(options or {})
        index = int(options.get("task", self._next))
        if not 0 <= index < len(self.stream.tasks):
            raise IndexError(f"task {index}: the stream has {len(self.stream.tasks)} tasks")
        self.task = self.stream.tasks[index]
        self.world = self.stream.worlds[self.task.scene_id]
        self._next = index + 1
        new_scene = self.task.scene_id != self._scene
        self._scene = self.task.scene_id
        self.turns = self.attempts = 0
        self.done = False
        self._performed = None
        instruction = self.teacher.begin(self.world, self.task, seed=seed)
        self.rules = rules_for(instruction)
        info = {"task": self.task, "new_scene": new_scene, "percept": Percept.of(self.world)}
        if isinstance(self.task, ReferenceTask):  # what "Show me a φ." asks for: the learner may know it
            info["a_referent"] = self.task.a_referent
        if getattr(self.task, "known_landmark", False):  # the learner is told r_indirect's referent
            info["known_landmark"] = known_landmark(self.task.landmark, self.world)
        return instruction, info

    def perform(self, action: Pick | Place) -> dict:
        """Carry out a pick / place in the world now, before the teacher is asked — a person must see the
        move to judge it — so that the next ``step(action)`` (the same object) only asks the teacher.
        Returns the world as perceived now (``percept``; ``placement_failed`` if it was put back)."""
        if self.done or self.world is None:
            raise RuntimeError("ConversationEnv.perform: the episode is over; call reset()")
        failed = self._carry_out(action)
        self._performed = (action, failed)
        info: dict[str, Any] = {"percept": Percept.of(self.world)}
        if failed is not None:
            info["placement_failed"] = failed
        return info

    def _carry_out(self, message: Message | Pick | Place) -> str | None:
        """The world part of a step: pick / place (a place with no collision-free pose is put back and
        its reason returned; the teacher still judges the landmark the learner tried to use)."""
        world = self.world
        assert world is not None
        if isinstance(message, Pick):
            world.pick(message.object)
        elif isinstance(message, Place):
            try:
                world.place(message.relation, message.landmark)
            except PlacementError as exc:
                world.undo()
                return str(exc)
        return None

    def step(self, message: Message | Pick | Place) -> tuple[Message | None, float, bool, bool, dict]:
        """The learner says or does ``message``; returns (teacher's reply or None, reward, terminated,
        truncated, info)."""
        if self.done or self.task is None or self.world is None:
            raise RuntimeError("ConversationEnv.step: the episode is over; call reset()")
        world, task = self.world, self.task
        if self._performed is not None and self._performed[0] is message:
            failed = self._performed[1]  # carried out by perform() already
        else:
            failed = self._carry_out(message)
        self._performed = None
        reply = self.teacher.respond(message)
        rules = self.rules
        assert rules is not None
        rules.check_reply(message, reply)
        r = rules.reward(message, reply, self.costs)
        info: dict[str, Any] = {"task": task}
        terminated = rules.ends(message, reply)
        if terminated:
            info.update(rules.outcome(task, world, message, reply, r))
        elif rules.is_correction(message, reply):
            self.attempts += 1
            rules.after_correction(world, message, failed)
        self.turns += 1
        info["percept"] = Percept.of(world)
        info["attempts"] = self.attempts
        info["turns"] = self.turns
        if failed is not None:
            info["placement_failed"] = failed
        if terminated:
            self.end()
        truncated = False
        return reply, r, terminated, truncated, info

    def end(self) -> None:
        """End the episode now (it terminated, or a limit truncated it): a rearranged world is put back."""
        self.done = True
        if self.restore and self.world is not None:
            self.world.restore()

    @property
    def unwrapped(self) -> ConversationEnv:
        return self


class EnvWrapper:
    """A wrapper in Gymnasium's style: everything not overridden is the wrapped environment's."""

    def __init__(self, env: Any):
        self.env = env

    def __getattr__(self, name: str) -> Any:
        return getattr(self.env, name)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Message, dict]:
        return self.env.reset(seed=seed, options=options)

    def step(self, message: Message | Pick | Place) -> tuple[Message | None, float, bool, bool, dict]:
        return self.env.step(message)


class _Limit(EnvWrapper):
    key = ""

    def __init__(self, env: Any, limit: int):
        super().__init__(env)
        self.limit = limit

    def step(self, message: Message | Pick | Place) -> tuple[Message | None, float, bool, bool, dict]:
        reply, r, terminated, truncated, info = self.env.step(message)
        if not terminated and not truncated and info[self.key] >= self.limit:
            truncated = True
            self.env.unwrapped.end()
        return reply, r, terminated, truncated, info


class AttemptLimit(_Limit):
    """Truncate an episode after ``limit`` corrections (the protocols allow 5 attempts)."""

    key = "attempts"


class TurnLimit(_Limit):
    """Truncate an episode after ``limit`` steps (a guard against a learner that never finishes)."""

    key = "turns"


def make_env(stream: Stream, teacher: Teacher | None = None, *, costs: Costs = DEFAULT_COSTS, max_attempts: int = 5,
             max_turns: int = 200, restore: bool = True) -> TurnLimit:
    """The conversation environment with its limits: ``max_attempts`` corrections, ``max_turns`` steps."""
    return TurnLimit(AttemptLimit(ConversationEnv(stream, teacher, costs=costs, restore=restore), max_attempts),
                     max_turns)
