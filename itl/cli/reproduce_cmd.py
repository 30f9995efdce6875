"""``itl reproduce table-4.1|table-4.2 [--format text|csv]``: the thesis's worked-example tables;
``itl reproduce chapter-4|chapter-5|chapter-6 --out DIR``: a chapter's experiments beside the thesis's tables
(each under a plan of readings, ``--plan`` lists it: chapter 4, Tables 4.3/4.4; chapter 5, Table 5.1; chapter 6,
Tables 6.2 and 6.4);
``itl reproduce relational --out DIR``: §4.4's complex referential expressions (π_sem, π_base, π_head);
``itl reproduce all --out DIR``: all of them into DIR/chapter4, DIR/relational, DIR/chapter5, DIR/chapter6 — the
one command that writes docs/results."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from itl.cli.executor_options import add_executor_arguments, executor_from_args
from itl.errors import ItlError
from itl.experiments.report.clock import Clock, duration

TABLES = ("table-4.1", "table-4.2", "chapter-4", "relational", "chapter-5", "chapter-6", "all", "timings", "check",
          "scoreboard", "table-5.2")
CHAPTERS = ("chapter-4", "relational", "chapter-5", "chapter-6")
PLANNED = ("chapter-4", "chapter-5", "chapter-6")  # the chapters run as a plan of readings


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("reproduce", help="reproduce a table of the thesis (worked example, chapters 4-6)",
                              description="Print a table of the thesis's worked example computed by itl, or run a "
                              "chapter's experiments and write them beside the thesis's tables (all: chapters 4, "
                              "5 and 6 and the relational experiment into OUT/chapter4, OUT/relational, "
                              "OUT/chapter5, OUT/chapter6).")
    p.add_argument("table", choices=TABLES, help="table-4.1: CON/MAP under base weights; "
                   "table-4.2: support, prototypes, grounded posteriors and MAP; "
                   "chapter-4: the protocol under each reading and the three sweeps (the objects sweep goes on "
                   "to 14-16 and 28-32 objects, beyond the thesis); relational: chapter 4's "
                   "protocol with PP instructions and π_head (§4.4, NAACL 2022), and at 14-16 objects; chapter-5: the dialogue "
                   "protocol (Table 5.1, Fig. 5.2); chapter-6: rearrangement under three priors and the fruit "
                   "experiment (Tables 6.2, 6.4); all: the three chapters (each needs --out); timings: the wall and CPU "
                   "time of every result folder under --out, from their timing.json (Markdown; --format csv: CSV); "
                   "check RUN: judge a results folder under the reproducibility contract (docs/method.md) against "
                   "--against or the matching folder of docs/results; scoreboard: every quantitative finding of "
                   "chapters 4-6 scored from the result CSVs of --results (docs/results/README.md); table-5.2: the "
                   "thesis's Table 5.2 task on its Fig. 5.3 scene, after each run's evaluation (needs --out)")
    p.add_argument("--format", choices=("text", "csv"), default="text", help="text for people (default) or CSV")
    p.add_argument("folder", nargs="?", metavar="RUN",
                   help="check: the results folder to judge under the reproducibility contract (docs/method.md)")
    p.add_argument("--results", metavar="DIR", default="docs/results",
                   help="scoreboard: the results folder to score (default docs/results); --out FILE: where to write "
                   "it (default DIR/scoreboard.csv; see docs/results/README.md)")
    p.add_argument("--against", metavar="REFERENCE",
                   help="check: the folder to compare with (default: the matching folder of docs/results)")
    g = p.add_argument_group("chapters")
    g.add_argument("--out", metavar="DIR", help="output folder (a rerun resumes finished runs)")
    g.add_argument("--scenes", choices=("sim", "synthetic"), default="sim")
    g.add_argument("--seed", type=int, default=0)
    g.add_argument("--no-progress", action="store_true")
    g.add_argument("--readings", default=None,
                   help="chapters 4-6: comma-separated reading names of the chapter's plan (see --plan), or 'all' "
                   "(default: chapter 4 all; chapters 5 and 6 a trimmed plan, see --plan)")
    g.add_argument("--plan", action="store_true", help="chapters 4-6: print the plan of runs and exit")
    g = p.add_argument_group("chapter-4")
    g.add_argument("--sweep-readings", default="thesis,previous,thesis+feature-noise=0.1",
                   help="comma-separated readings the three sweeps run under, or 'all' "
                   "(default: thesis,previous,thesis+feature-noise=0.1)")
    g.add_argument("--sweep-holds", choices=("tasks", "scenes"), default="tasks",
                   help="tasks-per-scene sweep: hold N = --tasks fixed (default) or the number of scenes")
    g.add_argument("--no-sweeps", action="store_true", help="only the default protocol under each reading")
    g.add_argument("--runs", type=int, default=5, help="chapters 4, 5 and 6's rearrangement (default 5)")
    g.add_argument("--tasks", type=int, default=60, help="chapters 4, 5 and 6's rearrangement (default 60)")
    g.add_argument("--feature-noise", type=float, default=0.0, metavar="SIGMA")
    g.add_argument("--train-tasks", type=int, default=300, help="chapter 5: SARSA training tasks per agent")
    g.add_argument("--rearrangement-eig-samples", type=int, default=0, metavar="K",
                   help="chapter 6: Monte Carlo answers per EIG in the rearrangement protocol (default 0: exact; "
                   "exact EIG over a move's referent pairs, the thesis-text reading's act-eig, is the slow one); "
                   "the fruit experiment is always exact")
    add_executor_arguments(p)  # --workers, --executor local|ray, --ray-address
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.table in CHAPTERS or args.table == "all":
        if args.plan and args.table not in PLANNED:
            raise ItlError("--plan lists a chapter's runs: use it with chapter-4, chapter-5 or chapter-6")
        if not args.out and not args.plan:
            raise ItlError(f"{args.table} needs --out DIR")
    if args.table == "all":
        out, total, parts = Path(args.out), _clock(args), []
        for chapter, fn in (("chapter4", _chapter_4), ("relational", _relational), ("chapter5", _chapter_5),
                            ("chapter5/table_5_2_fig_5_3", _table_5_2),
                            ("chapter6", _chapter_6)):
            args.out = str(out / chapter)
            print(f"== {chapter} → {args.out}", flush=True)
            clock = _clock(args)
            fn(args)
            parts.append(f"{chapter} {duration(clock.wall)} wall, {duration(clock.cpu)} CPU")
        print(f"all chapters: {total.text()}; {'; '.join(parts)}")
        args.out, args.results = None, str(out)
        _scoreboard(args)
        return 0
    commands = {"timings": _timings, "scoreboard": _scoreboard, "table-5.2": _table_5_2, "check": _check,
                "chapter-4": _chapter_4, "relational": _relational, "chapter-5": _chapter_5, "chapter-6": _chapter_6}
    if args.table in commands:
        return commands[args.table](args)
    from itl.experiments.thesis import worked_example as we

    beliefs = we.build_beliefs()
    if args.table == "table-4.1":
        text = we.render_table_4_1(we.table_4_1(beliefs), args.format)
    else:
        text = we.render_table_4_2(we.table_4_2(beliefs), beliefs, args.format)
    sys.stdout.write(text)
    return 0


def _timings(args: argparse.Namespace) -> int:
    from itl.experiments.report.timings import timings, timings_markdown

    if not args.out:
        raise ItlError("timings needs --out DIR (a folder the chapter commands wrote)")
    table = timings(args.out)
    sys.stdout.write(table.to_csv(index=False) if args.format == "csv" else timings_markdown(table))
    return 0


def _check(args: argparse.Namespace) -> int:
    from itl.cli.reproduce_check import check

    return check(args)


def _table_5_2(args: argparse.Namespace) -> int:
    """Table 5.2 on the thesis's Fig. 5.3 scene (docs/results/README.md, Chapter 5)."""
    from itl.experiments.thesis import table_5_2

    if not args.out:
        raise ItlError("table-5.2 needs --out DIR")
    workers = getattr(args, "workers", 1)
    if workers < 1:
        raise ItlError(f"--workers must be at least 1, got {workers}")
    clock = _clock(args)
    rows = table_5_2.reproduce(args.out, table_5_2.config(runs=args.runs, seed=args.seed, scenes=args.scenes,
                                                         tasks=args.tasks), workers=workers)
    print(rows.groupby("agent", sort=False)[["reward", "questions", "correct"]].mean().to_string())
    print(f"{clock.text()}; wrote {args.out}/table_5_2.txt, table_5_2_results.csv, table_5_2_turns.csv, scene.json")
    return 0


def _scoreboard(args: argparse.Namespace) -> int:
    from itl.experiments.thesis.scoreboard import summary, write

    try:
        path, board = write(args.results, args.out)
    except ItlError as exc:  # bad input, as argparse's usage errors: one line, exit 2
        print(f"itl reproduce: error: {exc}", file=sys.stderr)
        return 2
    table = summary(board)
    print(table.to_string(index=False))
    print(f"matched {int(table['matched'].sum())}/{int(table['scored'].sum())}; wrote {path}")
    return 0


def _clock(args: argparse.Namespace) -> Clock:
    return Clock(driver_only=getattr(args, "executor", "local") == "ray")


def _planned_runs(chapter: object, readings: str | None) -> list:
    """A chapter module's (5 or 6) default plan, or the plan of the named readings."""
    by_name = {r.name: r for r in chapter.READINGS}  # type: ignore[attr-defined]
    if readings is None:
        return chapter.default_plan()  # type: ignore[attr-defined]
    return chapter.plan([by_name[n] for n in _names(readings, by_name)])  # type: ignore[attr-defined]


def _names(text: str | None, by_name: dict) -> list[str]:
    names = list(by_name) if text in (None, "all") else [n.strip() for n in text.split(",") if n.strip()]
    unknown = [n for n in names if n not in by_name]
    if unknown:
        raise ItlError(f"unknown reading {', '.join(unknown)}; the plan has {', '.join(by_name)}")
    return names


def _chapter_4(args: argparse.Namespace) -> int:
    from itl.experiments.protocols.resolution import ResolutionConfig
    from itl.experiments.run.shutdown import signals_interrupt
    from itl.experiments.thesis import chapter4 as c4

    by_name = {r.name: r for r in c4.READINGS}
    names, sweep_names = _names(args.readings, by_name), _names(args.sweep_readings, by_name)
    if not names:
        raise ItlError("--readings names no reading; the plan has " + ", ".join(by_name))
    base = ResolutionConfig(runs=args.runs, tasks=args.tasks, scenes=args.scenes, feature_noise=args.feature_noise,
                            seed=args.seed)
    runs = c4.plan([by_name[n] for n in names], () if args.no_sweeps else tuple(c4.SWEEP_VALUES),
                   [by_name[n] for n in sweep_names], args.sweep_holds, base)
    if args.plan:
        print(c4.plan_text(runs))
        return 0
    clock = _clock(args)
    with signals_interrupt(), executor_from_args(args) as executor:  # SIGTERM/SIGHUP stop the workers too
        folders = c4.execute(runs, base, args.out, executor=executor, progress=not args.no_progress)
    tables = c4.assemble(runs, args.out)
    print(tables["readings"].to_string(index=False))
    print(f"{len(folders)} result folders; {clock.text()}")
    print(f"wrote {args.out}/table_4_3.csv, table_4_4.csv, readings.csv, plan.json and the plots")
    return 0


def _chapter_5(args: argparse.Namespace) -> int:
    from itl.experiments.run.shutdown import signals_interrupt
    from itl.experiments.thesis import chapter5

    runs = _planned_runs(chapter5, args.readings)
    if args.plan:
        print(chapter5.plan_text(runs))
        return 0
    clock = _clock(args)
    cfg = chapter5.config(runs=args.runs, tasks=args.tasks, seed=args.seed, scenes=args.scenes,
                          train_tasks=args.train_tasks)
    with signals_interrupt(), executor_from_args(args) as executor:
        chapter5.execute(runs, cfg, args.out, executor=executor, progress=not args.no_progress)
    table = chapter5.assemble(runs, cfg, args.out)
    cols = ["reading", "theta", "comparison", "metric", "thesis_p", "p_value", "mean_difference", "finding_matched"]
    print(table[[c for c in cols if c in table.columns]].to_string(index=False))
    for run in runs:  # Table 5.2: the thesis's own task, from the first folder that ran it
        example = Path(args.out) / run.folder / "table_5_2_thesis.txt"
        if example.is_file():
            print(f"Table 5.2, {run.folder}:\n{example.read_text()}")
            break
    print(f"{len(runs)} result folders; {clock.text()}")
    print(f"wrote {args.out}/table_5_1.csv, plan.json and, in each <reading>/theta_<train|thesis>/, results.csv, "
          "stats.csv (Table 5.1), and for the folders run turns.csv, theta.csv, curves.png (Fig. 5.2), "
          "table_5_2.txt, traces.txt")
    return 0


def _chapter_6(args: argparse.Namespace) -> int:
    from itl.experiments.protocols.fruit import FruitConfig
    from itl.experiments.protocols.rearrangement import RearrangementConfig
    from itl.experiments.run.shutdown import signals_interrupt
    from itl.experiments.thesis import chapter6

    runs = _planned_runs(chapter6, args.readings)
    if args.plan:
        print(chapter6.plan_text(runs))
        return 0
    clock = _clock(args)
    rearrangement = RearrangementConfig(runs=args.runs, tasks=args.tasks, seed=args.seed, scenes=args.scenes,
                                        eig_samples=args.rearrangement_eig_samples)
    fruit = FruitConfig(seed=args.seed)
    with signals_interrupt(), executor_from_args(args) as executor:
        chapter6.execute(runs, rearrangement, fruit, args.out, executor=executor, progress=not args.no_progress)
    tables = chapter6.assemble(runs, args.out)
    cols = ["reading", "setting", "metric", "comparison", "thesis_p", "p_value", "mean_difference", "finding_matched"]
    if "table_6_2" in tables:
        t62 = tables["table_6_2"]
        print(t62[[c for c in cols if c in t62.columns]].to_string(index=False))
    if "table_6_2_by_tasks" in tables:
        t = tables["table_6_2_by_tasks"]
        print(t[[c for c in cols if c in t.columns]].to_string(index=False))
    if "table_6_4" in tables:
        t = tables["table_6_4"]
        print(t[[c for c in ("reading", "agent", "metric", "mean", "ci95", "thesis_mean", "thesis_ci95",
                             "finding_matched") if c in t.columns]].to_string(index=False))
    print(f"{len(runs)} result folders; {clock.text()}")
    print(f"wrote {args.out}/rearrangement/table_6_2.csv, table_6_2_by_tasks.csv, {args.out}/fruit/table_6_4.csv, "
          "plan.json and, per "
          "reading, rearrangement/<reading>/ (priors_<setting>/, table_6_3.txt, curves, differences) and "
          "fruit/<reading>/")
    return 0


def _relational(args: argparse.Namespace) -> int:
    from itl.experiments.protocols.resolution import ResolutionConfig
    from itl.experiments.run.shutdown import signals_interrupt
    from itl.experiments.thesis import relational

    clock = _clock(args)
    cfg = relational.config(ResolutionConfig(runs=args.runs, tasks=args.tasks, scenes=args.scenes, seed=args.seed))
    with signals_interrupt(), executor_from_args(args) as executor:
        table = relational.reproduce(args.out, cfg, executor=executor, workers=args.workers,
                                     progress=not args.no_progress)
    cols = ["setting", "comparison", "metric", "thesis_p", "p_value", "mean_difference", "finding_matched"]
    print(table[[c for c in cols if c in table.columns]].to_string(index=False))
    print(f"{clock.text()}; wrote {args.out}/results.csv, stats.csv, curves.png, traces.txt, "
          "table_relational.csv, and the runs beyond the thesis under beyond_thesis/")
    return 0
