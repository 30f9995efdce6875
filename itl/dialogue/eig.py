"""Expected information gain I[b, a] = H[b] − Σ_φ P(φ)·H[Update(b, φ)] (Eq. 5.5–5.6).

Each H[Update(b, φ)] is a *hypothetical* Update through Algorithm 1 (:meth:`Belief.hypothetical`:
relabel the support, refresh the prototypes, re-ground) — the belief itself never changes.  A
:class:`HypotheticalEntropies` memo is shared by every candidate action of one decision, so an answer
two actions have in common (the act on "the one red cube" and the question "show me the one red cube")
is updated once; ``updates`` counts the hypothetical beliefs built.  The policy requests every answer's
update as its action's answers come (:meth:`HypotheticalEntropies.request`: Δ ∧ φ compiled then, in the order
of one by one) and then builds them together (:meth:`HypotheticalEntropies.resolve`: the prototypes and
grounded weights of all of them in one vectorised pass), the same bits as one by one.

Exact by default.  With ``samples = K`` the expectation is estimated from K answers drawn i.i.d. from
P(φ) with the decision's seeded RNG (the answers are enumerated — CON queries only — but only the
sampled ones are updated): an unbiased Monte Carlo estimate of the same quantity.

An act on two expressions whose outcomes come per expression (:class:`~itl.dialogue.answers.PerExpression`)
gains the mean of the expressions' expected information gains (:func:`act_information_gain`); a fixed
expression, with no answers, gains 0 and still counts in the mean.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass, field

import numpy as np

from itl.belief.state import Belief, HypotheticalUpdates
from itl.dialogue.answers import PerExpression, PossibleAnswer
from itl.dialogue.quantities import belief_entropy, scoped_atoms
from itl.logic.formula import Formula


@dataclass
class HypotheticalEntropies:
    """H[Update(b, φ)] per formula φ for one belief (one decision), and how many updates that took;
    ``symbols``: the atoms H sums over are those of these symbols only (the ``task`` scope; None: all)."""

    belief: Belief
    entropy: str = "marginals"
    symbols: Collection[str] | None = None
    values: dict[Formula, float] = field(default_factory=dict)
    updates: int = 0
    chunk: int = 64  # requested updates built together at most (their circuits are alive until then)
    _batch: HypotheticalUpdates | None = field(default=None, init=False, repr=False)
    _pending: dict[Formula, int] = field(default_factory=dict, init=False, repr=False)
    _literals: bool | None = field(default=None, init=False, repr=False)

    def request(self, formula: Formula) -> None:
        """H[Update(b, φ)] will be asked for: Δ ∧ φ is compiled now (the circuit work in the order of the
        requests, as one by one), the rest of the update when :meth:`resolve` builds every requested one at
        once (:meth:`Belief.hypothetical_updates`)."""
        if formula in self.values or formula in self._pending:
            return
        if not self._batchable():
            self(formula)
            return
        if self._batch is None:
            self._batch = self.belief.hypothetical_updates(source="hypothetical answer")
        self._pending[formula] = self._batch.add(formula)
        if len(self._pending) >= self.chunk:
            self.resolve()

    def _batchable(self) -> bool:
        """Whether building the updates together keeps the circuit work in the order of one by one: the entropy
        of each must read its marginals off the literals of its circuit, building no query circuit (else
        :meth:`request` builds each at once, whole)."""
        if self._literals is None:
            b = self.belief
            # (every atom as a list: the engine remembers the plans of tuples, the belief's own among them)
            atoms = scoped_atoms(b, self.symbols) if self.symbols is not None else b.atoms()
            self._literals = self.entropy != "marginals" or (b.theory is not None and b.theory.reads_literals(atoms))
        return self._literals

    def resolve(self) -> None:
        """Complete the requested updates and remember their entropies."""
        if self._batch is None:
            return
        beliefs, pending = self._batch.beliefs(), self._pending
        self._batch, self._pending = None, {}
        for formula, i in pending.items():
            self.values[formula] = belief_entropy(beliefs[i], self.entropy, self.symbols)
            self.updates += 1

    def __call__(self, formula: Formula) -> float:
        if formula in self._pending:
            self.resolve()
        value = self.values.get(formula)
        if value is None:
            hypothetical = self.belief.hypothetical(formula, source="hypothetical answer")
            value = self.values[formula] = belief_entropy(hypothetical, self.entropy, self.symbols)
            self.updates += 1
        return value


def expected_information_gain(h_now: float, answers: Sequence[PossibleAnswer], entropies: HypotheticalEntropies,
                              samples: int = 0, rng: np.random.Generator | None = None) -> float:
    """I[b, a] from the answers of a (probabilities normalised); ``samples`` > 0: Monte Carlo."""
    if not answers:
        return 0.0
    if samples > 0:
        if rng is None:
            raise ValueError("a Monte Carlo estimate needs a seeded RNG")
        p = np.array([a.probability for a in answers], dtype=np.float64)
        picks = rng.choice(len(answers), size=samples, p=p / p.sum())
        return float(h_now - np.mean([entropies(answers[i].formula) for i in picks]))
    return float(h_now - sum(a.probability * entropies(a.formula) for a in answers))


def act_information_gain(h_now: float, answers: Sequence[PossibleAnswer] | PerExpression,
                         entropies: HypotheticalEntropies, samples: int = 0,
                         rng: np.random.Generator | None = None) -> float:
    """I[b, act]: over the answers, or the mean over the expressions of each one's I (per expression)."""
    if isinstance(answers, PerExpression):
        if not answers.groups:
            return 0.0
        gains = [expected_information_gain(h_now, g, entropies, samples, rng) for g in answers.groups]
        return float(sum(gains) / len(gains))
    return expected_information_gain(h_now, answers, entropies, samples, rng)
