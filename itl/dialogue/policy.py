"""The dialogue policy (docs/method.md, Dialogue): Q(b, a) = θ1·I[b, a] + θ2·E_b[R(a)], π(b) = argmax_a Q(b, a).

The policy is protocol-neutral: :meth:`Policy.decide` takes the belief and the candidate actions —
questions and one :class:`~itl.dialogue.actions.Act` — and, when the act is not "Show me r."'s answer,
the protocol's own ``act_value(belief)`` (E[R] of acting) and ``act_answers(belief)`` (its possible
outcomes as :class:`~itl.dialogue.answers.PossibleAnswer`, or per expression as
:class:`~itl.dialogue.answers.PerExpression`: then I is the mean of the expressions' gains).  For an Act with ``ref`` both default to
reference resolution's: E[R] per the ``act-value`` reading, one answer per candidate referent of r.

    policy = Policy(theta=(0.2, 1.5), settings=DecisionSettings(analysis="sem"), seed=0)
    decision = policy.decide(belief, [Act(PointAnswer(pointing=r_hat), ref), *questions])
    decision.action, decision.chosen.q, [c.info_gain for c in decision.candidates]

Ties — Q values equal up to the tolerance of docs/method.md (Decisions and ties) — go to the earliest
candidate in the order given (the act first, then the questions in their generated order), never to
float noise.  ``epsilon`` > 0 picks a uniformly random candidate with that probability (SARSA's
exploration), using the policy's seeded RNG.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Iterator, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from itl.analysis.readings import check_a_referent
from itl.belief.state import Belief
from itl.dialogue.actions import Act, Action, action_text, is_question
from itl.dialogue.answers import PerExpression, PossibleAnswer, act_answers, question_answers
from itl.dialogue.costs import DEFAULT_COSTS, Costs, expected_cost
from itl.dialogue.eig import HypotheticalEntropies, act_information_gain, expected_information_gain
from itl.dialogue.quantities import ACT_EIGS, ACT_VALUES, ENTROPIES, ENTROPY_SCOPES, belief_entropy, check_choice
from itl.dialogue.quantities import act_value as reference_act_value
from itl.errors import ItlError
from itl.ties import best_index, perturbation_active

THESIS_THETA: dict[str, tuple[float, float]] = {"sem": (0.2, 1.5), "base": (0.2, 1.0)}  # thesis §5.4
THETA0: tuple[float, float] = (1.0, 1.0)  # not in the thesis (ours)

ActValue = Callable[[Belief], float]
ActAnswers = Callable[[Belief], Sequence[PossibleAnswer] | PerExpression]


def theta_problems(values: Mapping[str, object], agents: Sequence[str]) -> list[str]:
    """What is wrong with agent → θ ``values`` (a θ file) for ``agents``: a missing agent, or a θ that is not
    two finite numbers (the protocols' config checks)."""
    problems = []
    missing = [a for a in agents if a not in values]
    if missing:
        problems.append(f"the θ file gives no θ for {', '.join(missing)}")
    for a, t in values.items():
        if not (isinstance(t, list | tuple) and len(t) == 2
                and all(isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) for x in t)):
            problems.append(f"θ of {a} must be two finite numbers, got {t!r}")
    return problems


@dataclass(frozen=True)
class DecisionSettings:
    """How the quantities are computed: the agent's decision ``analysis`` (sem | base), the readings
    ``entropy`` (marginals | weights) and ``act_value`` (referent | model), ``eig_samples`` (0: exact),
    the costs (c_point, c_ref), what "Show me a φ." asks for (``a_referent``), how a two-expression
    act's I is computed (``act_eig``: mean | pairs; the protocol's act_answers reads it) and the atoms H[b]
    sums over (``entropy_scope``: all | task, the task's content symbols given to :meth:`Policy.decide`).
    ``all`` here, so a bare score of a belief needs no task; the agents and protocols take ``task``, the
    authors' code's (:func:`itl.interaction.question_policy.make_question_policy`)."""

    analysis: str = "sem"
    entropy: str = "marginals"
    act_value: str = "referent"
    eig_samples: int = 0
    costs: Costs = DEFAULT_COSTS
    a_referent: str = "set"
    act_eig: str = "mean"
    entropy_scope: str = "all"

    def __post_init__(self) -> None:
        if self.analysis not in ("sem", "base"):
            raise ItlError(f"decision analysis must be sem or base, not {self.analysis!r}")
        check_choice("entropy", self.entropy, ENTROPIES)
        check_choice("entropy-scope", self.entropy_scope, ENTROPY_SCOPES)
        check_choice("act-value", self.act_value, ACT_VALUES)
        check_a_referent(self.a_referent)
        check_choice("act-eig", self.act_eig, ACT_EIGS)
        if not isinstance(self.eig_samples, int) or self.eig_samples < 0:
            raise ItlError(f"eig-samples must be a non-negative integer, not {self.eig_samples!r}")


@dataclass(frozen=True)
class CandidateScore:
    """One candidate action laid open: I[b, a], E[R(a)], Q(b, a), C̃ (0 for the act), its answers."""

    action: Action
    info_gain: float
    expected_reward: float
    q: float
    expected_cost: float
    answers: int

    @property
    def features(self) -> np.ndarray:
        """h(b, a) = [I, E[R]]."""
        return np.array([self.info_gain, self.expected_reward], dtype=np.float64)

    @property
    def text(self) -> str:
        return action_text(self.action)


@dataclass(frozen=True)
class Decision:
    """The chosen candidate, every candidate's scores, H[b] and the number of hypothetical updates."""

    chosen: CandidateScore
    candidates: tuple[CandidateScore, ...]
    entropy: float
    updates: int
    explored: bool = False

    @property
    def action(self) -> Action:
        return self.chosen.action


@dataclass
class Policy:
    """θ, the decision settings and a seeded RNG (ε-greedy choices, Monte Carlo EIG)."""

    theta: np.ndarray | Sequence[float] = THETA0
    settings: DecisionSettings = field(default_factory=DecisionSettings)
    seed: int = 0
    rng: np.random.Generator = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.theta = np.array(self.theta, dtype=np.float64)
        if self.theta.shape != (2,) or not np.all(np.isfinite(self.theta)):
            raise ItlError(f"θ must be two finite numbers, got {self.theta!r}")
        self.rng = np.random.default_rng(self.seed)

    def q(self, features: np.ndarray) -> float:
        return float(self.theta @ features)

    def score(self, belief: Belief, actions: Sequence[Action], *, act_value: ActValue | None = None,
              act_answers: ActAnswers | None = None, symbols: Collection[str] | None = None
              ) -> tuple[list[CandidateScore], float, int]:
        """Every candidate's I, E[R] and Q on ``belief``; returns (scores, H[b], hypothetical updates).
        ``symbols``: the task's content symbols, the atoms H sums over under the ``task`` entropy scope."""
        if not actions:
            raise ItlError("a decision needs at least one candidate action")
        s = self.settings
        scope = _scope(s.entropy_scope, symbols)
        h_now = belief_entropy(belief, s.entropy, scope)
        memo = HypotheticalEntropies(belief, s.entropy, scope)
        out = []
        if s.eig_samples == 0 and not perturbation_active():
            # exact EIG updates on every answer: each answer's circuit right after its action's answers (the
            # order of one by one), the rest of all the updates at once (Monte Carlo updates the sampled answers
            # only; inside perturbed() the tie rule draws its noise in the order of one by one)
            outcomes = []
            for action in actions:
                outcomes.append(self._outcomes(belief, action, act_value, act_answers))
                for a in _each_answer(outcomes[-1][1]):
                    memo.request(a.formula)
            memo.resolve()
        else:
            outcomes = (self._outcomes(belief, action, act_value, act_answers) for action in actions)
        for action, answers, reward, cost in outcomes:
            if is_question(action):
                gain = expected_information_gain(h_now, answers, memo, s.eig_samples, self.rng)
            else:
                gain = act_information_gain(h_now, answers, memo, s.eig_samples, self.rng)
            h = np.array([gain, reward])
            out.append(CandidateScore(action, gain, reward, self.q(h), cost, len(answers)))
        return out, h_now, memo.updates

    def _outcomes(self, belief: Belief, action: Action, act_value: ActValue | None, act_answers: ActAnswers | None
                  ) -> tuple[Action, Sequence[PossibleAnswer] | PerExpression, float, float]:
        """(action, its possible answers, E[R], cost) of one candidate."""
        if is_question(action):
            cost = expected_cost(action, len(belief.objects), self.settings.costs)
            return action, question_answers(belief, action, self.settings.analysis), -cost, cost
        if isinstance(action, Act):
            answers, reward = self._act(belief, action, act_value, act_answers)
            return action, answers, reward, 0.0
        raise TypeError(f"not a candidate action: {action!r}")

    def _act(self, belief: Belief, act: Act, value: ActValue | None, answers: ActAnswers | None
             ) -> tuple[list[PossibleAnswer] | PerExpression, float]:
        s = self.settings
        if act.ref is None and (value is None or answers is None):
            raise ItlError("an act without a referential expression needs the protocol's act_value and act_answers")
        if answers is not None:
            given = answers(belief)
            got = given if isinstance(given, PerExpression) else list(given)
        else:
            got = act_answers(belief, act.ref, s.analysis, s.a_referent)
        r = value(belief) if value is not None else reference_act_value(belief, act.ref, act.message.pointing,
                                                                         s.act_value, s.a_referent)
        return got, float(r)

    def decide(self, belief: Belief, actions: Sequence[Action], *, act_value: ActValue | None = None,
               act_answers: ActAnswers | None = None, epsilon: float = 0.0,
               symbols: Collection[str] | None = None) -> Decision:
        """π(b): the candidate with the largest Q (ties within the tolerance: the earliest, see
        docs/method.md (Decisions and ties)); with probability ``epsilon`` a uniformly random candidate
        instead."""
        scores, h_now, updates = self.score(belief, actions, act_value=act_value, act_answers=act_answers,
                                            symbols=symbols)
        explored = epsilon > 0.0 and self.rng.random() < epsilon
        if explored:
            chosen = scores[int(self.rng.integers(len(scores)))]
        else:
            chosen = scores[best_index([c.q for c in scores], context="policy: Q over the candidates")]
        return Decision(chosen, tuple(scores), h_now, updates, explored)


def _scope(scope: str, symbols: Collection[str] | None) -> Collection[str] | None:
    """The symbols H[b] sums over: None (every atom) under ``all``; the task's under ``task``."""
    if scope == "all":
        return None
    if symbols is None:
        raise ItlError("entropy scope task: the decision needs the task's content symbols")
    return tuple(symbols)


def _each_answer(answers: Sequence[PossibleAnswer] | PerExpression) -> Iterator[PossibleAnswer]:
    if isinstance(answers, PerExpression):
        for group in answers.groups:
            yield from group
    else:
        yield from answers
