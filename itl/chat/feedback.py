"""What the person's feedback on the learner's answer to "Show me r." adds to Δ (DESIGN §4).

- "Correct." ⇒ ξ(r, D) with D the learner's own pointing; "No. Here it is." pointing at D ⇒ ξ(r, D)
  (ξ_sem or ξ_base by the agent's switches) — the same analysis :meth:`Agent.observe_reference`
  makes of the simulated teacher's feedback;
- "No. This is r_corr." pointing at D (a person may correct by naming what the learner pointed at)
  ⇒ ξ(r_corr, D) ∧ ¬φ_r[x/o] for every o ∈ D the learner had pointed at: the coherence entailment
  of a correction, as after a pick (the correction says the pointed object is not what was asked);
  an object the learner did not point at only gets ξ(r_corr, ·).  An agent without an analysis of
  corrections (π_mix1, π_mix2) stores nothing; one without the coherence conjunct keeps ξ(r_corr, D).
"""

from __future__ import annotations

from itl.analysis.reference import xi
from itl.interaction.agent import Agent
from itl.language.messages import Correct, HereItIs, Message, PointAnswer, ThisIs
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
