"""``itl bench update``: one whole belief Update — Algorithm 1 of docs/method.md: Δ ∧ φ compiled, the scene's
labels from the base-weight marginals, the prototypes, the grounded weights — at 4, 8, 12, 16 objects × 13
symbols, beside ProbLog's own pipeline on the updated belief's program.

Two workloads:

* ``chapter4``: the π_sem agent's belief after a seeded chapter-4 stream (the beliefs ``itl bench infer
  --peers`` exports, :func:`itl.benchmarking.peer_workloads.chapter4_belief`); the new utterances are the task
  analyses Φ(t) of four instructions over the blocks vocabulary ("Show me the one red cube.", …);
* ``exactly``: the engine benchmark's synthetic belief (:func:`itl.benchmarking.workloads.belief`: "exactly c"
  constraints over random conjunctions) with its alternative utterances; the heaviest Δ per object.

An utterance Δ contradicts is skipped (it is no update).  ``update ms`` is the Update alone (what the dialogue
policy does per hypothetical answer); ``+ marginals ms`` adds CON_{w_g} of every atom (what a real update is
followed by); the ProbLog column is ``create_from`` + ``evaluate`` of the updated belief's ``to_problog()`` text
in a capped subprocess, and ``max |d|`` compares its marginals with the belief's.
"""

from __future__ import annotations

import statistics
import time
from typing import Any

from itl.errors import InconsistentEvidence

WORKLOADS = ("chapter4", "exactly")
SIZES = (4, 8, 12, 16)
INSTRUCTIONS = ("the one red cube", "every blue object", "the two green cylinders", "a dotted cube")


def cases(workload: str, n_objects: int, seed: int = 0) -> tuple[Any, list[Any]]:
    """(belief, candidate utterances) of a workload."""
    if workload == "chapter4":
        from itl.analysis.task import task_theory
        from itl.benchmarking.peer_workloads import chapter4_belief
        from itl.language import parse_refexpr

        belief, _ = chapter4_belief(n_objects, seed)
        return belief, [task_theory(parse_refexpr(text), belief.objects) for text in INSTRUCTIONS]
    if workload == "exactly":
        from itl.benchmarking import workloads

        w = workloads.make(n_objects, 4, 13, seed=seed)
        return workloads.belief(n_objects, 4, 13, seed=seed), list(w.utterances[1:])
    raise ValueError(f"unknown workload {workload!r}; expected one of {', '.join(WORKLOADS)}")


def bench_update(workload: str, n_objects: int, seed: int = 0, repeats: int = 5, problog: bool = True,
                 cap: float = 60.0) -> dict:
    """Median and minimum wall time of a whole Update over the workload's consistent utterances, ``repeats``
    times each; the same with every marginal; ProbLog on the first updated belief."""
    belief, candidates = cases(workload, n_objects, seed)
    updates = []
    for f in candidates:
        try:
            belief.hypothetical(f, source="bench")
        except InconsistentEvidence:
            continue
        updates.append(f)
    if not updates:
        raise ValueError(f"{workload} at {n_objects} objects: every utterance contradicts Δ")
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
           "min_ms": 1000 * min(alone), "marginals_median_ms": 1000 * statistics.median(with_marginals)}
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


def format_rows(rows: list[dict]) -> str:
    lines = ["workload  objects  symbols  |Δ|  utterances  update ms (median, min)  + marginals ms  "
             "ProbLog s  ratio  max |d|"]
    for r in rows:
        pl = (f"{r['problog_s']:>9.3f}  {r['ratio']:>4.0f}x  {r['max_abs_diff']:.0e}" if "problog_s" in r
              else f"{r.get('problog_status', '-'):>9}")
        lines.append(f"{r['workload']:<8}  {r['objects']:>7}  {r['symbols']:>7}  {r['delta']:>3}  {r['utterances']:>10}  "
                     f"{r['median_ms']:>14.1f}, {r['min_ms']:>6.1f}  {r['marginals_median_ms']:>13.1f}  {pl}")
    return "\n".join(lines)
