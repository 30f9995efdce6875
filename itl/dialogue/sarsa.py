"""Episodic semi-gradient SARSA for θ (docs/method.md, Dialogue; thesis Algorithm 2).

Per task: Update(b, Φ(t)); a = greedy(b); then repeatedly (R, φ) = the teacher's reply to a, b' =
Update(b, φ); if a was the act (|R| = 1, the task ends): δ = R − Q(b, a), θ ← θ + αδ·h(b, a);
else a' = ε-greedy(b'), δ = R + γ·Q(b', a') − Q(b, a), θ ← θ + αδ·h(b, a), and a ← a'.
Q(b', a') and Q(b, a) are both taken with θ before the update (a' was chosen with it).
α, γ, ε, θ0 are not in the thesis: ours are α = 0.1, γ = 0.99, ε = 0.1, θ0 = [1, 1].
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from itl.dialogue.policy import Decision, Policy
from itl.errors import ItlError


@dataclass(frozen=True)
class SarsaParams:
    alpha: float = 0.1
    gamma: float = 0.99
    epsilon: float = 0.1

    def __post_init__(self) -> None:
        if not (0 < self.alpha and 0 <= self.gamma <= 1 and 0 <= self.epsilon <= 1):
            raise ItlError(f"SARSA needs α > 0, γ and ε in [0, 1]; got {self}")


def sarsa_update(theta: np.ndarray, h: np.ndarray, reward: float, h_next: np.ndarray | None, alpha: float,
                 gamma: float) -> tuple[np.ndarray, float]:
    """One semi-gradient step: returns (θ + αδ·h, δ); ``h_next`` None at the end of the episode."""
    theta = np.asarray(theta, dtype=np.float64)
    h = np.asarray(h, dtype=np.float64)
    target = reward if h_next is None else reward + gamma * float(theta @ np.asarray(h_next, dtype=np.float64))
    delta = target - float(theta @ h)
    return theta + alpha * delta * h, delta


@dataclass
class SarsaTrainer:
    """Applies :func:`sarsa_update` to ``policy.theta`` after every turn of a training task."""

    policy: Policy
    params: SarsaParams = field(default_factory=SarsaParams)
    deltas: list[float] = field(default_factory=list)

    def update(self, decision: Decision, reward: float, next_decision: Decision | None) -> None:
        h_next = None if next_decision is None else next_decision.chosen.features
        theta, delta = sarsa_update(self.policy.theta, decision.chosen.features, reward, h_next,
                                    self.params.alpha, self.params.gamma)
        if not np.all(np.isfinite(theta)):
            raise ItlError(f"SARSA diverged: θ = {theta} after δ = {delta}")
        self.policy.theta = theta
        self.deltas.append(delta)
