"""Tasks and task streams (docs/method.md, Protocols): what the teacher asks, sampled from the ground truth.

A :class:`Task` is anything with an index, a scene, an instruction message and its text; a
:class:`Stream` is the scenes and tasks of one run, shared by every agent.  Each protocol samples its
own stream (resolution: :func:`itl.experiments.protocols.resolution.make_stream`).

Reference-resolution tasks "Show me r.":

Sampling: a target object, a non-empty subset of its true labels, and a quantifier — with probability
``quantifier_prob`` one with consequences (`every` or `the n`, equally likely), else `a`; `the n`
takes n = the number of true satisfiers, so every sampled expression refers in the ground truth
(checked again against reference semantics before a task is kept).

Relational tasks (``relational`` P > 0, the NAACL 2022 experiment): with probability P the expression
carries a PP with its own quantifier, "Show me the one red cube to the left of every dotted
cylinder.": a target object, a true relation from it to a landmark object, subsets of both objects'
true labels, a quantifier for the landmark (as above, `the n` counting the landmark's satisfiers) and
one for the whole (`the n` counting the objects that satisfy the whole restrictor, PP included).  The
expression is kept only if it refers in the ground truth under the nested semantics, so the teacher's
pointing (the referent of the whole expression: head objects, never the landmark's) is exactly what
:func:`~itl.logic.semantics.candidates` gives.  With P = 0 no random number is drawn for the choice, so
the stream is the one sampled before the option existed.

What "Show me a φ." asks for is a reading of the protocol (docs/method.md, Readings), carried by the
task so that the teacher, the scoring and the learner agree on it: ``a_referent="set"`` (the thesis)
reads `a` r's referent as the set of sets {{o} : o satisfies φ}, so the answer must point at *all*
satisfiers; ``"member"`` accepts any one satisfier.  Other quantifiers read the same either way.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from itl.analysis.readings import check_a_referent
from itl.interaction.world import World
from itl.language.generator import describe
from itl.language.lexicon import Lexicon
from itl.language.messages import Message, Move, ShowMe, render
from itl.logic.formula import RefExpr
from itl.logic.model import SPATIAL_RELATIONS, Model
from itl.logic.quantifiers import Quantifier
from itl.logic.semantics import candidates, count_referents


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


def _labels(model: Model, obj: str, symbols: Collection[str] | None) -> list[str]:
    return sorted(p for p, ext in model.unary.items() if obj in ext and (symbols is None or p in symbols))


def _some(labels: list[str], rng: np.random.Generator) -> list[str]:
    """A non-empty random subset of ``labels`` (sorted)."""
    k = int(rng.integers(1, len(labels) + 1))
    return sorted(rng.choice(labels, size=k, replace=False).tolist())


QUANTIFIER_MIXES = ("protocol", "code")
CODE_THE_PROB = 0.5  # the authors' code: `the n` with the presupposition probability 0.5, else `a`


def _quantifier(rng: np.random.Generator, quantifier_prob: float, mix: str = "protocol") -> Quantifier | None:
    """``protocol``: `every` or None (= `the n`, n counted later) with probability ``quantifier_prob``, else `a`;
    ``code`` (the authors' rearrangement instructions): None with probability 0.5, else `a` (one draw)."""
    if mix == "code":
        return None if rng.random() < CODE_THE_PROB else Quantifier("a")
    if rng.random() < quantifier_prob:
        return Quantifier("every") if rng.random() < 0.5 else None
    return Quantifier("a")


def sample_refexpr(world: World, rng: np.random.Generator, quantifier_prob: float,
                   lexicon: Lexicon | None = None, max_tries: int = 100,
                   symbols: Collection[str] | None = None, mix: str = "protocol") -> RefExpr:
    """A referential expression that refers successfully in ``world``'s ground truth (using only
    ``symbols``, when given: e.g. the dialogue protocol's training vocabulary), its quantifier drawn by the
    ``mix`` (see :func:`_quantifier`)."""
    model = world.model
    for _ in range(max_tries):
        target = model.objects[int(rng.integers(len(model.objects)))]
        labels = _labels(model, target, symbols)
        if not labels:
            continue
        chosen = _some(labels, rng)
        q = _quantifier(rng, quantifier_prob, mix)
        probe = describe(Quantifier("a"), chosen, lexicon=lexicon).to_refexpr()
        if q is None:
            q = Quantifier("the", len(candidates(probe, model)))
        ref = describe(q, chosen, lexicon=lexicon).to_refexpr()
        if count_referents(ref, model):
            return ref
    raise ValueError(f"scene {world.scene_id}: no referring expression found in {max_tries} tries")


def sample_relational_refexpr(world: World, rng: np.random.Generator, quantifier_prob: float,
                              lexicon: Lexicon | None = None, max_tries: int = 100,
                              symbols: Collection[str] | None = None,
                              relations: Sequence[str] = SPATIAL_RELATIONS) -> RefExpr | None:
    """``Q head <rel> Q' landmark`` referring in ``world``'s ground truth (see the module docstring),
    or None if ``max_tries`` draws found none (e.g. a scene without true relations)."""
    model = world.model
    for _ in range(max_tries):
        target = model.objects[int(rng.integers(len(model.objects)))]
        pairs = [(r, b) for r in relations for b in model.objects if (target, b) in model.binary.get(r, ())]
        labels = _labels(model, target, symbols)
        if not pairs or not labels:
            continue
        relation, landmark = pairs[int(rng.integers(len(pairs)))]
        landmark_labels = _labels(model, landmark, symbols)
        if not landmark_labels:
            continue
        head, marks = _some(labels, rng), _some(landmark_labels, rng)
        lq, q = _quantifier(rng, quantifier_prob), _quantifier(rng, quantifier_prob)
        if lq is None:
            lq = Quantifier("the", len(candidates(describe(Quantifier("a"), marks, lexicon=lexicon).to_refexpr(), model)))
        mark = describe(lq, marks, lexicon=lexicon)
        if q is None:
            probe = describe(Quantifier("a"), head, relation, mark, lexicon=lexicon).to_refexpr()
            q = Quantifier("the", max(1, len(candidates(probe, model))))
        ref = describe(q, head, relation, mark, lexicon=lexicon).to_refexpr()
        if count_referents(ref, model):
            return ref
    return None


def sample_task(world: World, index: int, rng: np.random.Generator, quantifier_prob: float,
                lexicon: Lexicon | None = None, a_referent: str = "set",
                symbols: Collection[str] | None = None, relational: float = 0.0) -> ReferenceTask:
    """A "Show me r." task; the reading does not touch ``rng``, so every reading sees the same stream.
    With probability ``relational`` r carries a PP (no draw at all when it is 0); a scene where no
    relational expression refers gets a plain one."""
    ref = None
    if relational > 0 and rng.random() < relational:
        ref = sample_relational_refexpr(world, rng, quantifier_prob, lexicon, symbols=symbols)
    if ref is None:
        ref = sample_refexpr(world, rng, quantifier_prob, lexicon, symbols=symbols)
    return ReferenceTask(index, world.scene_id, ref, render(ShowMe(ref), lexicon),
                         candidates(ref, world.model), a_referent)


@dataclass(frozen=True)
class RearrangementTask:
    """One "Move r_direct <relation> r_indirect." task (docs/method.md, Protocols)."""

    index: int
    scene_id: int
    target: RefExpr
    relation: str
    landmark: RefExpr
    text: str
    known_landmark: bool = False  # the learner is told r_indirect's referent (the basket of a put task)

    @property
    def instruction(self) -> Move:
        return Move(self.target, self.relation, self.landmark)

    @classmethod
    def make(cls, index: int, scene_id: int, target: RefExpr, relation: str, landmark: RefExpr,
             lexicon: Lexicon | None = None) -> RearrangementTask:
        return cls(index, scene_id, target, relation, landmark, render(Move(target, relation, landmark), lexicon))
