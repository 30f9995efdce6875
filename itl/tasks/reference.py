"""Reference-resolution tasks "Show me r." sampled from a ground-truth world (DESIGN §9).

Sampling: a target object, a non-empty subset of its true labels, and a quantifier — with probability
``quantifier_prob`` one with consequences (`every` or `the n`, equally likely), else `a`; `the n`
takes n = the number of true satisfiers, so every sampled expression refers in the ground truth
(checked again against reference semantics before a task is kept).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from itl.language.generator import describe
from itl.language.lexicon import Lexicon
from itl.language.messages import ShowMe, render
from itl.logic.formula import RefExpr
from itl.logic.quantifiers import Quantifier
from itl.logic.semantics import candidates, count_referents
from itl.world import World


@dataclass(frozen=True)
class ReferenceTask:
    """One "Show me r." task: its LF, English text, and the truth the teacher judges against."""

    index: int
    scene_id: int
    ref: RefExpr
    text: str
    satisfiers: frozenset[str]  # O' in the ground truth

    @property
    def instruction(self) -> ShowMe:
        return ShowMe(self.ref)


def sample_refexpr(world: World, rng: np.random.Generator, quantifier_prob: float,
                   lexicon: Lexicon | None = None, max_tries: int = 100) -> RefExpr:
    """A referential expression that refers successfully in ``world``'s ground truth."""
    model = world.model
    for _ in range(max_tries):
        target = model.objects[int(rng.integers(len(model.objects)))]
        labels = sorted(p for p, ext in model.unary.items() if target in ext)
        if not labels:
            continue
        k = int(rng.integers(1, len(labels) + 1))
        chosen = sorted(rng.choice(labels, size=k, replace=False).tolist())
        if rng.random() < quantifier_prob:
            q = Quantifier("every") if rng.random() < 0.5 else None
        else:
            q = Quantifier("a")
        probe = describe(Quantifier("a"), chosen, lexicon=lexicon).to_refexpr()
        if q is None:
            q = Quantifier("the", len(candidates(probe, model)))
        ref = describe(q, chosen, lexicon=lexicon).to_refexpr()
        if count_referents(ref, model):
            return ref
    raise ValueError(f"scene {world.scene_id}: no referring expression found in {max_tries} tries")


def sample_task(world: World, index: int, rng: np.random.Generator, quantifier_prob: float,
                lexicon: Lexicon | None = None) -> ReferenceTask:
    ref = sample_refexpr(world, rng, quantifier_prob, lexicon)
    return ReferenceTask(index, world.scene_id, ref, render(ShowMe(ref), lexicon),
                         candidates(ref, world.model))
