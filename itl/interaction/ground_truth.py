"""The ground truth the simulated teacher knows: the readings of referential expressions in the true model of
the (possibly changing) world, and what is still to be moved in a rearrangement (docs/method.md, Protocols)."""

from __future__ import annotations

from collections.abc import Iterable

from itl.analysis.readings import check_a_referent
from itl.interaction.tasks import RearrangementTask
from itl.language.generator import describe
from itl.language.messages import Correct, Message, NoHereItIs
from itl.logic.formula import RefExpr
from itl.logic.model import Model
from itl.logic.quantifiers import Quantifier
from itl.logic.semantics import candidates, first_referent_set, is_referent_set, referents


class GroundTruth:
    """Ground-truth readings of referential expressions in a model (what the simulated teacher knows)."""

    def __init__(self, model: Model):
        self.model = model
        self._order = {o: i for i, o in enumerate(model.objects)}

    def referent(self, ref: RefExpr) -> frozenset[frozenset[str]]:
        return referents(ref, self.model)

    def satisfiers(self, ref: RefExpr) -> frozenset[str]:
        """O': the objects that truly satisfy the restrictor."""
        return candidates(ref, self.model)

    def designation(self, ref: RefExpr) -> frozenset[str]:
        """What the teacher points at: the first referent set in object order.

        For `the n` / `every` that is the whole (unique) referent; for `a` the first true satisfier.
        """
        first = first_referent_set(ref.quantifier, self.satisfiers(ref), self.model.objects)
        if first is None:
            raise ValueError(f"'{ref}' does not refer in the ground-truth scene")
        return first

    def shown(self, ref: RefExpr, a_referent: str = "set") -> frozenset[str]:
        """What the answer to "Show me r." designates: for `a` under ``"set"`` every true satisfier
        (R = {{o} : o satisfies φ}, pointed at together), otherwise :meth:`designation`."""
        check_a_referent(a_referent)
        if ref.quantifier.kind == "a" and a_referent == "set":
            sat = self.satisfiers(ref)
            if not sat:
                raise ValueError(f"'{ref}' does not refer in the ground-truth scene")
            return sat
        return self.designation(ref)

    def is_correct(self, ref: RefExpr, pointed: Iterable[str], a_referent: str = "set") -> bool:
        """The pointing is r's referent: for `a` under ``"set"`` R̂ = Φ(r)^M as sets of sets, i.e. the
        pointed objects are exactly the true satisfiers (and there is one); otherwise the pointing is
        one of the true referent sets (for `a`: one true satisfier)."""
        check_a_referent(a_referent)
        p = frozenset(pointed)
        if ref.quantifier.kind == "a" and a_referent == "set":
            sat = self.satisfiers(ref)
            return bool(sat) and p == sat
        return is_referent_set(ref.quantifier, self.satisfiers(ref), p)

    def ordered(self, objects: Iterable[str]) -> tuple[str, ...]:
        return tuple(sorted(objects, key=self._order.__getitem__))

    def feedback(self, ref: RefExpr, pointed: Iterable[str], a_referent: str = "set") -> Message:
        """"Correct." or "No. Here it is." pointing at what the answer should have shown."""
        if self.is_correct(ref, pointed, a_referent):
            return Correct()
        return NoHereItIs(pointing=self.ordered(self.shown(ref, a_referent)))

    def full_description(self, obj: str) -> RefExpr:
        """`a` + every true label of ``obj`` ("a dotted red cube")."""
        labels = [p for p, ext in self.model.unary.items() if obj in ext]
        return describe(Quantifier("a"), labels).to_refexpr()


def in_place(task: RearrangementTask, obj: str, truth: GroundTruth) -> bool:
    """``obj`` stands in the task's relation to every member of some true referent set of the landmark."""
    rel = truth.model.binary.get(task.relation, frozenset())
    return any(all((obj, lm) in rel for lm in s) for s in truth.referent(task.landmark))


def still_to_move(task: RearrangementTask, truth: GroundTruth) -> str | None:
    """None if the task is done (some true referent set of the target is wholly in place), else the
    first true direct object (object order) that is not yet in place."""
    sets = truth.referent(task.target)
    if any(all(in_place(task, o, truth) for o in s) for s in sets):
        return None
    pending = [o for o in truth.ordered(truth.satisfiers(task.target)) if not in_place(task, o, truth)]
    return pending[0] if pending else truth.ordered(truth.satisfiers(task.target))[0]
