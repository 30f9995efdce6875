"""Where the learner's dialogue policy plugs into the chat: ask a question before acting, or act.

The chat calls ``policy.question(agent, instruction, asked)`` after every "Show me r." instruction and
after every answer; a message ("Before that, show me R." / "Before that, is this R?" pointing at an
object) is said to the person, None means act now.

- :class:`EIGQuestions` (the default, ``--questions eig``) is the dialogue policy of docs/method.md, Dialogue
  (:mod:`itl.dialogue`): the candidates are exactly the simulated dialogue's —
  :meth:`itl.dialogue.learner.DialogueLearner.candidates`, the act first, then every exploration and
  clarification question of r not yet asked in this task — and :meth:`itl.dialogue.policy.Policy.decide`
  picks the one of largest Q = θ1·I[b, a] + θ2·E[R(a)], greedily.  θ defaults to the thesis's for the
  agent's decision analysis (θ_sem = [0.2, 1.5], θ_base = [0.2, 1.0], as ``itl experiment dialogue
  --theta thesis``); ``itl chat --theta FILE`` takes a theta.json of ``itl train dialogue``.
- :class:`ActDirectly` (``--questions never``) never asks.

The answers are stored with the same analyses the simulated teacher's answers get (docs/method.md, Analyses):
:func:`itl.dialogue.answers.stored_answer` — "Yes." / "No." to "is this r?" pointing at o ⇒ φ[x/o] /
¬φ[x/o]; "Here it is." pointing at D to "show me r" ⇒ ξ(r, D) (ξ_sem or ξ_base by the agent's
grounding switch) — through :meth:`itl.interaction.agent.Agent.observe_answer`, the experiments' code path.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Protocol

from itl.dialogue.actions import is_question, message_of
from itl.dialogue.answers import stored_answer
from itl.dialogue.costs import DEFAULT_COSTS, Costs
from itl.dialogue.learner import DialogueLearner
from itl.dialogue.policy import THESIS_THETA, Decision, DecisionSettings, Policy
from itl.dialogue.questions import check_questions
from itl.errors import ItlError
from itl.interaction.agent import Agent
from itl.language.messages import Message, ShowMe
from itl.logic.formula import Formula

QUESTION_MODES = ("eig", "never")  # itl chat --questions


class QuestionPolicy(Protocol):
    def question(self, agent: Agent, instruction: Message, asked: Sequence[Message]) -> Message | None:
        """The question to ask before acting on ``instruction`` (``asked``: this task's questions so
        far), or None to act."""
        ...


class ActDirectly:
    """No dialogue policy: the learner never asks and acts at once."""

    def question(self, agent: Agent, instruction: Message, asked: Sequence[Message]) -> Message | None:
        return None


class EIGQuestions:
    """The dialogue policy (docs/method.md, Dialogue) in the chat: the simulated dialogue's candidates, Policy.decide.

    ``theta`` per decision analysis (sem / base; default the thesis's), ``questions`` the exploration
    set (code | subsets, docs/method.md, Readings), ``settings`` the remaining readings (entropy, act value, costs, `a`).
    ``last`` is the last decision (every candidate's I, E[R] and Q), for whoever wants to show it."""

    def __init__(self, theta: Mapping[str, Sequence[float]] | None = None, questions: str = "code", *,
                 entropy: str = "marginals", act_value: str = "referent", eig_samples: int = 0,
                 costs: Costs = DEFAULT_COSTS, seed: int = 0):
        self.theta = {k: tuple(float(x) for x in v) for k, v in (theta or THESIS_THETA).items()}
        self.questions, self.entropy, self.act_value = questions, entropy, act_value
        self.eig_samples, self.costs, self.seed = eig_samples, costs, seed
        check_questions(questions)
        self.last: Decision | None = None

    def policy_for(self, agent: Agent) -> Policy:
        analysis = agent.spec.decision
        if analysis is None:
            raise ItlError(f"agent {agent.name} takes no decisions; it cannot ask questions")
        if analysis not in self.theta:
            raise ItlError(f"no θ for decision analysis {analysis!r} (agent {agent.name}); "
                           f"the θ given covers {', '.join(sorted(self.theta)) or 'nothing'}")
        settings = DecisionSettings(analysis, self.entropy, self.act_value, self.eig_samples, self.costs,
                                    agent.a_referent)
        return Policy(self.theta[analysis], settings, seed=self.seed)

    def move_policy(self, agent: Agent):
        """The rearrangement question policy for ``agent``'s move tasks: the same θ and settings deciding
        "Before that, show me r." or act (:class:`~itl.dialogue.rearrangement.EigQuestionPolicy`)."""
        from itl.dialogue.rearrangement import EigQuestionPolicy
        from itl.interaction.rearrangement import never_ask

        if agent.spec.decision is None or not agent.spec.asks_questions:
            return never_ask
        return EigQuestionPolicy(self.policy_for(agent))

    def question(self, agent: Agent, instruction: Message, asked: Sequence[Message]) -> Message | None:
        if not isinstance(instruction, ShowMe) or agent.belief is None or not agent.spec.asks_questions:
            return None
        learner = DialogueLearner(self.policy_for(agent), self.questions, asked=list(asked))
        try:
            candidates = learner.candidates(agent)
        except ValueError:  # r has no referent in the MAP model: nothing to point at; the session says so
            return None
        decision = learner.policy.decide(agent.belief, candidates)
        self.last = decision
        return message_of(decision.action) if is_question(decision.action) else None


def theta_from_file(values: Mapping[str, Sequence[float]], agent: str) -> dict[str, tuple[float, float]]:
    """θ for ``agent``'s decision analysis from a theta.json's agent → [θ1, θ2] (``itl train dialogue``)."""
    from itl.interaction.agent import agent_spec

    spec = agent_spec(agent)
    if agent not in values:
        raise ItlError(f"the θ file gives no θ for agent {agent} (it has {', '.join(sorted(values)) or 'none'})")
    t = values[agent]
    if not (isinstance(t, list | tuple) and len(t) == 2 and all(isinstance(x, int | float) for x in t)):
        raise ItlError(f"θ of {agent} must be two numbers, got {t!r}")
    if spec.decision is None:
        raise ItlError(f"agent {agent} takes no decisions; a θ does not apply")
    return {spec.decision: (float(t[0]), float(t[1]))}


def default_policy(questions: str = "eig", theta: Mapping[str, Sequence[float]] | None = None) -> QuestionPolicy:
    """The chat's policy: ``eig`` (the dialogue policy, thesis θ unless ``theta`` is given) or ``never``."""
    if questions not in QUESTION_MODES:
        raise ItlError(f"questions must be one of {', '.join(QUESTION_MODES)}, not {questions!r}")
    return EIGQuestions(theta) if questions == "eig" else ActDirectly()


def answer_formula(agent: Agent, question: Message, reply: Message) -> Formula | None:
    """What the answer to the learner's question adds to Δ (None: this agent stores no answers)."""
    b = agent.belief
    if b is None or not agent.spec.stores_answers:
        return None
    return stored_answer(question, reply, b.objects, semantic=agent.spec.semantic)

