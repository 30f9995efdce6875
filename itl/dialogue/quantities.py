"""Decision quantities (docs/method.md, Dialogue): the belief's entropy H[b] and the act's expected reward E[R].

- H[b] = Σ_A H_B(CON_{w_g}(A | b)) over the grounded atoms, nats (the authors' code, default
  ``"marginals"``) | ``"weights"``: Σ_A H_B(w_g(A)) (thesis Eq. 5.3).  Which atoms A is the reading
  ``entropy_scope``: ``"all"`` every atom p(o) of every learned symbol p | ``"task"`` (the authors' code) only
  the atoms of the task's content symbols (``symbols``).
- E[R(act)] = 2·CON_{w_g}(R̂ is r's referent | b) − 1 (the code, default ``"referent"``: ξ_sem(r, R̂),
  with `a` under the ``set`` reading asking that R̂ be *all* satisfiers) | ``"model"``:
  2·CON_{w_g}(Ψ(MAP_{w_g}(b)) | b) − 1, the probability of the whole MAP model (thesis Eq. 5.4).
- E[R(q)] = −C̃(q) for a question (:mod:`itl.dialogue.costs`).
"""

from __future__ import annotations

import functools
from collections.abc import Collection, Sequence

import numpy as np

from itl.belief.state import Belief
from itl.dialogue.answers import referent_formula
from itl.errors import ItlError
from itl.logic.atoms import atom_key
from itl.logic.formula import Atom
from itl.logic.simplify import mk_and, mk_not
from itl.reasoning.entropy import binary_entropy

ENTROPIES = ("marginals", "weights")
ACT_VALUES = ("referent", "model")
ACT_EIGS = ("pairs", "mean")  # a two-expression act's I: over referent pairs, or the mean over its expressions
ENTROPY_SCOPES = ("all", "task")


def check_choice(name: str, value: str, choices: Sequence[str]) -> str:
    if value not in choices:
        raise ItlError(f"{name} must be one of {', '.join(choices)}, not {value!r}")
    return value


def scoped_atoms(belief: Belief, symbols: Collection[str] | None) -> tuple[str, ...]:
    """The atoms H[b] sums over: every grounded atom (``symbols`` None), else those of ``symbols`` (object-major,
    as :meth:`Belief.atoms`; a symbol the belief does not ground has none)."""
    if symbols is None:
        return tuple(belief.atoms())
    return _scoped(tuple(belief.objects), tuple(belief.vocabulary), frozenset(symbols))


@functools.lru_cache(maxsize=64)
def _scoped(objects: tuple[str, ...], vocabulary: tuple[str, ...], wanted: frozenset[str]) -> tuple[str, ...]:
    """One tuple per scene, vocabulary and scope: every hypothetical belief of a decision asks for it, and the
    engine remembers an atoms sequence's plan by identity."""
    return tuple(atom_key(p, o) for o in objects for p in vocabulary if p in wanted)


def belief_entropy(belief: Belief, entropy: str = "marginals", symbols: Collection[str] | None = None) -> float:
    """H[b] in nats over every grounded atom, or only over the atoms of ``symbols`` (the ``task`` scope);
    see the module docstring for the readings."""
    if entropy == "marginals" and symbols is None:
        return belief.entropy("grounded")
    atoms = scoped_atoms(belief, symbols)
    if entropy == "marginals":
        return belief.entropy("grounded", atoms=atoms)
    check_choice("entropy", entropy, ENTROPIES)
    values = belief.weights("grounded")
    return float(binary_entropy(np.array([values[a] for a in atoms], dtype=np.float64)).sum())


def referent_value(belief: Belief, ref, predicted: Sequence[str], a_referent: str = "set") -> float:
    """2·CON_{w_g}(R̂ is r's referent | b) − 1 (−1 when R̂ cannot be a referent, e.g. empty)."""
    f = referent_formula(ref, predicted, belief.objects, a_referent)
    return -1.0 if f is None else 2.0 * belief.con(f) - 1.0


def model_value(belief: Belief) -> float:
    """2·CON_{w_g}(Ψ(MAP_{w_g}(b)) | b) − 1: the probability of the whole MAP assignment."""
    world = mk_and(*(Atom.from_key(a) if v else mk_not(Atom.from_key(a))
                     for a, v in belief.map_assignment("grounded").items()))
    return 2.0 * belief.con(world) - 1.0


def act_value(belief: Belief, ref, predicted: Sequence[str], how: str = "referent", a_referent: str = "set") -> float:
    """E[R(act)] under the ``act-value`` reading ``how``."""
    if how == "referent":
        return referent_value(belief, ref, predicted, a_referent)
    check_choice("act-value", how, ACT_VALUES)
    return model_value(belief)
