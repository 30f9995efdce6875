"""``itl demo``: a short teaching session on built-in defaults that shows what FSA changes.

Two learners that know no content word play the same "Show me …" stream against a simulated
teacher: π_sem stores what each quantifier entails about the rest of the scene (formal semantic
analysis, FSA), π_base only that the objects pointed at satisfy the description.

The stream is chapter 4's protocol with two settings moved towards where FSA has something to
infer from: P(`every` / `the n`) = 0.9 (the quantifiers whose consequences reach the objects not
pointed at) and 3 tasks per scene (what one task teaches about a scene is used by the next ones
in it).  These are fixed, not chosen per seed; the default seed is 0.
"""

from __future__ import annotations

import argparse

DEMO_TASKS = 30
DEMO_TASKS_PER_SCENE = 3
DEMO_QUANTIFIER_PROB = 0.9
NEXT_STEPS = ("next: README.md, section 'Next steps' (teach it yourself with `itl chat`, the notebooks in "
              "notebooks/, ProbLog queries on the belief); the notation is in docs/notation.md")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("demo", help="a short reference-resolution session: π_sem (with FSA) vs π_base on MuJoCo scenes",
                       description="Two learners that know no content word are taught the same 'Show me …' tasks; "
                                   "prints each task's answers side by side (≠ where they differ) and writes "
                                   "the learning curves and a picture of one task.")
    p.add_argument("--tasks", type=int, default=DEMO_TASKS, help=f"number of tasks (default: {DEMO_TASKS})")
    p.add_argument("--seed", type=int, default=0, help="seed of the scenes and tasks (default: 0)")
    p.add_argument("--scenes", choices=["sim", "synthetic"], default="sim")
    p.add_argument("--out", default="itl-demo",
                   help="folder for the pictures, results.csv and traces.txt (default: itl-demo)")
    p.set_defaults(func=run)


def demo_config(tasks: int = DEMO_TASKS, seed: int = 0, scenes: str = "sim"):
    """The demo's protocol settings (one run, π_sem and π_base, the thesis's reading)."""
    from itl.experiments.protocols.resolution import ResolutionConfig

    return ResolutionConfig(runs=1, tasks=tasks, seed=seed, scenes=scenes,
                            tasks_per_scene=DEMO_TASKS_PER_SCENE, quantifier_prob=DEMO_QUANTIFIER_PROB)


def _answer(row) -> str:
    return "✓" if row["correct"] else f"✗ {row['predicted'] or '(none)'}"


def task_table(results, agents: tuple[str, ...]) -> list[str]:
    """One line per task: instruction, true referent, each agent's answer (✓ or ✗ + its ids), ≠ if they differ."""
    by_agent = {a: results[results["agent"] == a].set_index("task") for a in agents}
    first = by_agent[agents[0]]
    width = max(len("instruction"), *(len(t) for t in first["instruction"]))
    truth_w = max(len("true referent"), *(len(str(t)) for t in first["truth"]))
    cols = {a: max(len(f"π_{a}"), *(len(_answer(r)) for _, r in by_agent[a].iterrows())) for a in agents}
    lines = [f"{'task':>4}  {'instruction':<{width}}  {'true referent':<{truth_w}}  "
             + "  ".join(f"{'π_' + a:<{cols[a]}}" for a in agents).rstrip()]
    for task, row in first.iterrows():
        answers = [_answer(by_agent[a].loc[task]) for a in agents]
        differ = len({by_agent[a].loc[task, "predicted"] for a in agents}) > 1
        line = (f"{task + 1:>4}  {row['instruction']:<{width}}  {row['truth']:<{truth_w}}  "
                + "  ".join(f"{s:<{cols[a]}}" for s, a in zip(answers, agents, strict=True)))
        lines.append(line + "  ≠" if differ else line.rstrip())
    return lines


def run(args: argparse.Namespace) -> int:
    from itl.errors import ItlError
    from itl.files import check_output_folder

    if args.tasks < 1:
        raise ItlError(f"--tasks must be positive, got {args.tasks}")
    if args.seed < 0:
        raise ItlError(f"--seed must be a non-negative integer, got {args.seed}")
    out = check_output_folder(args.out)  # before any work: a demo that ends in a write error wastes its time

    import pandas as pd

    from itl.experiments.protocols.resolution import RESULT_COLUMNS, make_stream, reading_text, run_agent
    from itl.experiments.report.io import atomic_write_csv, atomic_write_text
    from itl.experiments.report.pictures import mark_referents
    from itl.experiments.report.plots import learning_curves

    config = demo_config(args.tasks, args.seed, args.scenes)
    print(f"itl demo: {args.tasks} 'Show me …' tasks, {config.tasks_per_scene} per scene, "
          f"{config.objects[0]}-{config.objects[1]} objects, P(every / the n) = {config.quantifier_prob}, "
          f"seed {args.seed}; both learners start knowing no content word.")
    print("π_sem stores what the quantifier entails about the objects not pointed at (formal semantic analysis, "
          "FSA); π_base stores only that the objects pointed at fit the description.")
    print(f"reading: {reading_text(config)} — for 'a' the learner points at every object it believes fits, "
          "and is right iff those are exactly the true ones.")
    stream = make_stream(config, 0)
    rows: list[dict] = []
    traces: list[str] = []
    for agent in config.agents:
        r, trace = run_agent(config, 0, agent, stream)
        rows += r
        traces += trace + [""]
    results = pd.DataFrame(rows, columns=RESULT_COLUMNS)
    atomic_write_csv(out / "results.csv", results)
    atomic_write_text(out / "traces.txt", "\n".join(traces))
    print()
    print("\n".join(task_table(results, config.agents)))
    last = results[results["task"] == results["task"].max()].set_index("agent")
    summary = pd.DataFrame({
        "correct": results.groupby("agent")["correct"].sum(),
        "tasks": results.groupby("agent")["task"].count(),
        "cum_reward": last["cum_reward"],
        "mean_f1": last["mean_f1"].round(3),
    }).loc[list(config.agents)]
    summary.index = [f"π_{a}" for a in summary.index]
    pivot = results.pivot(index="task", columns="agent", values="predicted")
    differ = [int(t) for t in pivot.index if pivot.loc[t].nunique() > 1]
    print()
    print(summary.to_string())
    print(f"the answers differ on {len(differ)} of {args.tasks} tasks (≠); cum_reward: +1 per right answer, "
          "−1 per wrong one; mean_f1: running mean of each answer's F1 against the true referent")
    atomic_write_text(out / "summary.txt", summary.to_string() + "\n")
    curves = learning_curves(results, out / "curves.png",
                             title=f"itl demo: π_sem vs π_base, {args.tasks} tasks, seed {args.seed}")
    print(f"\nwrote {curves} (cumulative reward and running mean F1 per task)")
    task = stream.tasks[differ[-1] if differ else -1]
    world = stream.worlds[task.scene_id]
    if world.image is not None:
        panels = {}
        for agent in config.agents:
            row = results[(results["agent"] == agent) & (results["task"] == task.index)].iloc[0]
            panels[f"π_{agent}, task {task.index + 1}: {task.text}"] = (set(str(row["predicted"]).split()),
                                                                      set(task.satisfiers))
        picture = mark_referents(world, panels, out / "referents.png")
        which = "the last task where the answers differ" if differ else "the last task"
        print(f"wrote {picture} ({which}: green = true referent, dashed orange = learner's answer)")
    print(f"wrote {out / 'results.csv'}, {out / 'traces.txt'} (the whole conversation of both learners)")
    print()
    print(NEXT_STEPS)
    return 0
