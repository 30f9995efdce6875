"""Rewards, per-task F1 and the learning curves built from them: the one place that scores (docs/method.md, Protocols).

Rewards are read off what the teacher *said*, so a human teacher scores the same way as the simulated
one: "Correct." / "You have executed the task correctly." +1, "No. Here it is." (after an answer) and
"No. This is r." −1, silence 0, a question −C(q) (Eq. 5.1).  F1 compares the learner's prediction with
the ground truth and is only known when the teacher knows the truth.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import TypeVar

import numpy as np

from itl.analysis.readings import check_a_referent
from itl.dialogue.costs import DEFAULT_COSTS, Costs
from itl.errors import ItlError
from itl.language.messages import (
    ClarificationQuestion,
    Correct,
    ExplorationQuestion,
    Message,
    NoHereItIs,
    TaskCorrect,
    ThisIs,
)
from itl.logic.formula import RefExpr, content_symbols

P = TypeVar("P")
F1_READINGS = ("first", "final", "mean")  # docs/method.md, Readings `f1`


def question_cost(question: Message, answer: Message, costs: Costs = DEFAULT_COSTS) -> float:
    """C(q) = c_point·Obj(q) + c_ref·Sym(q): objects pointed at in the answer, content symbols asked about."""
    if not isinstance(question, ExplorationQuestion | ClarificationQuestion):
        raise TypeError(f"not a question: {question!r}")
    n_objects = 1 if isinstance(question, ClarificationQuestion) else len(answer.pointing)
    return costs.point * n_objects + costs.ref * len(content_symbols(question.ref))


def reward(learner: Message | object, teacher: Message | None, costs: Costs = DEFAULT_COSTS) -> float:
    """The reward of one exchange, from the teacher's reply to the learner's message or action."""
    if isinstance(learner, ExplorationQuestion | ClarificationQuestion):
        if teacher is None:
            raise ValueError("a question needs an answer to be scored")
        return -question_cost(learner, teacher, costs)
    if isinstance(teacher, Correct | TaskCorrect):
        return 1.0
    if isinstance(teacher, NoHereItIs | ThisIs):
        return -1.0
    return 0.0


def set_f1(predicted: Iterable[str], truth: Iterable[str]) -> float:
    """Micro F1 of referent membership over the objects: 2TP / (2TP + FP + FN).

    Objects in neither set are true negatives and do not count; two empty sets agree perfectly.
    """
    p, t = set(predicted), set(truth)
    tp = len(p & t)
    denom = 2 * tp + len(p - t) + len(t - p)
    return 1.0 if denom == 0 else 2 * tp / denom


def reference_f1(ref: RefExpr, pointed: Iterable[str], satisfiers: Iterable[str], a_referent: str = "set") -> float:
    """Eq. 4.12 for "Show me r.": F1 between the pointed objects and the true satisfiers — except for
    `a` under the ``"member"`` reading, where it is 1 iff exactly one true satisfier was pointed at.

    Under ``"set"`` (the thesis; docs/method.md, Readings) `a` r's referent is {{o} : o satisfies φ}, so precision
    and recall compare the predicted with the true satisfier sets, like `every` and `the n`."""
    check_a_referent(a_referent)
    p = frozenset(pointed)
    if ref.quantifier.kind == "a" and a_referent == "member":
        return 1.0 if len(p) == 1 and p <= frozenset(satisfiers) else 0.0
    return set_f1(p, satisfiers)


def rearrangement_f1(predicted: Sequence[Iterable[str]], truth: Sequence[Iterable[str]]) -> float:
    """Micro F1 over the objects of both referents (direct, indirect), predicted vs true."""
    tp = fp = fn = 0
    for p, t in zip(predicted, truth, strict=True):
        ps, ts = set(p), set(t)
        tp, fp, fn = tp + len(ps & ts), fp + len(ps - ts), fn + len(ts - ps)
    denom = 2 * tp + fp + fn
    return 1.0 if denom == 0 else 2 * tp / denom


def task_f1(reading: str, final: float, predictions: Sequence[P], score: Callable[[P], float]) -> float:
    """A task's F1 under the reading ``f1``: ``score`` of the learner's prediction at its first decision
    (``first``: after Update(b, Φ(t)), before any question or attempt), the F1 of its last pointing or plan
    (``final``, given as ``final``), or the mean of ``score`` over its decisions (``mean``).  A task with no
    decision recorded has only its final F1."""
    if reading not in F1_READINGS:
        raise ItlError(f"f1 must be one of {', '.join(F1_READINGS)}, not {reading!r}")
    if reading == "final" or not predictions:
        return final
    if reading == "first":
        return float(score(predictions[0]))
    return float(np.mean([score(p) for p in predictions]))


def cumulative_reward(rewards: Sequence[float]) -> np.ndarray:
    """cR[t] = Σ_{i ≤ t} reward[i]."""
    return np.cumsum(np.asarray(rewards, dtype=float))


def running_mean(values: Sequence[float]) -> np.ndarray:
    """mF1[t] = mean of values[0..t]."""
    arr = np.asarray(values, dtype=float)
    if arr.size == 0:
        return arr
    return np.cumsum(arr) / np.arange(1, arr.size + 1)
