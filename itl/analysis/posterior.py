"""Posterior marginals of scene atoms given an analysed formula (what ``itl analyse --marginals`` shows).

The learner observes spatial relations but not properties: relation atoms are conditioned on the
scene's facts (closed world), and every unary atom p(o) — each object × each property the formula
mentions — gets its probability given the formula, from independent priors (default 0.5).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from itl.analysis.marginals import analysed_marginals
from itl.logic.atoms import atom_key
from itl.logic.formula import OBJECT, Formula
from itl.logic.model import Model
from itl.logic.propositional import condition
from itl.logic.signature import check_compatible, signature


def unary_atom_keys(predicates: Iterable[str], objects: Iterable[str]) -> list[str]:
    """``p(o)`` keys, predicate-major in the given orders."""
    objs = list(objects)
    return [atom_key(p, o) for p in predicates for o in objs]


def posterior_marginals(formula: Formula, model: Model, predicates: Iterable[str] | None = None,
                        weights: Mapping[str, float] | None = None) -> dict[str, float]:
    """P(p(o) | formula, observed relations) for every object and unary ``predicates`` (default: the formula's)."""
    sig = signature(formula)
    check_compatible(sig, model.signature)
    preds = sorted(p for p, a in sig.items() if a == 1 and p != OBJECT) if predicates is None else list(predicates)
    relations = sorted(p for p, a in sig.items() if a == 2)
    observed = condition(formula, model.relation_facts(relations))
    return analysed_marginals(observed, unary_atom_keys(preds, model.objects), weights)
