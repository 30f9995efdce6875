"""The one question policy: before acting, ask a question or act (docs/method.md, Dialogue).

Every task kind asks its policy the same way.  The agent lays out a :class:`Situation` — the belief the
decision is made on, the act, the questions still valid in this task (none already asked), the task's own
referential expressions and the corrections so far — and the policy returns the act or one of the
questions:

- :class:`EigQuestions` (``eig``): the dialogue policy π(b) = argmax_a θ1·I[b, a] + θ2·E_b[R(a)] of
  :class:`itl.dialogue.policy.Policy` (ties to the act, then the questions in their order); the first
  decision of a task is greedy, later ones ε-greedy with ``epsilon`` (0 outside SARSA training);
- :class:`NeverAsk` (``never``): always acts (π_corr's, and every agent's under ``never``);
- :class:`FixedQuestions` (``fixed``, not the thesis's): before the first attempt, asks "Before that, show me
  r." for each of the task's own expressions under its own quantifier, once; then acts.

:func:`make_question_policy` builds the policy of an agent preset once: an agent that takes no decisions
(π_corr) never asks, and the decision settings come from the preset's decision analysis with θ the
thesis's for that analysis unless one is given.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from itl.analysis.readings import check_question_policy
from itl.belief.state import Belief
from itl.dialogue.actions import Act, Action
from itl.dialogue.answers import PerExpression, PossibleAnswer
from itl.dialogue.costs import DEFAULT_COSTS, Costs
from itl.dialogue.policy import THESIS_THETA, Decision, DecisionSettings, Policy
from itl.logic.formula import RefExpr, content_symbols


@dataclass(frozen=True)
class Situation:
    """What a question policy decides on (see the module docstring).  ``act_value`` / ``act_answers`` give
    E[R] of the act and its possible outcomes, on a belief and under the policy's decision settings, when the
    act is not the answer to "Show me r." (a rearrangement's plan); None means reference resolution's.
    :attr:`symbols` are the task's content symbols (those of ``own``), the atoms H[b] sums over under the
    ``task`` entropy scope."""

    belief: Belief
    act: Act
    questions: Sequence[Action]
    own: tuple[RefExpr, ...] = ()
    attempts: int = 0
    first: bool = True
    act_value: Callable[[Belief, DecisionSettings], float] | None = None
    act_answers: Callable[[Belief, DecisionSettings], Sequence[PossibleAnswer] | PerExpression] | None = None

    @property
    def symbols(self) -> tuple[str, ...]:
        """The content symbols of the task's own expressions, in order of first occurrence ("Show me r.": r's;
        a move or put: both expressions')."""
        seen: list[str] = []
        for ref in self.own:
            seen += [p for p in content_symbols(ref) if p not in seen]
        return tuple(seen)


class QuestionPolicy(Protocol):
    """Chooses the act or a question; ``last`` is the latest decision laid open (None if it computed none)
    and ``decisions`` how many it took."""

    name: str
    last: Decision | None
    decisions: int

    @property
    def asks(self) -> bool:
        """Whether it may ask at all (False: the agent acts without laying out a situation)."""
        ...

    def choose(self, situation: Situation) -> Action: ...


@dataclass
class NeverAsk:
    """Always act."""

    name: str = "never"
    last: Decision | None = None
    decisions: int = 0

    @property
    def asks(self) -> bool:
        return False

    def choose(self, situation: Situation) -> Action:
        return situation.act


@dataclass
class FixedQuestions:
    """Before the first attempt, ask each of the task's own expressions under its own quantifier; then act."""

    name: str = "fixed"
    last: Decision | None = None
    decisions: int = 0

    @property
    def asks(self) -> bool:
        return True

    def choose(self, situation: Situation) -> Action:
        if situation.attempts:
            return situation.act
        own = set(situation.own)
        return next((q for q in situation.questions if getattr(q, "ref", None) in own), situation.act)


@dataclass
class EigQuestions:
    """The expected-information-gain policy with θ, its decision settings and its seeded RNG (``policy``)."""

    policy: Policy
    epsilon: float = 0.0
    name: str = "eig"
    last: Decision | None = field(default=None, init=False)
    decisions: int = field(default=0, init=False)

    @property
    def asks(self) -> bool:
        return True

    def choose(self, situation: Situation) -> Action:
        s, value, answers = self.policy.settings, situation.act_value, situation.act_answers
        decision = self.policy.decide(situation.belief, [situation.act, *situation.questions],
                                      epsilon=0.0 if situation.first else self.epsilon,
                                      act_value=None if value is None else lambda b: value(b, s),
                                      act_answers=None if answers is None else lambda b: answers(b, s),
                                      symbols=situation.symbols)
        self.last = decision
        self.decisions += 1
        return decision.action


def make_question_policy(name: str, spec: Any, *, theta: Sequence[float] | None = None, entropy: str = "marginals",
                         act_value: str = "referent", eig_samples: int = 0, costs: Costs = DEFAULT_COSTS,
                         a_referent: str = "set", seed: int = 0, epsilon: float = 0.0,
                         act_eig: str = "mean", entropy_scope: str = "task") -> QuestionPolicy:
    """The question policy ``name`` (eig | never | fixed) of an agent preset ``spec``
    (:class:`~itl.interaction.agent.AgentSpec`); θ defaults to the thesis's for the preset's decision analysis."""
    name = check_question_policy(name)
    if name == "never" or not spec.asks_questions or (name == "eig" and spec.decision is None):
        return NeverAsk()
    if name == "fixed":
        return FixedQuestions()
    settings = DecisionSettings(spec.decision, entropy, act_value, eig_samples, costs, a_referent, act_eig=act_eig,
                                entropy_scope=entropy_scope)
    return EigQuestions(Policy(THESIS_THETA[spec.decision] if theta is None else theta, settings, seed=seed), epsilon)
