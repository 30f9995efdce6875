"""``itl train dialogue``: learn θ of the dialogue policy by SARSA (thesis Algorithm 2) on V_train;
``itl train encoder``: the label-free vision encoder (:mod:`itl.cli.train_encoder`)."""

from __future__ import annotations

import argparse

from itl.cli.config_options import add_setting, given
from itl.cli.dialogue_options import add_dialogue_arguments, dialogue_fields
from itl.cli.executor_options import add_executor_arguments, executor_from_args
from itl.errors import ItlError
from itl.experiments.protocols.base import SCENE_SOURCES, TRAIN_TASKS


def register(sub: argparse._SubParsersAction) -> None:
    from itl.cli import train_encoder

    train = sub.add_parser("train", help="learn the dialogue policy's θ (SARSA) or the vision encoder (self-supervised)")
    what = train.add_subparsers(dest="what", metavar="{dialogue,encoder}", required=True)
    p = what.add_parser("dialogue", help="learn the dialogue policy's θ (SARSA) and write theta.json")
    p.add_argument("--agent", default="sem", help="sem, base, mix1 or mix2 (or several, comma-separated)")
    p.add_argument("--tasks", type=int, default=None,
                   help=f"training tasks over V_train (default {TRAIN_TASKS.default})")
    p.add_argument("--seed", type=int, default=None)
    p.add_argument("--objects", default=None, help="objects per scene, e.g. 6-8")
    add_setting(p, "--scenes", choices=SCENE_SOURCES)
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--out", required=True, help="output folder: theta.json, trajectory.csv, trajectory.png")
    add_dialogue_arguments(p)
    add_executor_arguments(p)
    p.set_defaults(func=run)
    train_encoder.register(what)


def run(args: argparse.Namespace) -> int:
    from itl.experiments.run.shutdown import signals_interrupt

    with signals_interrupt():
        return _run(args)


def _run(args: argparse.Namespace) -> int:
    from pathlib import Path

    import pandas as pd

    from itl.cli.experiment_cmd import _range
    from itl.dialogue.plots import theta_trajectory_plot
    from itl.experiments.protocols.dialogue import V_TRAIN, DialogueConfig, TrainConfig
    from itl.experiments.report.io import atomic_write_csv, atomic_write_json, atomic_write_text
    from itl.experiments.run.executors import Job
    from itl.progress import progress_bar

    if not args.out.strip():
        raise ItlError("--out is empty: name an output folder")
    agents = tuple(a.strip() for a in args.agent.split(",") if a.strip())
    try:
        objects = None if args.objects is None else _range(args.objects)
    except argparse.ArgumentTypeError as exc:
        raise ItlError(f"--objects: {exc}") from None
    config = DialogueConfig(runs=1, agents=agents, **given(train_tasks=args.tasks, seed=args.seed, objects=objects,
                                                           scenes=args.scenes), **dialogue_fields(args))
    job_config = TrainConfig(config.to_dict(), agents)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    jobs = [Job("dialogue-train", job_config.to_dict(), i) for i in range(len(agents))]
    done: dict[int, tuple[pd.DataFrame, str]] = {}
    bar = progress_bar(total=len(agents) * config.train_tasks, unit="task", desc=f"train → {out.name}",
                       disable=args.no_progress)
    with executor_from_args(args) as executor:
        try:
            failures = executor.run(jobs, lambda job, o: done.__setitem__(job.run, (o.frame, o.trace)), bar.update)
        finally:
            bar.close()
    if failures:
        raise ItlError(f"training {agents[failures[0].job.run]} failed: {failures[0].message}")
    trajectory = pd.concat([done[i][0] for i in range(len(agents))], ignore_index=True)
    theta = {a: [float(g["theta_info"].iloc[-1]), float(g["theta_reward"].iloc[-1])]
             for a, g in ((a, trajectory[trajectory["agent"] == a]) for a in agents)}
    atomic_write_csv(out / "trajectory.csv", trajectory)
    theta_trajectory_plot(trajectory, out / "trajectory.png", trainer=config.trainer)
    atomic_write_text(out / "trace.txt", "\n".join(done[i][1] for i in range(len(agents))) + "\n")
    atomic_write_json(out / "theta.json", {"theta": theta, "vocabulary": list(V_TRAIN), "config": config.to_dict()})
    for a, t in theta.items():
        print(f"π_{a}: θ = [{t[0]:.4f}, {t[1]:.4f}]  (θ1 weighs I[b,a], θ2 E[R(a)]; thesis θ_sem = [0.2, 1.5], "
              f"θ_base = [0.2, 1.0])")
    print(f"wrote {out}/theta.json, trajectory.csv, trajectory.png")
    return 0
