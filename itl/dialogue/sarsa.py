"""SARSA for θ of Q(b, a) = θ1·I + θ2·E[R] (docs/method.md, Dialogue; thesis Algorithm 2), three readings.

Per task: Update(b, Φ(t)); a = greedy(b); then repeatedly (R, φ) = the teacher's reply to a, b' =
Update(b, φ); if a was the act (|R| = 1, the task ends): δ = R − Q(b, a); else a' = ε-greedy(b'),
δ = R + γ·Q(b', a') − Q(b, a); then a ← a'.  Q(b', a') and Q(b, a) are both taken with θ before the
update (a' was chosen with it).  What is done with δ is the trainer (reading ``trainer``):

- ``plain``: θ ← θ + αδ·h(b, a), as printed.  With θ0 = [1, 1] and α = 0.1 the first exploration
  question (I ≈ 5.5 nats, α‖h‖² ≈ 3 > 2) overshoots: θ1 turns negative in about half the runs.
- ``algorithm2``: the same step with a step size that cannot overshoot (:func:`safe_step_size`).
- ``code``: the authors' code (``secure/learner.py``, ``config/secure.yaml``): Adam on (Q(b, a) − target)²
  with the target's Q taken with a copy of θ refreshed every few updates, no update after the act.

α, γ, ε, θ0 are not in the thesis: ``plain`` and ``algorithm2`` use ours (α = 0.1, γ = 0.99, ε = 0.1,
θ0 = [1, 1]), ``code`` the code's (:data:`TRAINER_DEFAULTS`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from itl.dialogue.actions import is_question
from itl.dialogue.policy import THETA0, Decision, Policy
from itl.errors import ItlError
from itl.ties import best_index

TRAINERS = ("plain", "algorithm2", "code")
DEFAULT_TRAINER = "code"

CODE_LEARNING_RATE = 0.1  # secure.yaml learner.learning_rate (Adam's lr, learner.py Learner.__init__ ≈ 73-74)
CODE_GAMMA = 0.99  # secure.yaml learner.gamma (learner.py ≈ 251)
CODE_EPSILON = 0.0  # secure.yaml learner.epsilon (learner.py ≈ 233-238, also the target's choice ≈ 247)
CODE_THETA0 = (0.2, 1.5)  # secure.yaml learner.init_weights (learner.py ≈ 65-69: the weights of a bias-free Linear(2, 1))
CODE_TARGET_PERIOD = 5  # secure.yaml learner.update_freq (learner.py ≈ 262-264, Learner.train: target copied every 5 updates)
ADAM_BETAS = (0.9, 0.999)  # torch.optim.Adam's defaults (learner.py ≈ 73 passes only lr)
ADAM_EPS = 1e-8


@dataclass(frozen=True)
class TrainerDefaults:
    """A trainer's own α (Adam's learning rate for ``code``), γ, ε and θ0."""

    alpha: float
    gamma: float
    epsilon: float
    theta0: tuple[float, float]


TRAINER_DEFAULTS: dict[str, TrainerDefaults] = {
    "plain": TrainerDefaults(0.1, 0.99, 0.1, THETA0),
    "algorithm2": TrainerDefaults(0.1, 0.99, 0.1, THETA0),
    "code": TrainerDefaults(CODE_LEARNING_RATE, CODE_GAMMA, CODE_EPSILON, CODE_THETA0),
}


@dataclass(frozen=True)
class SarsaParams:
    alpha: float = 0.1
    gamma: float = 0.99
    epsilon: float = 0.1

    def __post_init__(self) -> None:
        if not (0 < self.alpha and 0 <= self.gamma <= 1 and 0 <= self.epsilon <= 1):
            raise ItlError(f"SARSA needs α > 0, γ and ε in [0, 1]; got {self}")


def td_error(theta: np.ndarray, h: np.ndarray, reward: float, h_next: np.ndarray | None, gamma: float) -> float:
    """δ = R + γ·θ·h' − θ·h (R − θ·h at the end of the episode, ``h_next`` None)."""
    target = reward if h_next is None else reward + gamma * float(theta @ h_next)
    return target - float(theta @ h)


def sarsa_update(theta: np.ndarray, h: np.ndarray, reward: float, h_next: np.ndarray | None, alpha: float,
                 gamma: float) -> tuple[np.ndarray, float]:
    """One semi-gradient step (``plain``): returns (θ + αδ·h, δ); ``h_next`` None at the end of the episode."""
    theta = np.asarray(theta, dtype=np.float64)
    h = np.asarray(h, dtype=np.float64)
    h_next = None if h_next is None else np.asarray(h_next, dtype=np.float64)
    delta = td_error(theta, h, reward, h_next, gamma)
    return theta + alpha * delta * h, delta


def safe_step_size(h: np.ndarray, h_next: np.ndarray | None, alpha: float, gamma: float) -> float:
    """``algorithm2``'s step size α / max(1, |c|), c = ‖h‖² − γ·h·h' (‖h‖² at the end of the episode).

    The step θ ← θ + α_t·δ·h changes the same sample's δ to δ·(1 − α_t·c), so with α ≤ 1 the factor
    lies in [1 − α, 1 + α]: δ never changes sign, and shrinks whenever c ≥ 0 (always at the episode's
    end).  Features with |c| ≤ 1 keep α, the printed step.
    """
    c = float(h @ h) - (0.0 if h_next is None else gamma * float(h @ h_next))
    return alpha / max(1.0, abs(c))


def algorithm2_update(theta: np.ndarray, h: np.ndarray, reward: float, h_next: np.ndarray | None, alpha: float,
                      gamma: float) -> tuple[np.ndarray, float]:
    """One semi-gradient step (``algorithm2``) with :func:`safe_step_size`: returns (θ + α_t·δ·h, δ)."""
    theta = np.asarray(theta, dtype=np.float64)
    h = np.asarray(h, dtype=np.float64)
    h_next = None if h_next is None else np.asarray(h_next, dtype=np.float64)
    delta = td_error(theta, h, reward, h_next, gamma)
    return theta + safe_step_size(h, h_next, alpha, gamma) * delta * h, delta


@dataclass
class Adam:
    """Adam (Kingma & Ba; torch.optim.Adam's defaults, no weight decay) on one parameter vector."""

    lr: float
    betas: tuple[float, float] = ADAM_BETAS
    eps: float = ADAM_EPS
    m: np.ndarray = field(default_factory=lambda: np.zeros(2))
    v: np.ndarray = field(default_factory=lambda: np.zeros(2))
    t: int = 0

    def step(self, theta: np.ndarray, grad: np.ndarray) -> np.ndarray:
        b1, b2 = self.betas
        self.t += 1
        self.m = b1 * self.m + (1 - b1) * grad
        self.v = b2 * self.v + (1 - b2) * grad * grad
        m_hat = self.m / (1 - b1 ** self.t)
        v_hat = self.v / (1 - b2 ** self.t)
        return theta - self.lr * m_hat / (np.sqrt(v_hat) + self.eps)


def _check(theta: np.ndarray, delta: float) -> None:
    if not np.all(np.isfinite(theta)):
        raise ItlError(f"SARSA diverged: θ = {theta} after δ = {delta}")


@dataclass
class SarsaTrainer:
    """``plain`` (``safe`` False) or ``algorithm2`` (``safe`` True): a semi-gradient step on
    ``policy.theta`` after every turn of a training task."""

    policy: Policy
    params: SarsaParams = field(default_factory=SarsaParams)
    deltas: list[float] = field(default_factory=list)
    safe: bool = False

    @property
    def name(self) -> str:
        return "algorithm2" if self.safe else "plain"

    def update(self, decision: Decision, reward: float, next_decision: Decision | None) -> None:
        h_next = None if next_decision is None else next_decision.chosen.features
        step = algorithm2_update if self.safe else sarsa_update
        theta, delta = step(self.policy.theta, decision.chosen.features, reward, h_next,
                            self.params.alpha, self.params.gamma)
        _check(theta, delta)
        self.policy.theta = theta
        self.deltas.append(delta)


@dataclass
class CodeTrainer:
    """The authors' trainer (reading ``code``, ``secure/learner.py`` Learner.train ≈ lines 240-264).

    After a question: target = R + γ·θ⁻·h(b', a⁻), where θ⁻ is a copy of θ refreshed every ``period``
    updates and a⁻ the ε-greedy choice under θ⁻ among b''s candidates (its own draw, not the action the
    learner takes next); one Adam step (learning rate α) on (θ·h(b, a) − target)², the target held fixed.
    After the act: no update (learner.py ≈ 250-254 returns before the optimiser step).  A task that ends on a
    question (a turn limit; the code has none) takes target = R.
    """

    policy: Policy
    params: SarsaParams = field(default_factory=lambda: SarsaParams(CODE_LEARNING_RATE, CODE_GAMMA, CODE_EPSILON))
    period: int = CODE_TARGET_PERIOD
    seed: int = 0
    deltas: list[float] = field(default_factory=list)
    updates: int = 0
    target: np.ndarray = field(init=False)
    adam: Adam = field(init=False)
    rng: np.random.Generator = field(init=False, repr=False)
    name: str = field(default="code", init=False)

    def __post_init__(self) -> None:
        if not (isinstance(self.period, int) and self.period >= 1):
            raise ItlError(f"the target θ's copy period must be a positive integer, got {self.period!r}")
        self.target = np.array(self.policy.theta, dtype=np.float64)
        self.adam = Adam(self.params.alpha)
        self.rng = np.random.default_rng(self.seed)

    def target_q(self, next_decision: Decision) -> float:
        """θ⁻·h(b', a⁻): a⁻ ε-greedy under θ⁻ (ties: the earliest candidate)."""
        qs = [float(self.target @ c.features) for c in next_decision.candidates]
        if self.params.epsilon > 0.0 and self.rng.random() < self.params.epsilon:
            return qs[int(self.rng.integers(len(qs)))]
        return qs[best_index(qs, context="SARSA target: Q under the target θ")]

    def update(self, decision: Decision, reward: float, next_decision: Decision | None) -> None:
        if not is_question(decision.chosen.action):
            return
        theta = np.asarray(self.policy.theta, dtype=np.float64)
        h = decision.chosen.features
        target = reward if next_decision is None else reward + self.params.gamma * self.target_q(next_decision)
        delta = target - float(theta @ h)
        theta = self.adam.step(theta, -2.0 * delta * h)  # ∂/∂θ (θ·h − target)²
        _check(theta, delta)
        self.policy.theta = theta
        self.deltas.append(delta)
        self.updates += 1
        if self.updates % self.period == 0:
            self.target = theta.copy()


Trainer = SarsaTrainer | CodeTrainer


def make_trainer(name: str, policy: Policy, params: SarsaParams, seed: int = 0) -> Trainer:
    """The trainer ``name`` (one of :data:`TRAINERS`) on ``policy.theta``."""
    if name == "code":
        return CodeTrainer(policy, params, seed=seed)
    if name in ("plain", "algorithm2"):
        return SarsaTrainer(policy, params, safe=name == "algorithm2")
    raise ItlError(f"trainer {name!r} is not one of {', '.join(TRAINERS)}")
