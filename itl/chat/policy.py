"""The learner's question policy in the chat: the experiments' one policy (:mod:`itl.interaction.question_policy`).

``itl chat --question-policy eig`` (the default) is the dialogue policy of docs/method.md, Dialogue: before
acting on "Show me r." or a move task the learner asks the question of largest Q = θ1·I[b, a] + θ2·E[R(a)]
among exactly the simulated dialogue's candidates, greedily; θ is the thesis's for the agent's decision
analysis (θ_sem = [0.2, 1.5], θ_base = [0.2, 1.0], as ``itl experiment dialogue --theta thesis``) unless
``itl chat --theta FILE`` gives a theta.json of ``itl train dialogue``.  ``never`` never asks; ``fixed``
asks each of the task's own expressions once before acting.  The person's answers are analysed by
:meth:`itl.interaction.agent.Agent.analyse`, as the simulated teacher's are.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from itl.errors import ItlError
from itl.interaction.agent import AgentSpec, agent_spec
from itl.interaction.question_policy import QuestionPolicy, make_question_policy


def theta_from_file(values: Mapping[str, Sequence[float]], agent: str) -> dict[str, tuple[float, float]]:
    """θ for ``agent``'s decision analysis from a theta.json's agent → [θ1, θ2] (``itl train dialogue``)."""
    spec = agent_spec(agent)
    if agent not in values:
        raise ItlError(f"the θ file gives no θ for agent {agent} (it has {', '.join(sorted(values)) or 'none'})")
    t = values[agent]
    if not (isinstance(t, list | tuple) and len(t) == 2 and all(isinstance(x, int | float) for x in t)):
        raise ItlError(f"θ of {agent} must be two numbers, got {t!r}")
    if spec.decision is None:
        raise ItlError(f"agent {agent} takes no decisions; a θ does not apply")
    return {spec.decision: (float(t[0]), float(t[1]))}


def chat_policy(name: str, spec: AgentSpec, theta: Mapping[str, Sequence[float]] | None = None,
                a_referent: str = "set") -> QuestionPolicy:
    """The chat learner's question policy ``name`` (eig | never | fixed); ``theta`` per decision analysis."""
    if theta is not None and spec.decision is not None and spec.decision not in theta:
        raise ItlError(f"no θ for decision analysis {spec.decision!r} (agent {spec.name}); "
                       f"the θ given covers {', '.join(sorted(theta)) or 'nothing'}")
    chosen = theta[spec.decision] if theta is not None and spec.decision is not None else None
    return make_question_policy(name, spec, theta=chosen, a_referent=a_referent)
