"""The simulated teacher: an oracle that knows the ground-truth model and answers truthfully (DESIGN §9)."""

from __future__ import annotations

from collections.abc import Iterable

from itl.language.messages import Correct, HereItIs, Message
from itl.logic.formula import RefExpr
from itl.logic.model import Model
from itl.logic.semantics import candidates, first_referent_set, is_referent_set, referents


class Teacher:
    """Judges the learner's pointing against the true referent and points at the truth when wrong."""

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

    def is_correct(self, ref: RefExpr, pointed: Iterable[str]) -> bool:
        """The pointing is one of the true referent sets."""
        return is_referent_set(ref.quantifier, self.satisfiers(ref), frozenset(pointed))

    def feedback(self, ref: RefExpr, pointed: Iterable[str]) -> Message:
        """"Correct." or "No. Here it is." with the true designation."""
        if self.is_correct(ref, pointed):
            return Correct()
        return HereItIs(pointing=tuple(sorted(self.designation(ref), key=self._order.__getitem__)))
