"""``itl bench update``: one whole belief Update — Algorithm 1 of docs/method.md: Δ ∧ φ compiled, the scene's
labels from the base-weight marginals, the prototypes, the grounded weights — at 4, 8, 12, 16 objects × 13
symbols, beside ProbLog's own pipeline on the updated belief's program.

Two workloads:

* ``chapter4``: the π_sem agent's belief after a seeded chapter-4 stream (the beliefs ``itl bench infer
  --peers`` exports, :func:`itl.benchmarking.peer_workloads.chapter4_belief`); the new utterances are the task
  analyses Φ(t) of four instructions over the blocks vocabulary ("Show me the one red cube.", …);
* ``new-symbol``: the same chapter-4 beliefs, told instructions with a word the belief has not heard ("Show me
  the one shiny cube.", …): the Update adds the symbol, so the belief program is written, parsed, grounded and
  compiled anew and Δ conjoined again (what every new word and every new scene costs a learner);
* ``relational``: the engine benchmark's relational workload (:func:`itl.benchmarking.workloads.relational_belief`:
  the analyses Φ(t) ∧ ξ_sem of sampled relational instructions, "the one red cube to the left of every dotted
  cylinder", over a synthetic blocks scene with 13 symbols) in a belief, told its alternative instructions: large
  analysed formulas with nested quantifiers and counting;
* ``exactly``: the engine benchmark's synthetic belief (:func:`itl.benchmarking.workloads.belief`: "exactly c"
  constraints over random conjunctions) with its alternative utterances; the heaviest Δ per object.

An utterance Δ contradicts is skipped (it is no update).  ``update ms`` is the Update alone (what the dialogue
policy does per hypothetical answer), repeated: from the second time on, an utterance finds its analysis, its
circuit and the library's apply results where the earlier Update left them; ``first ms`` is each utterance's
first Update of the belief (a decision's hypothetical answers are each updated once), and ``engine alone`` (not
for ``new-symbol``, whose Update is a new theory) the
engine's part of those first Updates, timed by itself on a second copy of the belief: Δ ∧ φ compiled and every
scene atom's marginal under the base weights (the rest is the belief's own work: checking φ against the scene,
the labels, the prototypes, the grounded weights).  The two come from separate runs, so where an Update is
nearly all circuit work the engine's median may come out above the whole one's by the machine's noise.  ``+ marginals ms`` adds CON_{w_g} of every atom (what a real update is
followed by); the ProbLog column is ``create_from`` + ``evaluate`` of the updated belief's ``to_problog()`` text
in a capped subprocess, and ``max |d|`` compares its marginals with the belief's.
"""

from __future__ import annotations

import statistics
import time
from typing import Any

from itl.errors import InconsistentEvidence

WORKLOADS = ("chapter4", "new-symbol", "relational", "exactly")
SIZES = (4, 8, 12, 16)
INSTRUCTIONS = ("the one red cube", "every blue object", "the two green cylinders", "a dotted cube")
NEW_WORDS = ("the one shiny cube", "every wooden object", "the two tiny cylinders", "a glossy cube")


def cases(workload: str, n_objects: int, seed: int = 0) -> tuple[Any, list[Any]]:
    """(belief, candidate utterances) of a workload."""
    if workload in ("chapter4", "new-symbol"):
        from itl.analysis.task import task_theory
        from itl.benchmarking.peer_workloads import chapter4_belief
        from itl.language import parse_refexpr

        belief, _ = chapter4_belief(n_objects, seed)
        texts = INSTRUCTIONS if workload == "chapter4" else NEW_WORDS
        return belief, [task_theory(parse_refexpr(text), belief.objects) for text in texts]
    if workload == "relational":
        from itl.benchmarking import workloads

        return workloads.relational_belief(n_objects, 4, seed=seed), list(workloads.make_relational(
            n_objects, 4, seed=seed).utterances)
    if workload == "exactly":
        from itl.benchmarking import workloads

        w = workloads.make(n_objects, 4, 13, seed=seed)
        return workloads.belief(n_objects, 4, 13, seed=seed), list(w.utterances[1:])
    raise ValueError(f"unknown workload {workload!r}; expected one of {', '.join(WORKLOADS)}")


def engine_update(belief: Any, formula: Any) -> dict[str, float]:
    """The engine's part of ``belief.hypothetical(formula)``: Δ ∧ φ compiled, and the scene atoms' marginals
    under the base weights (from which the Update takes the scene's labels)."""
    from itl.belief.state import _atom_keys, _prepare, _refitted

    s = belief._s
    g, new = _prepare(s, formula)
    if new:  # a new symbol recompiles the theory: no conjunction with this Δ to time apart
        raise ValueError(f"the utterance {formula} adds the symbols {', '.join(new)}")
    keys = _atom_keys(s.scene.objects, s.vocabulary)
    theory = _refitted(s.theory, [*(f for f, _ in s.delta), g])  # the circuit order the Update would use
    return theory.conjoin(g, source="bench").marginals(weights=s.base_weights, atoms=keys)


def first_engine_times(workload: str, n_objects: int, seed: int, updates: list[Any]) -> list[float]:
    """:func:`engine_update` of each utterance once, in order, on a freshly built copy of the workload's belief."""
    belief, _ = cases(workload, n_objects, seed)
    times = []
    for f in updates:
        t = time.perf_counter()
        engine_update(belief, f)
        times.append(time.perf_counter() - t)
    return times


def bench_update(workload: str, n_objects: int, seed: int = 0, repeats: int = 5, problog: bool = True,
                 cap: float = 60.0) -> dict:
    """Median and minimum wall time of a whole Update over the workload's consistent utterances, ``repeats``
    times each; the median first Update of each and the engine's share of it; the same with every marginal;
    ProbLog on the first updated belief."""
    belief, candidates = cases(workload, n_objects, seed)
    updates, first = [], []
    for f in candidates:
        t = time.perf_counter()
        try:
            belief.hypothetical(f, source="bench")
        except InconsistentEvidence:
            continue
        first.append(time.perf_counter() - t)
        updates.append(f)
    if not updates:
        raise ValueError(f"{workload} at {n_objects} objects: every utterance contradicts Δ")
    engine = first_engine_times(workload, n_objects, seed, updates) if workload != "new-symbol" else None
    alone, with_marginals = [], []
    for _ in range(repeats):
        for f in updates:
            t = time.perf_counter()
            b = belief.hypothetical(f, source="bench")
            alone.append(time.perf_counter() - t)
            b.marginals()
            with_marginals.append(time.perf_counter() - t)
    out = {"workload": workload, "objects": n_objects, "symbols": len(belief.vocabulary),
           "delta": len(belief.delta) + 1, "utterances": len(updates), "median_ms": 1000 * statistics.median(alone),
           "min_ms": 1000 * min(alone), "first_median_ms": 1000 * statistics.median(first),
           "first_engine_median_ms": None if engine is None else 1000 * statistics.median(engine),
           "marginals_median_ms": 1000 * statistics.median(with_marginals)}
    if problog:
        from itl.benchmarking.engine import run_problog

        b = belief.hypothetical(updates[0], source="bench")
        ours = b.marginals()
        run, res = run_problog(b.to_problog(), "auto-gc", cap)
        out["problog_status"] = run.status
        if res is not None:
            theirs = res["marginals"]
            out["problog_s"] = res["seconds"]
            out["ratio"] = res["seconds"] / (out["marginals_median_ms"] / 1000)
            out["max_abs_diff"] = max(abs(ours[a] - theirs[a]) for a in ours if a in theirs)
    return out


def _ms(value: float | None) -> str:
    return f"{value:>6.1f}" if value is not None else f"{'-':>6}"


def format_rows(rows: list[dict]) -> str:
    lines = ["workload    objects  symbols  |Δ|  utterances  update ms (median, min)  first ms (engine alone)  "
             "+ marginals ms  ProbLog s  ratio  max |d|"]
    for r in rows:
        pl = (f"{r['problog_s']:>9.3f}  {r['ratio']:>4.0f}x  {r['max_abs_diff']:.0e}" if "problog_s" in r
              else f"{r.get('problog_status', '-'):>9}")
        lines.append(f"{r['workload']:<10}  {r['objects']:>7}  {r['symbols']:>7}  {r['delta']:>3}  {r['utterances']:>10}  "
                     f"{r['median_ms']:>14.1f}, {r['min_ms']:>6.1f}  {r['first_median_ms']:>14.1f} "
                     f"({_ms(r['first_engine_median_ms'])})  {r['marginals_median_ms']:>14.1f}  {pl}")
    return "\n".join(lines)
