"""Rearrangement tasks (docs/method.md, Protocols): "Move r_direct <relation> r_indirect." and the fruit domain's "Put r
inside the basket.", sampled from (or fixed on) the ground truth.

A sampled move task satisfies what the protocol asks of it, checked on the world as built:
- both referential expressions refer (no PPs); their quantifiers are drawn as for "Show me r." (``quantifiers``
  ``protocol``: `every` / `the n` with the quantifier probability, else `a`) or as the authors' code draws the
  rearrangement instructions' (``code``: only `a` / `the n`, `the n` with probability 0.5, the quantifier
  probability unused);
- the referents do not overlap: no object satisfies both restrictors (so Φ(t)'s disjointness is true);
- the task is not already done: no true referent set of r_direct stands in the relation to a true
  landmark set (the teacher's :func:`~itl.interaction.teacher.still_to_move` is not None);
- it can be done: every true direct object has a collision-free pose in the relation to the extreme
  true landmark (:func:`extreme_landmark`), as the simulator samples it.
Sampling draws only from the run's RNG, so a stream is determined by (seed, run).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from itl.errors import ItlError
from itl.interaction.ground_truth import GroundTruth, still_to_move
from itl.interaction.tasks import QUANTIFIER_MIXES, RearrangementTask, sample_refexpr
from itl.interaction.world import Box, World
from itl.language.lexicon import Lexicon
from itl.language.messages import THE_BASKET, Move, Put, render
from itl.logic.formula import RefExpr
from itl.logic.model import MOVE_RELATIONS
from itl.logic.semantics import candidates, first_referent_set, is_referent_set


@dataclass(frozen=True)
class PutTask(RearrangementTask):
    """"Put r inside the basket." — a rearrangement whose relation is ``inside`` and landmark the basket."""

    @property
    def instruction(self) -> Put:  # type: ignore[override]
        return Put(self.target, self.landmark)

    @classmethod
    def put(cls, index: int, scene_id: int, target: RefExpr, lexicon: Lexicon | None = None,
            known_landmark: bool = False) -> PutTask:
        """``known_landmark``: the basket is known and fixed (the learner is told which object it is)."""
        return cls(index, scene_id, target, "inside", THE_BASKET, render(Put(target), lexicon), known_landmark)


def extreme_landmark(relation: str, landmarks: frozenset[str] | set[str], boxes: Mapping[str, Box]) -> str:
    """The landmark whose box bounds the relation's region: an object left of it is left of every
    landmark (left: least x0; right: greatest x1; behind: least y0; front: greatest y1; ties within the
    tolerance of docs/method.md (Decisions and ties): the first id in sorted order)."""
    if not landmarks:
        raise ValueError("no landmark")
    from itl_sims.relations import geometry

    relation = geometry(relation)
    key = {"left": lambda o: boxes[o][0], "right": lambda o: -boxes[o][2],
           "behind": lambda o: boxes[o][1], "front": lambda o: -boxes[o][3]}.get(relation, lambda o: 0.0)
    from itl.ties import best

    return best(sorted(landmarks), key, lowest=True, context=f"planner: extreme landmark ({relation})")


def true_sets(task: RearrangementTask, world: World, predicted: tuple[frozenset[str], frozenset[str]]
              ) -> tuple[frozenset[str], frozenset[str]]:
    """The true direct and indirect referents to score ``predicted`` against (docs/method.md, Protocols, Scores): a
    predicted set that is a true referent set counts as the truth (`a`: any one satisfier), otherwise
    the first true referent set in object order."""
    out = []
    for ref, pred in zip((task.target, task.landmark), predicted, strict=True):
        sat = candidates(ref, world.model)
        if is_referent_set(ref.quantifier, sat, pred):
            out.append(frozenset(pred))
        else:
            out.append(first_referent_set(ref.quantifier, sat, world.objects) or frozenset())
    return out[0], out[1]


def feasible(world: World, target: RefExpr, relation: str, landmark: RefExpr) -> bool:
    """Every true direct object can be placed in the relation to the first true landmark set."""
    model = world.model
    lm_set = first_referent_set(landmark.quantifier, candidates(landmark, model), model.objects)
    if not lm_set:
        return False
    anchor = extreme_landmark(relation, lm_set, world.bboxes) if world.bboxes else sorted(lm_set)[0]
    return all(world.can_place(o, relation, anchor) for o in candidates(target, model))


def sample_move_task(world: World, index: int, rng: np.random.Generator, quantifier_prob: float,
                     lexicon: Lexicon | None = None, max_tries: int = 200,
                     quantifiers: str = "protocol") -> RearrangementTask | None:
    """A "Move r1 <rel> r2." task meeting the module's conditions, or None if ``max_tries`` draws fail;
    ``quantifiers``: protocol | code (the module docstring)."""
    if quantifiers not in QUANTIFIER_MIXES:
        raise ItlError(f"move-quantifiers must be one of {', '.join(QUANTIFIER_MIXES)}, not {quantifiers!r}")
    model = world.model
    for _ in range(max_tries):
        target = sample_refexpr(world, rng, quantifier_prob, lexicon, mix=quantifiers)
        landmark = sample_refexpr(world, rng, quantifier_prob, lexicon, mix=quantifiers)
        relation = MOVE_RELATIONS[int(rng.integers(len(MOVE_RELATIONS)))]
        if candidates(target, model) & candidates(landmark, model):
            continue
        task = RearrangementTask(index, world.scene_id, target, relation, landmark, "")
        if still_to_move(task, GroundTruth(model)) is None or not feasible(world, target, relation, landmark):
            continue
        return RearrangementTask(index, world.scene_id, target, relation, landmark,
                                 render(Move(target, relation, landmark), lexicon))
    return None
