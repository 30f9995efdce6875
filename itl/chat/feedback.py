"""What the person's feedback on the learner's answer to "Show me r." adds to Δ (docs/method.md, Analyses).

- "Correct." ⇒ ξ(r, D) with D the learner's own pointing; "No. Here it is." pointing at D ⇒ ξ(r, D)
  (ξ_sem or ξ_base by the agent's switches) — the same analysis :meth:`Agent.observe_reference`
  makes of the simulated teacher's feedback;
- "No. This is r_corr." pointing at D (a person may correct by naming what the learner pointed at)
  ⇒ ξ(r_corr, D) ∧ ¬φ_r[x/o] for every o ∈ D the learner had pointed at: the coherence entailment
  of a correction, as after a pick (the correction says the pointed object is not what was asked);
  an object the learner did not point at only gets ξ(r_corr, ·).  An agent without an analysis of
  corrections (π_mix1, π_mix2) stores nothing; one without the coherence conjunct keeps ξ(r_corr, D).

During a move task the learner's own :class:`~itl.interaction.rearrangement.RearrangementSession` stores ζ
after a correction; :func:`move_correction_formula` is the same formula, computed beforehand so that a
correction contradicting Δ is refused before the move is undone.
"""

from __future__ import annotations

from itl.analysis.correction import correction
from itl.analysis.reference import xi
from itl.interaction.actions import Pick, Place
from itl.interaction.agent import Agent
from itl.language.messages import Correct, HereItIs, Message, Move, PointAnswer, ThisIs
from itl.logic.formula import Formula, RefExpr
from itl.logic.propositional import instantiate_ref
from itl.logic.simplify import mk_and, mk_not


def feedback_formula(agent: Agent, ref: RefExpr, said: PointAnswer, reply: Message) -> Formula | None:
    """The formula the agent stores for ``reply`` to its answer ``said`` (None: it stores nothing)."""
    b = agent.belief
    if b is None:
        return None
    spec = agent.spec
    if isinstance(reply, Correct | HereItIs):
        if not spec.stores_answers:
            return None
        designated = said.pointing if isinstance(reply, Correct) else reply.pointing
        return xi(ref, designated, b.objects, semantic=spec.semantic)
    if isinstance(reply, ThisIs):
        if spec.correction_coherence is None:
            return None
        said_of = xi(reply.ref, reply.pointing, b.objects, semantic=spec.semantic)
        if not spec.correction_coherence:
            return said_of
        wrong = [mk_not(instantiate_ref(ref, o, b.objects)) for o in reply.pointing if o in said.pointing]
        return mk_and(said_of, *wrong)
    raise TypeError(f"{reply!r} is not feedback on an answer")


def move_correction_formula(agent: Agent, task: Move, said: object, reply: ThisIs) -> Formula | None:
    """ζ of "No. This is r_corr." pointing at o after a pick (o is not r_direct), a place (o is not
    r_indirect) or "I have finished the task." — what RearrangementSession.observe stores."""
    b, spec = agent.belief, agent.spec
    if b is None or spec.correction_coherence is None:
        return None
    (obj,) = reply.pointing
    wrong = task.target if isinstance(said, Pick) else task.landmark if isinstance(said, Place) else None
    return correction(reply.ref, obj, b.objects, wrong, semantic=spec.semantic,
                      with_coherence=spec.correction_coherence)
