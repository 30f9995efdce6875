"""Seeded belief-update workloads for engine benchmarks (``itl bench engine``, benchmarks/).

Shaped like the experiments: n objects × 13 unary predicates with random weights, and Δ made of
"exactly c" constraints over per-object conjunctions (instructions, "the c red cubes") plus a
few literals (pointing, corrections).  The last constraint + literals is the "new utterance".

:func:`make_relational` is the relational workload: a synthetic blocks scene (13 symbols,
objects on a grid, so every spatial relation occurs), and Δ made of the analyses Φ(t) ∧ ξ_sem(r, D)
of relational instructions sampled by the experiments' own sampler ("Show me the one red cube to the
left of every dotted cylinder.", D the true referent), grounded against the scene's relations as a
belief grounds them: nested quantifiers become counting constraints over the landmark's atoms for
every candidate referent.  Every analysis is true in the scene, so Δ always has a model.
"""

from __future__ import annotations

import random
import sys
from dataclasses import dataclass
from pathlib import Path

from itl.errors import InconsistentEvidence
from itl.logic.formula import Atom, Const, Count, Formula, Not, conj

PREDICATES = (
    "red",
    "blue",
    "green",
    "yellow",
    "white",
    "cube",
    "sphere",
    "cylinder",
    "cone",
    "dotted",
    "striped",
    "plain",
    "small",
)


@dataclass
class Workload:
    objects: list[str]
    predicates: list[str]
    weights: dict[str, float]
    base: list[Formula]  # Δ before the new utterance
    utterances: list[Formula]  # alternative "new utterances" (distinct, to defeat apply caches)

    @property
    def program(self) -> str:
        return program_text(self.weights)

    def reweights(self, rng: random.Random) -> dict[str, float]:
        return {a: round(rng.uniform(0.05, 0.95), 4) for a in self.weights}


def atom(p: str, o: str) -> Atom:
    return Atom(p, (Const(o),))


def program_text(weights: dict[str, float]) -> str:
    """The ProbLog program of independent facts with these weights."""
    return "".join(f"{w:.4f}::{a}.\n" for a, w in weights.items())


def exactly(p: str, q: str, objs: list[str], c: int) -> Count:
    """"Exactly c of the objects are p and q": the workloads' counting constraint."""
    return Count(tuple(conj(atom(p, o), atom(q, o)) for o in objs), "==", c)


def _constraint(rng: random.Random, objs: list[str], preds: list[str]) -> Formula:
    p, q = rng.sample(preds, 2)
    c = rng.randint(1, max(1, min(3, len(objs) // 2)))
    cnt = exactly(p, q, objs, c)
    lits = []
    for _ in range(rng.randint(1, 3)):
        a = atom(rng.choice(preds), rng.choice(objs))
        lits.append(a if rng.random() < 0.5 else Not(a))
    return conj(cnt, *lits)


def make(
    n_objects: int, n_constraints: int = 4, n_predicates: int = 13, seed: int = 0, n_utterances: int = 8
) -> Workload:
    """A satisfiable-by-construction-attempt workload (re-drawn until Δ has a model)."""
    from itl.reasoning import Theory

    rng = random.Random(f"{seed}-{n_objects}-{n_constraints}-{n_predicates}")
    objs = [f"o{i}" for i in range(1, n_objects + 1)]
    preds = list(PREDICATES[:n_predicates])
    weights = {atom(p, o).key: round(rng.uniform(0.05, 0.95), 4) for o in objs for p in preds}
    th = Theory.from_problog(program_text(weights))
    base: list[Formula] = []
    while len(base) < n_constraints - 1:
        f = _constraint(rng, objs, preds)
        try:
            th = th.conjoin(f)
        except InconsistentEvidence:  # redraw an inconsistent constraint
            continue
        base.append(f)
    utterances: list[Formula] = []
    tries = 0
    while len(utterances) < n_utterances and tries < 20 * n_utterances:
        tries += 1
        f = _constraint(rng, objs, preds)
        try:
            th.conjoin(f)
        except InconsistentEvidence:
            continue
        utterances.append(f)
    return Workload(objs, preds, weights, base, utterances)


NESTED_FROM = 6  # make_nested's draws are the same at every size from here on (a count's c is at most 3)


def make_nested(
    n_objects: int, n_constraints: int = 4, n_predicates: int = 13, seed: int = 0, n_utterances: int = 8
) -> Workload:
    """:func:`make` with every draw independent of ``n_objects``, so that a sweep over the object count
    varies the object count only: the constraints' predicate pairs, counts and literals come from one
    stream of ``seed`` alone, each atom's weight from a stream of its own.  (:func:`make` seeds its
    stream with the size too: its 24-object Δ holds other counts than its 32-object Δ.)

    Literals fall on o1..o4, which every scene has.  A draw is kept when it is consistent with the
    kept ones in a scene of :data:`NESTED_FROM` objects; a larger scene extends any model of that
    one (its added objects satisfy no counted conjunct), so from that size on every scene keeps the
    same draws and its Δ is the smaller scene's Δ over more objects.  Below it, counts are capped
    at ``n // 2`` and the draws kept are the scene's own."""
    from itl.reasoning import Theory

    if n_objects < 4:
        raise ValueError(f"the nested workload needs at least 4 objects (its literals fall on o1..o4), got {n_objects}")
    check_at = n_objects if n_objects < NESTED_FROM else NESTED_FROM
    stream = random.Random(f"nested-{seed}-{n_constraints}-{n_predicates}")
    preds = list(PREDICATES[:n_predicates])

    def weights(n: int) -> dict[str, float]:
        return {atom(p, f"o{i}").key: round(random.Random(f"w-{seed}-{p}-o{i}").uniform(0.05, 0.95), 4)
                for i in range(1, n + 1) for p in preds}

    def formula(draw: tuple, n: int) -> Formula:
        p, q, c, lits = draw
        objs = [f"o{i}" for i in range(1, n + 1)]
        literals = [atom(r, f"o{k}") if positive else Not(atom(r, f"o{k}")) for r, k, positive in lits]
        return conj(exactly(p, q, objs, min(c, max(1, n // 2))), *literals)

    th = Theory.from_problog(program_text(weights(check_at)))
    kept: list[tuple] = []
    for _ in range(20 * (n_constraints + n_utterances)):
        if len(kept) == n_constraints - 1 + n_utterances:
            break
        p, q = stream.sample(preds, 2)
        draw = (p, q, stream.randint(1, 3),
                tuple((stream.choice(preds), stream.randint(1, 4), stream.random() < 0.5) for _ in range(stream.randint(1, 3))))
        try:
            conjoined = th.conjoin(formula(draw, check_at))
        except InconsistentEvidence:
            continue
        if len(kept) < n_constraints - 1:
            th = conjoined  # the base Δ; each utterance is checked against the base alone
        kept.append(draw)
    formulas = [formula(d, n_objects) for d in kept]
    return Workload([f"o{i}" for i in range(1, n_objects + 1)], preds, weights(n_objects),
                    formulas[: n_constraints - 1], formulas[n_constraints - 1:])


def make_relational(n_objects: int, n_constraints: int = 4, seed: int = 0, n_utterances: int = 8,
                    symbols: tuple[str, ...] | None = None) -> Workload:
    """The relational workload: ``n_constraints - 1`` analyses in the base Δ, ``n_utterances`` more as
    alternative new utterances (``symbols``: restrict the vocabulary, e.g. for brute-force checks)."""
    import numpy as np
    from itl_sims.concepts import COLOURS, SHAPES, TEXTURES

    from itl.analysis.reference import xi_sem
    from itl.analysis.task import task_theory
    from itl.interaction.ground_truth import GroundTruth
    from itl.interaction.scenes import synthetic_world
    from itl.interaction.tasks import sample_relational_refexpr
    from itl.logic.propositional import condition

    world = synthetic_world(0, seed, n_objects)
    model, objs = world.model, list(world.objects)
    preds = list(symbols or (*TEXTURES, *COLOURS, *SHAPES))  # the learner's vocabulary, present or not
    rng = np.random.default_rng([seed, n_objects, n_constraints])
    weights = {atom(p, o).key: round(float(rng.uniform(0.05, 0.95)), 4) for o in objs for p in preds}
    relations = {f"{r}({a},{b})" for r, ext in model.binary.items() for a, b in ext}

    def known(a: Atom) -> bool | None:
        return (a.key in relations) if len(a.args) == 2 else None

    analyses: list[Formula] = []
    for _ in range(100 * (n_constraints + n_utterances)):
        if len(analyses) == n_constraints - 1 + n_utterances:
            break
        ref = sample_relational_refexpr(world, rng, 0.7, symbols=preds)
        if ref is None:
            continue
        shown = GroundTruth(model).shown(ref)
        f = condition(conj(task_theory(ref, objs), xi_sem(ref, sorted(shown), objs)), known)
        if f not in analyses:
            analyses.append(f)
    base = analyses[: n_constraints - 1]
    return Workload(objs, preds, weights, base, analyses[n_constraints - 1:])


def belief_theory(n_objects: int, n_constraints: int = 4, n_predicates: int = 13, seed: int = 0):
    """The Theory of ``make(...)``'s base Δ plus its first utterance (what the benchmark files hold)."""
    from itl.reasoning import Theory

    w = make(n_objects, n_constraints, n_predicates, seed=seed)
    th = Theory.from_problog(w.program)
    for f in [*w.base, w.utterances[0]]:
        th = th.conjoin(f)
    return th


def belief(n_objects: int, n_constraints: int = 4, n_predicates: int = 13, seed: int = 0, dim: int = 8):
    """A :class:`~itl.belief.Belief` aware of ``n_predicates`` symbols (prior 0.5) whose Δ is
    ``make(...)``'s base plus its first utterance; embeddings are seeded Gaussian rows."""
    import numpy as np

    from itl.belief import Belief

    w = make(n_objects, n_constraints, n_predicates, seed=seed)
    x = np.random.default_rng(seed).normal(size=(n_objects, dim))
    b = Belief(w.objects, x, vocabulary=w.predicates)
    for f in [*w.base, w.utterances[0]]:
        b.update(f)
    return b


def relational_belief(n_objects: int, n_constraints: int = 4, seed: int = 0, dim: int = 8):
    """A :class:`~itl.belief.Belief` aware of the relational workload's 13 symbols (prior 0.5) whose Δ is
    ``make_relational(...)``'s base; embeddings are seeded Gaussian rows.  The analyses are conditioned on the
    scene's relations already, so the belief needs none."""
    import numpy as np

    from itl.belief import Belief

    w = make_relational(n_objects, n_constraints, seed=seed)
    b = Belief(w.objects, np.random.default_rng(seed).normal(size=(n_objects, dim)), vocabulary=w.predicates)
    for f in w.base:
        b.update(f)
    return b


def query_text(th) -> str:
    """``th.program_text`` plus ``query/1`` for every probabilistic atom: a file for ``problog``/``itl infer``."""
    return th.program_text + "".join(f"query({a}).\n" for a in th.atoms)


def belief_program_text(n_objects: int, n_constraints: int = 4, n_predicates: int = 13, seed: int = 0) -> str:
    """ProbLog text of :func:`belief_theory` with every atom queried (no header comment)."""
    return query_text(belief_theory(n_objects, n_constraints, n_predicates, seed))


# Committed files under benchmarks/programs/: name -> ((n_objects, n_constraints, n_predicates, seed), header).
PROGRAM_FILES: dict[str, tuple[tuple[int, int, int, int], str]] = {
    "belief_8x13x4.pl": (
        (8, 4, 13, 0),
        "% Belief program: 8 objects x 13 predicates, 4 'exactly c' constraints over per-object conjunctions\n"
        "% (itl.benchmarking.workloads.make(8, 4, 13, seed=0), base + first utterance), as Theory.program_text.\n",
    ),
    "belief_8x6x3.pl": (
        (8, 3, 6, 7),
        "% Belief program: 8 objects x 6 predicates, 3 'exactly c' constraints over per-object conjunctions\n"
        "% (itl.benchmarking.workloads.make(8, 3, 6, seed=7), base + first utterance), as Theory.program_text\n"
        "% plus query/1 for every atom.  Regenerate: python -m itl.benchmarking.workloads benchmarks/programs\n"
        "% ProbLog's cost on files of this shape varies by two orders of magnitude with the constraints drawn;\n"
        "% the `problog FILE` command (SDD, no auto-gc), 2-core machine, ProbLog 2.3.0, seeds 0..7:\n"
        "%   0: 0.31 s, 1: 0.34 s, 2: 5.4 s, 3: 37.8 s (3.2 GB), 4: 0.26 s, 5: 2.9 s, 6: 0.70 s, 7: 4.6 s (421 MB).\n"
        "% `itl infer` takes ~0.25 s on each (same output).  See `itl bench infer`.\n",
    ),
}


def program_file_text(name: str) -> str:
    """Byte-exact text of the committed ``benchmarks/programs/<name>``."""
    args, header = PROGRAM_FILES[name]
    return header + belief_program_text(*args)


def write_program_files(directory: str | Path) -> list[Path]:
    """(Re)write every file of :data:`PROGRAM_FILES` into ``directory``."""
    out = []
    for name in PROGRAM_FILES:
        path = Path(directory) / name
        path.write_text(program_file_text(name), encoding="utf-8")
        out.append(path)
    return out


if __name__ == "__main__":
    for p in write_program_files(sys.argv[1] if len(sys.argv) > 1 else "benchmarks/programs"):
        print(p)
