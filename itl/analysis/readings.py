"""The readings of the protocols that the analyses, the teacher and the decisions share (docs/method.md, Readings).

``a-referent``: what "Show me a φ." asks for (``set``: every satisfier, the thesis; ``member``: any one);
``task-theory``: whether Φ(t) of an instruction is stored in Δ when the task starts (``stored``, the thesis) or
only conjoined to select the MAP referent (``hypothetical``).
"""

from __future__ import annotations

from itl.errors import ItlError

A_REFERENTS = ("set", "member")  # docs/method.md, Readings `a-referent`; the thesis's first


def check_a_referent(a_referent: str) -> str:
    if a_referent not in A_REFERENTS:
        raise ItlError(f"a-referent must be one of {', '.join(A_REFERENTS)}, not {a_referent!r}")
    return a_referent


TASK_THEORIES = ("stored", "hypothetical")  # docs/method.md, Readings `task-theory`; the thesis's first


def check_task_theory(task_theory: str) -> str:
    if task_theory not in TASK_THEORIES:
        raise ItlError(f"task-theory must be one of {', '.join(TASK_THEORIES)}, not {task_theory!r}")
    return task_theory
