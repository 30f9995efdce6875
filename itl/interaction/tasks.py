"""Tasks and task streams (DESIGN §9): what the teacher asks, sampled from the ground truth.

A :class:`Task` is anything with an index, a scene, an instruction message and its text; a
:class:`Stream` is the scenes and tasks of one run, shared by every agent.  Each protocol samples its
own stream (resolution: :func:`itl.experiments.resolution.make_stream`).

Reference-resolution tasks "Show me r.":

Sampling: a target object, a non-empty subset of its true labels, and a quantifier — with probability
``quantifier_prob`` one with consequences (`every` or `the n`, equally likely), else `a`; `the n`
takes n = the number of true satisfiers, so every sampled expression refers in the ground truth
(checked again against reference semantics before a task is kept).

What "Show me a φ." asks for is a reading of the protocol (DESIGN §9.1 "Readings"), carried by the
task so that the teacher, the scoring and the learner agree on it: ``a_referent="set"`` (the thesis)
reads `a` r's referent as the set of sets {{o} : o satisfies φ}, so the answer must point at *all*
satisfiers; ``"member"`` accepts any one satisfier.  Other quantifiers read the same either way.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from itl.errors import ItlError
from itl.interaction.world import World
from itl.language.generator import describe
from itl.language.lexicon import Lexicon
from itl.language.messages import Message, Move, ShowMe, render
from itl.logic.formula import RefExpr
from itl.logic.quantifiers import Quantifier
from itl.logic.semantics import candidates, count_referents

A_REFERENTS = ("set", "member")  # DESIGN §9.1 reading `a-referent`, the thesis's first


def check_a_referent(a_referent: str) -> str:
    if a_referent not in A_REFERENTS:
        raise ItlError(f"a-referent must be one of {', '.join(A_REFERENTS)}, not {a_referent!r}")
    return a_referent


class Task(Protocol):
    """What a conversation environment needs of a task."""

    index: int
    scene_id: int
    text: str

    @property
    def instruction(self) -> Message: ...


@dataclass(frozen=True)
class Stream:
    """The scenes and tasks of one run, shared by all agents (tasks in order, scenes by id)."""

    worlds: Mapping[int, World]
    tasks: Sequence[Task]


@dataclass(frozen=True)
class ReferenceTask:
    """One "Show me r." task: its LF, English text, and the truth the teacher judges against."""

    index: int
    scene_id: int
    ref: RefExpr
    text: str
    satisfiers: frozenset[str]  # O' in the ground truth
    a_referent: str = "set"  # what "Show me a φ." asks for: all satisfiers (set) or one (member)

    def __post_init__(self) -> None:
        check_a_referent(self.a_referent)

    @property
    def instruction(self) -> ShowMe:
        return ShowMe(self.ref)


def sample_refexpr(world: World, rng: np.random.Generator, quantifier_prob: float,
                   lexicon: Lexicon | None = None, max_tries: int = 100,
                   symbols: Collection[str] | None = None) -> RefExpr:
    """A referential expression that refers successfully in ``world``'s ground truth (using only
    ``symbols``, when given: e.g. the dialogue protocol's training vocabulary)."""
    model = world.model
    for _ in range(max_tries):
        target = model.objects[int(rng.integers(len(model.objects)))]
        labels = sorted(p for p, ext in model.unary.items() if target in ext and (symbols is None or p in symbols))
        if not labels:
            continue
        k = int(rng.integers(1, len(labels) + 1))
        chosen = sorted(rng.choice(labels, size=k, replace=False).tolist())
        if rng.random() < quantifier_prob:
            q = Quantifier("every") if rng.random() < 0.5 else None
        else:
            q = Quantifier("a")
        probe = describe(Quantifier("a"), chosen, lexicon=lexicon).to_refexpr()
        if q is None:
            q = Quantifier("the", len(candidates(probe, model)))
        ref = describe(q, chosen, lexicon=lexicon).to_refexpr()
        if count_referents(ref, model):
            return ref
    raise ValueError(f"scene {world.scene_id}: no referring expression found in {max_tries} tries")


def sample_task(world: World, index: int, rng: np.random.Generator, quantifier_prob: float,
                lexicon: Lexicon | None = None, a_referent: str = "set",
                symbols: Collection[str] | None = None) -> ReferenceTask:
    """A "Show me r." task; the reading does not touch ``rng``, so every reading sees the same stream."""
    ref = sample_refexpr(world, rng, quantifier_prob, lexicon, symbols=symbols)
    return ReferenceTask(index, world.scene_id, ref, render(ShowMe(ref), lexicon),
                         candidates(ref, world.model), a_referent)


@dataclass(frozen=True)
class RearrangementTask:
    """One "Move r_direct <relation> r_indirect." task (DESIGN §9.3)."""

    index: int
    scene_id: int
    target: RefExpr
    relation: str
    landmark: RefExpr
    text: str

    @property
    def instruction(self) -> Move:
        return Move(self.target, self.relation, self.landmark)

    @classmethod
    def make(cls, index: int, scene_id: int, target: RefExpr, relation: str, landmark: RefExpr,
             lexicon: Lexicon | None = None) -> RearrangementTask:
        return cls(index, scene_id, target, relation, landmark, render(Move(target, relation, landmark), lexicon))
