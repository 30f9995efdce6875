"""ProbLog-text queries on a belief: ``b.query("cube(X)", evidence="red(o1)")``, ``b.con("cuboid(o1)")``.

A belief knows these predicates: its vocabulary V (unary), ``object/1``, the predicates its rules
define, and the observed relations (binary: those of the scene and the spatial relations, closed
world).  Anything else is a typo or a symbol the learner has never met, and is an error naming it
with the closest known names — never a silent probability 0.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from itl.errors import InconsistentEvidence, ItlError
from itl.logic.formula import Bottom, Formula, Quantified, RefExpr, Top
from itl.reasoning.query import (
    answer_table,
    check_goal,
    condition_on,
    evidence_formula,
    instance_text,
    parse_goal,
    substitutions,
    to_formula,
    unknown_predicate,
)


def known_predicates(b: Any) -> set[tuple[str, int]]:
    """(name, arity) of every predicate a query on ``b`` may use."""
    return snapshot_predicates(b._s)


def snapshot_predicates(s: Any) -> set[tuple[str, int]]:
    """(name, arity) of every predicate of a belief snapshot's program, relations closed-world."""
    from itl.logic.formula import OBJECT
    from itl.logic.model import SPATIAL_RELATIONS

    known = {(p, 1) for p in s.vocabulary} | {(OBJECT, 1)} | set(s.derived)
    known |= {(r.partition("(")[0], 2) for r in s.scene.relations}
    known |= {(r, 2) for r in SPATIAL_RELATIONS}
    return known


def check_names(b: Any, formula: Formula, what: str, text: str) -> None:
    known = known_predicates(b)
    for a in formula.atoms():
        if (a.pred, len(a.args)) not in known:
            raise unknown_predicate(a.pred, len(a.args), known, f"{what} {text!r}")


def belief_formula(b: Any, formula: Formula | str, what: str = "query") -> Formula:
    """A ground formula for ``b.con``: parsed from ProbLog text, its predicates checked."""
    if isinstance(formula, str):
        goal = parse_goal(formula, what=what)
        if not goal.ground:
            raise ItlError(f"{what} {formula!r} has the variable {goal.variables[0]}: "
                           "con() takes ground goals; use query() for answers with variables")
        f = to_formula(goal.term, goal.text)
        check_names(b, f, what, formula)
        return f
    if isinstance(formula, Formula) and not isinstance(formula, RefExpr | Quantified):
        check_names(b, formula, what, str(formula))
    return formula


def query_belief(b: Any, query: str, evidence: str | Mapping[str, bool] | Sequence[Any] | Formula | None,
                 kind: str) -> Any:
    """See :meth:`itl.belief.Belief.query`."""
    goal = parse_goal(query)
    check_goal(goal, known_predicates(b))
    theory = b.theory
    weights = b.weights(kind)
    if evidence is not None:
        ev, text = evidence_formula(evidence)
        check_names(b, ev, "evidence", text)
        prepared = b._prepare(ev)
        if isinstance(prepared, Bottom):
            raise InconsistentEvidence(f"the evidence {text!r} is false in the observed scene", culprit=text)
        if not isinstance(prepared, Top):
            theory = condition_on(theory, prepared, text)

    def probability(f: Formula) -> float:
        g = b._prepare(f)
        if isinstance(g, Top):
            return 1.0
        if isinstance(g, Bottom):
            return 0.0
        return float(theory.probability(g, weights=weights))

    if goal.ground:
        return probability(to_formula(goal.term, goal.text))
    rows = []
    for binding in substitutions(theory._core.program, goal):
        f = to_formula(goal.term, goal.text, binding)
        rows.append((binding, instance_text(goal, binding), probability(f)))
    return answer_table(goal, rows)


__all__ = ["belief_formula", "check_names", "known_predicates", "query_belief", "snapshot_predicates"]
