"""The readings of the protocols that the analyses, the teacher and the decisions share (docs/method.md, Readings).

``a-referent``: what "Show me a φ." asks for (``set``: every satisfier, the thesis; ``member``: any one);
``task-theory``: whether Φ(t) of an instruction is stored in Δ when the task starts (``stored``, the thesis) or
only conjoined to select the MAP referent (``hypothetical``); ``questions``: the learner's question policy
(``eig``, the thesis's; ``never``; ``fixed``, :mod:`itl.interaction.question_policy`).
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


QUESTION_POLICIES = ("eig", "never", "fixed")  # docs/method.md, Readings `questions`; the thesis's first
QUESTION_POLICY_ALIASES = {"none": "never"}  # an older name of ``never`` (results folders written with it still load)


def check_question_policy(name: str) -> str:
    """The canonical name of a question policy (``none`` is read as ``never``)."""
    name = QUESTION_POLICY_ALIASES.get(name, name)
    if name not in QUESTION_POLICIES:
        raise ItlError(f"question policy must be one of {', '.join(QUESTION_POLICIES)}, not {name!r}")
    return name
