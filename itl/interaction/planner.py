"""The rearrangement planner (docs/method.md, Protocols): from the learner's MAP model M̂ = MAP_{w_g}(b) to pick / place steps.

The plan picks each believed direct object o ∈ Φ(r_direct)^{M̂} and places it in the relation to the
believed landmarks Φ(r_indirect)^{M̂}, then says "I have finished the task.".  One place satisfies the
relation to every landmark at once when it is made relative to the *extreme* landmark
(:func:`~itl.interaction.move_tasks.extreme_landmark`: left of the leftmost one is left of all); the
pose itself is sampled collision-free inside the relation's region by the world (the simulator's
:func:`itl_sims.relations.sample_placement`: kinematic, or executed by the Panda with IK).  A direct object
the learner already sees in the relation (observed relations) is not moved again.

When a quantifier admits several referent sets in M̂ (`a`), the plan takes the set whose members have
the largest summed posterior of φ (ties, see docs/method.md (Decisions and ties): the set whose sorted
scene positions come first), as :meth:`Belief.predict_referent` does.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from itl.belief.state import Belief
from itl.interaction.actions import Pick, Place
from itl.interaction.move_tasks import extreme_landmark
from itl.interaction.world import Box
from itl.language.messages import Finished
from itl.logic.atoms import atom_key
from itl.logic.formula import Formula, RefExpr
from itl.logic.model import Model
from itl.logic.propositional import instantiate_ref
from itl.logic.semantics import referents
from itl.ties import best

Step = Pick | Place | Finished


@dataclass(frozen=True)
class Plan:
    """What the learner believes (direct objects, landmarks) and the steps that follow from it."""

    direct: frozenset[str]
    landmarks: frozenset[str]
    relation: str
    anchor: str | None  # the landmark every place is made relative to
    steps: tuple[Step, ...]


def believed_referent(belief: Belief, ref: RefExpr, model: Model, given: Formula | None = None) -> frozenset[str]:
    """r's referent in M̂; among several sets the one with the largest summed posterior of φ."""
    sets = referents(ref, model)
    if len(sets) <= 1:
        return next(iter(sets), frozenset())
    objects = belief.objects
    members = sorted({o for s in sets for o in s}, key=objects.index)
    theory = belief.theory if given is None else belief.theory.conjoin(given, source="instruction")
    weights = belief.weights("grounded")
    post = {o: theory.probability(instantiate_ref(ref, o, objects), weights=weights) for o in members}
    ordered = sorted(sets, key=lambda s: sorted(objects.index(o) for o in s))  # canonical: earliest objects
    return best(ordered, lambda s: sum(post[o] for o in sorted(s, key=objects.index)),
                context="planner: summed posterior over r's referent sets")


def make_plan(belief: Belief, target: RefExpr, relation: str, landmark: RefExpr, boxes: Mapping[str, Box],
              given: Formula | None = None) -> Plan:
    """The plan from M̂ = MAP_{w_g}(b) (∧ ``given``, the instruction's Φ(t) when it is not stored)."""
    model = belief.map_model("grounded", given=given)
    direct = believed_referent(belief, target, model, given)
    landmarks = believed_referent(belief, landmark, model, given) - direct
    if not landmarks:
        return Plan(direct, landmarks, relation, None, (Finished(),))
    anchor = extreme_landmark(relation, landmarks, boxes) if boxes else sorted(landmarks, key=belief.objects.index)[0]
    observed = belief.relations
    steps: list[Step] = []
    for o in sorted(direct, key=belief.objects.index):
        if o == anchor or atom_key(relation, o, anchor) in observed:
            continue
        steps += [Pick(o), Place(relation, anchor)]
    return Plan(direct, landmarks, relation, anchor, (*steps, Finished()))
