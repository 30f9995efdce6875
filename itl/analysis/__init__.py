"""Formal semantic analysis (docs/method.md, Analyses): teacher messages -> ground formulas true in the scene.

Each module handles one kind of message and returns a ground propositional formula (atoms and
``Count``) over the scene's objects, ready to be added to the domain theory Δ.
"""

from itl.analysis.clarification import clarification_answer
from itl.analysis.correction import correction
from itl.analysis.reference import xi, xi_base, xi_sem
from itl.analysis.task import task_sentence, task_theory

__all__ = [
    "clarification_answer",
    "correction",
    "task_sentence",
    "task_theory",
    "xi",
    "xi_base",
    "xi_sem",
]
