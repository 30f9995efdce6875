"""Expected question costs C̃(q) for decisions (docs/method.md, Protocols).

The realised cost C(q) = c_point·Obj(q) + c_ref·Sym(q) (Eq. 5.1) is scored from the teacher's answer
by :func:`itl.interaction.scoring.question_cost`.  Before asking, Obj is not known for `every`: C̃
replaces it by (|O| − 1)/2; `a` and a clarification point at one object, `the n` at n.
"""

from __future__ import annotations

from dataclasses import dataclass

from itl.errors import ItlError
from itl.language.messages import ClarificationQuestion, ExplorationQuestion, Message
from itl.logic.formula import content_symbols


@dataclass(frozen=True)
class Costs:
    """c_point and c_ref of Eq. 5.1 (0.1 each; the fruit task uses 0.2 / 0.6)."""

    point: float = 0.1
    ref: float = 0.1


DEFAULT_COSTS = Costs()


def expected_objects(question: Message, n_objects: int) -> float:
    """The expected Obj(q): how many objects the answer will point at."""
    if isinstance(question, ClarificationQuestion):
        return 1.0
    if not isinstance(question, ExplorationQuestion):
        raise TypeError(f"not a question: {question!r}")
    q = question.ref.quantifier
    if q.kind == "a":
        return 1.0
    if q.kind == "every":
        return (n_objects - 1) / 2
    if q.kind in ("the", "exactly"):
        return float(q.n)  # type: ignore[arg-type]
    if q.kind == "both":
        return 2.0
    raise ItlError(f"no expected cost for an exploration question with quantifier {q.symbol}")


def expected_cost(question: Message, n_objects: int, costs: Costs = DEFAULT_COSTS) -> float:
    """C̃(q) = c_point·E[Obj(q)] + c_ref·Sym(q)."""
    return costs.point * expected_objects(question, n_objects) + costs.ref * len(content_symbols(question.ref))
