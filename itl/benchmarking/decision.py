"""``itl bench decision``: one dialogue decision (all candidate actions, exact EIG) at 6, 8, 10 objects ×
13 known symbols, and a sample of its answer probabilities recomputed by ProbLog's own pipeline.

The belief knows all 13 block symbols and holds Φ(t) of "Show me the two red cubes." plus one earlier
answer; the candidates are the act and every question of the dialogue protocol (docs/method.md, Protocols; 3 explorations, 2 × |O|
clarifications).  A decision's time includes MAP_{w_g} for R̂ and every hypothetical update; the
process CPU time is reported beside the wall time (on a shared machine the wall time is mostly waiting).
"""

from __future__ import annotations

import dataclasses
import statistics
import time

import numpy as np
from itl_sims.concepts import BLOCK_CONCEPTS

from itl.belief import Belief
from itl.dialogue.actions import Act
from itl.dialogue.answers import act_answers, question_answers
from itl.dialogue.policy import DecisionSettings, Policy
from itl.dialogue.questions import candidate_questions
from itl.language import parse_refexpr
from itl.language.messages import PointAnswer
from itl.logic.propositional import instantiate_ref
from itl.logic.semantics import candidates

TASK = "the two red cubes"


def decision_belief(n_objects: int, seed: int = 0, dim: int = 16) -> tuple[Belief, object]:
    from itl.analysis.task import task_theory

    objects = [f"o{i}" for i in range(1, n_objects + 1)]
    x = np.random.default_rng(seed).normal(size=(n_objects, dim))
    b = Belief(objects, x, vocabulary=BLOCK_CONCEPTS)
    ref = parse_refexpr(TASK)
    b.update(task_theory(ref, objects), source=f"Show me {TASK}.")
    b.update(instantiate_ref(parse_refexpr("a cube"), objects[0], objects), source="is this a cube? yes")
    return b, ref


def _fresh(b: Belief) -> Belief:
    """The same belief without its query cache (each timed decision starts cold)."""
    return Belief._wrap(dataclasses.replace(b._s, cache={}))


def one_decision(b: Belief, ref, theta=(0.2, 1.5)):
    """R̂ from MAP_{w_g}, then the policy's decision over the act and every question."""
    r_hat = tuple(sorted(candidates(ref, b.map_model("grounded")), key=b.objects.index)) or (b.objects[0],)
    policy = Policy(theta, DecisionSettings("sem"))
    return policy.decide(b, [Act(PointAnswer(pointing=r_hat), ref), *candidate_questions(ref, b.objects)])


def bench_decision(n_objects: int, repeats: int = 5, seed: int = 0, sample: int = 8, problog: bool = True,
                   cap: float = 120.0) -> dict:
    b, ref = decision_belief(n_objects, seed)
    times, cpu, decision = [], [], None
    for _ in range(repeats):
        fb = _fresh(b)
        t, c = time.perf_counter(), time.process_time()
        decision = one_decision(fb, ref)
        times.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    assert decision is not None
    out = {"objects": n_objects, "repeats": repeats, "symbols": len(b.vocabulary),
           "candidates": len(decision.candidates), "answers": sum(c.answers for c in decision.candidates), "hypothetical_updates": decision.updates,
           "median_s": statistics.median(times), "min_s": min(times),
           "median_cpu_s": statistics.median(cpu), "chosen": decision.chosen.text}
    if problog:
        out.update(problog_check(b, ref, decision, sample, cap))
    return out


def problog_check(b: Belief, ref, decision, sample: int, cap: float) -> dict:
    """CON_{w_g}(φ | b) of ``sample`` answers (spread over the candidates) by ProbLog vs the engine."""
    from itl.benchmarking.engine import run_problog
    from itl.reasoning.render import formula_to_problog

    formulas = []
    for c in decision.candidates:
        got = (act_answers(b, ref, "sem") if isinstance(c.action, Act) else question_answers(b, c.action, "sem"))
        formulas += [a.formula for a in got[:2]]
    step = max(1, len(formulas) // sample)
    chosen = formulas[::step][:sample]
    t = time.perf_counter()
    ours = [b.con(f) for f in chosen]
    itl_s = time.perf_counter() - t
    text = b.to_problog(kind="grounded") + "".join(
        formula_to_problog(f, f"answer{i}", evidence=False) + f"\nquery(answer{i}).\n" for i, f in enumerate(chosen))
    run, res = run_problog(text, "auto-gc", cap)
    if res is None:
        return {"problog_status": run.status, "answers_checked": len(chosen)}
    theirs = [res["marginals"][f"answer{i}"] for i in range(len(chosen))]
    return {"problog_status": "ok", "answers_checked": len(chosen), "problog_s": res["seconds"],
            "itl_con_s": itl_s, "ratio": res["seconds"] / itl_s if itl_s > 0 else float("inf"),
            "max_abs_diff": max(abs(a - c) for a, c in zip(ours, theirs, strict=True))}
