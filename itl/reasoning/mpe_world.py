"""The most probable world (ProbLog's MPE) as a value: its atoms, and both of its probabilities.

``problog mpe`` prints the *joint* probability of the world with the evidence, P(world, evidence); what a
reader of a belief often wants is the *conditional* one, P(world | evidence) = joint / P(evidence).  An
:class:`MpeWorld` carries both, named, so that neither is mistaken for the other.
"""

from __future__ import annotations

import html
from dataclasses import dataclass, field


@dataclass(frozen=True, slots=True)
class MpeWorld:
    """A most probable world.

    ``assignment``: the probabilistic atoms, true or false (:meth:`Theory.mpe`: every probabilistic fact and
    annotated-disjunction member of the program; :meth:`Belief.mpe`: the grounded atoms p(o));
    ``facts``: the user's own probabilistic facts and annotated-disjunction members of a belief's rules
    (``0.6::on(o1,o2).``), apart from its grounded atoms (empty for a :class:`Theory`, whose facts are the
    assignment);
    ``derived``: each derived atom (a rule head, or a query that is no probabilistic atom), true or false in
    that world;
    ``probability``: the joint P(world, evidence) — what ``problog mpe`` prints as ``% Probability``;
    ``conditional``: P(world | evidence) = probability / P(evidence).
    ProbLog's internal atoms (``choice(...)`` of probabilistic rules, an annotated disjunction's "none
    chosen") are maximised over, never listed.
    """

    assignment: dict[str, bool]
    derived: dict[str, bool]
    probability: float
    conditional: float
    facts: dict[str, bool] = field(default_factory=dict)

    def true_atoms(self) -> list[str]:
        """The atoms true in the world: the assignment's, the facts', then the derived ones."""
        return [a for part in (self.assignment, self.facts, self.derived) for a, v in part.items() if v]

    def _repr_html_(self) -> str:
        sections = [("probabilistic atoms", self.assignment), ("probabilistic facts of the rules", self.facts),
                    ("derived atoms (rule heads)", self.derived)]
        rows = []
        for title, part in sections:
            if not part:
                continue
            true = ", ".join(f"<code>{html.escape(a)}</code>" for a, v in part.items() if v) or "—"
            false = ", ".join(f"<code>{html.escape(a)}</code>" for a, v in part.items() if not v) or "—"
            rows.append(f"<tr><th style='text-align:left'>{title}</th><td>true: {true}<br>false: {false}</td></tr>")
        return ("<div><p><b>MPE world</b>: probability P(world, evidence) = "
                f"{self.probability:.6g}, conditional P(world | evidence) = {self.conditional:.6g}</p>"
                f"<table>{''.join(rows)}</table></div>")


__all__ = ["MpeWorld"]
