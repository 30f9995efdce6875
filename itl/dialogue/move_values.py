"""The dialogue policy (docs/method.md, Dialogue) deciding a rearrangement task: "Before that, show me r_show." or act.

A rearrangement act — "Okay. Let's try to execute the task." and the plan from M̂ — concerns two
referents at once, so :meth:`Policy.decide` gets its quantities from here (the questions' are the
dialogue protocol's, one referent each):

- E[R(act)] = 2·CON_{w_g}(D̂ is r_direct's referent ∧ L̂ is r_indirect's referent | b) − 1 with D̂, L̂
  the plan's (the authors' code: the conjunction over both referents); each
  event is ξ_sem (:func:`~itl.dialogue.answers.referent_formula`) for every agent, as in the dialogue
  protocol, with `a` read as *one* satisfier (``member``: a move task is done by moving any one of
  them, :func:`~itl.interaction.teacher.still_to_move`) | ``model``: 2·CON(Ψ(MAP_{w_g}(b)) | b) − 1;
- the act's answers (reading ``act-eig``): ``pairs`` — one per candidate referent *pair* (D, L) (the
  teacher's monitoring reveals what had to be moved where) with non-zero joint probability, found by
  the referent search of :mod:`itl.dialogue.referents` for r_indirect conditioned on "D is r_direct's
  referent"; each adds ξ(r_direct, D) ∧ ξ(r_indirect, L) in the agent's decision analysis, P
  normalised over the pairs as for one referent (:mod:`itl.dialogue.answers`: the joint event's
  probability under ξ_sem, the formula's own CON under ξ_base); ``mean`` — per expression
  (:class:`~itl.dialogue.answers.PerExpression`): r_direct's candidates D, each adding ξ(r_direct, D),
  and r_indirect's own candidates L, each adding ξ(r_indirect, L), so the act's I is the mean of the two
  expressions' gains (the authors' code); a known landmark (the basket, when fixed) has no answers and
  gains 0.  Per expression costs one referent search each, no pair product.

The question policy (:mod:`itl.interaction.question_policy`) weighs the act by these quantities against
the questions "Before that, show me r_show." of :class:`~itl.interaction.move_session.MoveSession`.
"""

from __future__ import annotations

from collections.abc import Sequence

from itl.analysis.reference import xi
from itl.belief.state import Belief
from itl.dialogue.answers import (
    PerExpression,
    PossibleAnswer,
    _normalised,
    act_answers,
    referent_candidates,
    referent_formula,
)
from itl.dialogue.quantities import ACT_EIGS, check_choice, model_value
from itl.language.messages import NoHereItIs
from itl.logic.formula import RefExpr
from itl.logic.simplify import mk_and

MOVE_A_REFERENT = "member"  # "move a red cube ...": any one red cube will do


def move_act_value(belief: Belief, target: RefExpr, landmark: RefExpr, direct: Sequence[str],
                   landmarks: Sequence[str], how: str = "referent") -> float:
    """E[R(act)] of a plan moving ``direct`` in relation to ``landmarks`` (−1 if they cannot be the
    referents, e.g. the plan found no landmark)."""
    if how == "model":
        return model_value(belief)
    check_choice("act-value", how, ("referent", "model"))
    objects = belief.objects
    d = referent_formula(target, sorted(direct, key=objects.index), objects, MOVE_A_REFERENT)
    lm = referent_formula(landmark, sorted(landmarks, key=objects.index), objects, MOVE_A_REFERENT)
    return -1.0 if d is None or lm is None else 2.0 * belief.con(mk_and(d, lm)) - 1.0


def move_act_answers(belief: Belief, target: RefExpr, landmark: RefExpr, analysis: str, act_eig: str = "mean",
                     landmark_known: bool = False) -> list[PossibleAnswer] | PerExpression:
    """The act's possible outcomes: under ``pairs`` one per (D, L) with CON(D is r_direct's ∧ L is
    r_indirect's referent) > 0; under ``mean`` per expression, r_indirect's group empty when
    ``landmark_known``."""
    if check_choice("act-eig", act_eig, ACT_EIGS) == "mean":
        direct = tuple(act_answers(belief, target, analysis, MOVE_A_REFERENT))
        indirect = () if landmark_known else tuple(act_answers(belief, landmark, analysis, MOVE_A_REFERENT))
        return PerExpression((direct, indirect))
    semantic = check_choice("decision analysis", analysis, ("sem", "base")) == "sem"
    objects = belief.objects
    items = []
    for d in referent_candidates(belief, target, MOVE_A_REFERENT):
        event = referent_formula(target, d.objects, objects, MOVE_A_REFERENT)
        for lm in referent_candidates(belief, landmark, MOVE_A_REFERENT, given=event):
            f = mk_and(xi(target, d.objects, objects, semantic), xi(landmark, lm.objects, objects, semantic))
            items.append((NoHereItIs(pointing=(*d.objects, *lm.objects)), f,
                          lm.probability if semantic else belief.con(f)))
    return _normalised(items)
