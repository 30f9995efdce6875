"""The possible answers of an action, each analysed as the agent *decides* (docs/method.md, Dialogue).

For a question: one answer per candidate referent of its expression among the scene's objects
(:mod:`itl.dialogue.referents`), or "Yes." / "No." for a clarification; for the act on "Show me r.": one
per candidate referent of r (the teacher's feedback reveals it).  Each answer carries the formula the
learner would add — ξ_sem or ξ_base of the designation, per the agent's ``decision`` switch — and
P(φ) = CON_{w_g}(φ | b) normalised over the enumerated answers; answers of probability zero are never
enumerated.  Under ξ_sem the answers of a referential question are the mutually exclusive events "D is
the referent" and P is the candidate's own probability (for `a` read as a set, where the stored ξ is
only ∧_{o∈D} φ[x/o], P is still that of the event); under ξ_base (weaker formulas that overlap) P is
CON(ξ_base) normalised.

:func:`stored_answer` is the formula an agent *stores* after a real answer (its ``grounding`` switch).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from itl.analysis.clarification import clarification_answer
from itl.analysis.reference import xi
from itl.belief.state import Belief
from itl.dialogue.referents import CandidateReferent, satisfier_sets, single_satisfiers
from itl.errors import ItlError
from itl.language.messages import (
    Answer,
    ClarificationQuestion,
    ExplorationQuestion,
    Message,
    NoHereItIs,
    Shown,
)
from itl.logic.formula import Formula, RefExpr
from itl.logic.propositional import instantiate_ref
from itl.logic.quantifiers import Quantifier
from itl.logic.simplify import mk_and, mk_not


@dataclass(frozen=True)
class PossibleAnswer:
    """One answer the teacher may give: what it would say, the formula the learner would add, P(φ)."""

    reply: Message
    formula: Formula
    probability: float


@dataclass(frozen=True)
class PerExpression:
    """An act's possible outcomes per referential expression: one group per expression, each normalised
    over its own candidate referents (a fixed expression's group is empty).  The act's I is the mean of
    the groups' expected information gains (the ``act-eig`` reading ``mean``)."""

    groups: tuple[tuple[PossibleAnswer, ...], ...]

    def __len__(self) -> int:
        return sum(len(g) for g in self.groups)


def _normalised(items: Sequence[tuple[Message, Formula, float]]) -> list[PossibleAnswer]:
    total = sum(w for _, _, w in items)
    if not total > 0.0:
        raise ItlError("no possible answer has non-zero probability under the belief")
    return [PossibleAnswer(m, f, w / total) for m, f, w in items if w > 0.0]


def _referent_answers(belief: Belief, ref: RefExpr, semantic: bool, found: Sequence[CandidateReferent],
                      reply: type[Message]) -> list[PossibleAnswer]:
    items = []
    for c in found:
        f = xi(ref, c.objects, belief.objects, semantic=semantic)
        # under ξ_sem the answers are the (exclusive) events "D is the referent", whose probability the
        # search found; ξ_base is weaker and overlaps: its own CON
        w = c.probability if semantic else belief.con(f)
        items.append((reply(pointing=c.objects), f, w))
    return _normalised(items)


def referent_candidates(belief: Belief, ref: RefExpr, a_referent: str = "set", given: Formula | None = None
                        ) -> list[CandidateReferent]:
    """The candidate referents of r: single satisfiers for `a` under ``member``, else satisfier sets
    (`a` under ``set`` reads as the set of all satisfiers); probabilities joint with ``given`` if any."""
    if ref.quantifier.kind == "a":
        if a_referent == "member":
            return single_satisfiers(belief, ref, given=given)
        return satisfier_sets(belief, ref, Quantifier("every"), given=given)
    return satisfier_sets(belief, ref, given=given)


def question_answers(belief: Belief, question: Message, analysis: str) -> list[PossibleAnswer]:
    """The possible answers of a question under the decision ``analysis`` ("sem" or "base")."""
    semantic = _semantic(analysis)
    if isinstance(question, ClarificationQuestion):
        (obj,) = question.pointing
        yes = clarification_answer(question.ref, obj, True, belief.objects)
        no = clarification_answer(question.ref, obj, False, belief.objects)
        return _normalised([(Answer(True, pointing=()), yes, belief.con(yes)),
                            (Answer(False, pointing=()), no, belief.con(no))])
    if not isinstance(question, ExplorationQuestion):
        raise TypeError(f"not a question: {question!r}")
    ref = question.ref
    found = single_satisfiers(belief, ref) if ref.quantifier.kind == "a" else satisfier_sets(belief, ref)
    return _referent_answers(belief, ref, semantic, found, Shown)


def act_answers(belief: Belief, ref: RefExpr, analysis: str, a_referent: str = "set") -> list[PossibleAnswer]:
    """The possible outcomes of acting on "Show me r.": one per candidate referent R of r, the learner
    then adding ξ(r, R) (as :meth:`itl.interaction.agent.Agent.analyse` does)."""
    return _referent_answers(belief, ref, _semantic(analysis), referent_candidates(belief, ref, a_referent),
                             NoHereItIs)


def referent_formula(ref: RefExpr, designated: Sequence[str], objects: Sequence[str], a_referent: str = "set"
                     ) -> Formula | None:
    """The formula true exactly when ``designated`` is r's true referent (None: it cannot be): ξ_sem(r, D)
    for `every` / `the n`; for `a` under ``set`` all satisfiers are D; under ``member`` D = {o}, φ[x/o]."""
    d = list(designated)
    q = ref.quantifier
    if not d:
        return None
    if q.kind == "a":
        if a_referent == "member":
            return instantiate_ref(ref, d[0], objects) if len(d) == 1 else None
        phis = {o: instantiate_ref(ref, o, objects) for o in objects}
        return mk_and(*(phis[o] if o in d else mk_not(phis[o]) for o in objects))
    if q.kind == "the" and len(d) != q.n or q.kind == "both" and len(d) != 2:
        return None
    return xi(ref, d, objects, semantic=True)


def stored_answer(question: Message, reply: Message, objects: Sequence[str], semantic: bool) -> Formula:
    """What the learner adds after the teacher's real answer: ξ(r_exp, D) for "Here it is." (ξ_sem or
    ξ_base per the agent's grounding), p(o) / ¬p(o) after "Yes." / "No."."""
    if isinstance(question, ClarificationQuestion):
        if not isinstance(reply, Answer):
            raise ItlError(f"a clarification question is answered by Yes. or No., not {type(reply).__name__}")
        return clarification_answer(question.ref, question.pointing[0], reply.yes, objects)
    if isinstance(question, ExplorationQuestion):
        if not reply.pointing:
            raise ItlError("an exploration question is answered by pointing at its referent")
        return xi(question.ref, reply.pointing, objects, semantic=semantic)
    raise TypeError(f"not a question: {question!r}")


def _semantic(analysis: str) -> bool:
    if analysis not in ("sem", "base"):
        raise ItlError(f"decision analysis must be sem or base, not {analysis!r}")
    return analysis == "sem"


__all__ = ["PerExpression", "PossibleAnswer", "act_answers", "question_answers", "referent_formula", "stored_answer"]
