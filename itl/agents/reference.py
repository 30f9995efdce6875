"""Agents for reference resolution under unawareness: π_sem and π_base (DESIGN §9, §11).

Both agents answer "Show me r." with the referent of r in their MAP model of Δ ∧ Φ(t) under the
grounded weights (Φ(t), the instruction's truth condition, is conjoined hypothetically: it selects
the referent but is not stored).  They differ only in how the teacher's answer is analysed:
π_sem stores ξ_sem(r, D) (with the quantifier's consequences for the rest of the scene),
π_base stores ξ_base(r, D) (the designated objects satisfy φ, nothing more).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from itl.analysis.reference import xi
from itl.analysis.task import task_theory
from itl.belief.state import Belief
from itl.language.messages import Correct, Message, PointAnswer
from itl.logic.formula import OBJECT, RefExpr
from itl.logic.model import Model
from itl.logic.propositional import instantiate_ref
from itl.logic.semantics import candidates, count_referents, referents
from itl.world import World

AGENT_KINDS = {"sem": True, "base": False}


def ref_symbols(ref: RefExpr) -> list[str]:
    """Unary content symbols of an expression, in order of first occurrence (not `object`)."""
    seen: list[str] = []
    for a in ref.rstr.atoms():
        if len(a.args) == 1 and a.pred != OBJECT and a.pred not in seen:
            seen.append(a.pred)
    return seen


@dataclass
class ReferenceAgent:
    """A learner with a lifelong belief; ``semantic`` selects FSA (π_sem) or base analysis (π_base)."""

    name: str
    semantic: bool
    tau: float = 0.65
    priors: Mapping[str, float] = field(default_factory=dict)
    belief: Belief | None = None
    updates: int = 0

    @classmethod
    def make(cls, name: str, tau: float = 0.65, priors: Mapping[str, float] | None = None) -> ReferenceAgent:
        if name not in AGENT_KINDS:
            raise ValueError(f"unknown agent {name!r}; expected one of {', '.join(AGENT_KINDS)}")
        return cls(name, AGENT_KINDS[name], tau, dict(priors or {}))

    def start_scene(self, world: World) -> None:
        """A new environment: Δ resets, vocabulary and support memory persist."""
        if self.belief is None:
            self.belief = Belief(world.objects, world.embeddings, tau=self.tau, priors=dict(self.priors),
                                 relations=world.relation_atoms())
        else:
            self.belief.new_scene(world.objects, world.embeddings, relations=world.relation_atoms())

    def _require(self) -> Belief:
        if self.belief is None:
            raise RuntimeError(f"agent {self.name}: start_scene() first")
        return self.belief

    def predict(self, ref: RefExpr) -> frozenset[str]:
        """The designation the learner points at for "Show me r."."""
        b = self._require()
        b.extend_vocabulary(ref_symbols(ref))
        objects = b.objects
        weights = b.weights("grounded")
        theory = b.theory.conjoin(task_theory(ref, objects), source="instruction")
        assignment, _ = theory.mpe(weights=weights)
        true = [a for a, v in assignment.items() if v] + sorted(b.relations)
        model = Model.from_atoms(objects, true)
        count = count_referents(ref, model)  # never enumerate: the sets are not needed beyond one
        if count == 0:
            return frozenset()
        if count == 1:
            return next(iter(referents(ref, model)))
        # `a` (or another quantifier admitting several sets): point at the member of the predicted
        # referent with the highest posterior of φ; ties to the first object.  With two sets or more,
        # every candidate is in one of them.
        members = sorted(candidates(ref, model), key=objects.index)
        post = {o: theory.probability(instantiate_ref(ref, o, objects), weights=weights) for o in members}
        best = max(members, key=lambda o: (post[o], -objects.index(o)))
        return frozenset({best})

    def answer(self, ref: RefExpr) -> PointAnswer:
        pointed = self.predict(ref)
        objects = self._require().objects
        return PointAnswer(pointing=tuple(sorted(pointed, key=objects.index)))

    def observe(self, ref: RefExpr, pointed: Sequence[str], feedback: Message, source: str | None = None) -> None:
        """Update with ξ(r, D), D = the learner's own pointing after "Correct.", else the teacher's."""
        b = self._require()
        designated = list(pointed) if isinstance(feedback, Correct) else list(feedback.pointing)
        b.update(xi(ref, designated, b.objects, semantic=self.semantic), source=source)
        self.updates += 1
