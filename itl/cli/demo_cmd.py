"""``itl demo``: a short teaching session on built-in defaults — the README's main job."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("demo", help="a short reference-resolution session: π_sem vs π_base on MuJoCo scenes")
    p.add_argument("--tasks", type=int, default=12)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--scenes", choices=["sim", "synthetic"], default="sim")
    p.add_argument("--out", default="itl-demo", help="folder for the picture and the CSV (default: itl-demo)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    import pandas as pd

    from itl.errors import ItlError
    from itl.experiments.io import atomic_write_csv, atomic_write_text
    from itl.experiments.pictures import mark_referents
    from itl.experiments.resolution import RESULT_COLUMNS, ResolutionConfig, make_stream, reading_text, run_agent

    if args.tasks < 1:
        raise ItlError(f"--tasks must be positive, got {args.tasks}")
    if not args.out.strip():
        raise ItlError("--out is empty: name an output folder")
    config = ResolutionConfig(runs=1, tasks=args.tasks, seed=args.seed, scenes=args.scenes)
    print(f"itl demo: {args.tasks} 'Show me …' tasks, {config.tasks_per_scene} per scene, "
          f"{config.objects[0]}-{config.objects[1]} objects, seed {args.seed}; the learner knows no content word.")
    print(f"reading (DESIGN §9.1, the thesis's): {reading_text(config)} — for 'a' the learner points at every "
          "object it takes to satisfy φ, and is right iff those are exactly the true ones.")
    stream = make_stream(config, 0)
    rows: list[dict] = []
    for agent in config.agents:
        r, trace = run_agent(config, 0, agent, stream)
        rows += r
        print()
        print("\n".join(trace))
    results = pd.DataFrame(rows, columns=RESULT_COLUMNS)
    out = Path(args.out)
    atomic_write_csv(out / "results.csv", results)
    last = results[results["task"] == results["task"].max()].set_index("agent")
    summary = pd.DataFrame({
        "correct": results.groupby("agent")["correct"].sum(),
        "tasks": results.groupby("agent")["task"].count(),
        "cum_reward": last["cum_reward"],
        "mean_f1": last["mean_f1"].round(3),
    }).loc[list(config.agents)]
    summary.index = [f"π_{a}" for a in summary.index]
    print()
    print(summary.to_string())
    atomic_write_text(out / "summary.txt", summary.to_string() + "\n")
    task = stream.tasks[-1]
    world = stream.worlds[task.scene_id]
    if world.image is not None:
        panels = {}
        for agent in config.agents:
            row = results[(results["agent"] == agent) & (results["task"] == task.index)].iloc[0]
            panels[f"π_{agent}: {task.text}"] = (set(str(row["predicted"]).split()), set(task.satisfiers))
        picture = mark_referents(world, panels, out / "referents.png")
        print(f"\nwrote {picture} (last task: green = true referent, dashed orange = learner's answer)")
    print(f"wrote {out / 'results.csv'}")
    return 0
