"""``itl reproduce table-4.1|table-4.2 [--format text|csv]``: the thesis's worked-example tables;
``itl reproduce chapter-4 --out DIR``: the chapter's experiments under every reading, beside Tables 4.3/4.4."""

from __future__ import annotations

import argparse
import sys

from itl.cli.executor_options import add_executor_arguments, executor_from_args
from itl.errors import ItlError

TABLES = ("table-4.1", "table-4.2", "chapter-4")


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("reproduce", help="reproduce a table of the thesis (worked example, chapter 4)",
                              description="Print a table of the thesis's worked example computed by itl, or run "
                              "chapter 4's experiments and write them beside the thesis's Tables 4.3 and 4.4.")
    p.add_argument("table", choices=TABLES, help="table-4.1: CON/MAP under base weights; "
                   "table-4.2: support, prototypes, grounded posteriors and MAP; "
                   "chapter-4: the protocol under each reading and the three sweeps (needs --out)")
    p.add_argument("--format", choices=("text", "csv"), default="text", help="text for people (default) or CSV")
    g = p.add_argument_group("chapter-4")
    g.add_argument("--out", metavar="DIR", help="output folder (a rerun resumes finished runs)")
    g.add_argument("--readings", default="all",
                   help="comma-separated reading names of the plan (see --plan), or 'all'")
    g.add_argument("--sweep-readings", default="thesis,previous,thesis+feature-noise=0.1",
                   help="comma-separated readings the three sweeps run under, or 'all' "
                   "(default: thesis,previous,thesis+feature-noise=0.1)")
    g.add_argument("--sweep-holds", choices=("tasks", "scenes"), default="tasks",
                   help="tasks-per-scene sweep: hold N = --tasks fixed (default) or the number of scenes")
    g.add_argument("--no-sweeps", action="store_true", help="only the default protocol under each reading")
    g.add_argument("--plan", action="store_true", help="print the plan of runs and exit")
    g.add_argument("--runs", type=int, default=5)
    g.add_argument("--tasks", type=int, default=60)
    g.add_argument("--scenes", choices=("sim", "synthetic"), default="sim")
    g.add_argument("--feature-noise", type=float, default=0.0, metavar="SIGMA")
    g.add_argument("--seed", type=int, default=0)
    g.add_argument("--no-progress", action="store_true")
    add_executor_arguments(p)  # --workers, --executor local|ray, --ray-address
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.table == "chapter-4":
        return _chapter_4(args)
    from itl.experiments import worked_example as we

    beliefs = we.build_beliefs()
    if args.table == "table-4.1":
        text = we.render_table_4_1(we.table_4_1(beliefs), args.format)
    else:
        text = we.render_table_4_2(we.table_4_2(beliefs), beliefs, args.format)
    sys.stdout.write(text)
    return 0


def _names(text: str, by_name: dict) -> list[str]:
    names = list(by_name) if text == "all" else [n.strip() for n in text.split(",") if n.strip()]
    unknown = [n for n in names if n not in by_name]
    if unknown:
        raise ItlError(f"unknown reading {', '.join(unknown)}; the plan has {', '.join(by_name)}")
    return names


def _chapter_4(args: argparse.Namespace) -> int:
    import time

    from itl.experiments import chapter4 as c4
    from itl.experiments.resolution import ResolutionConfig
    from itl.experiments.shutdown import signals_interrupt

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
    if not args.out:
        raise ItlError("chapter-4 needs --out DIR")
    started = time.perf_counter()
    with signals_interrupt(), executor_from_args(args) as executor:  # SIGTERM/SIGHUP stop the workers too
        folders = c4.execute(runs, base, args.out, executor=executor, progress=not args.no_progress)
    tables = c4.assemble(runs, args.out)
    print(tables["readings"].to_string(index=False))
    print(f"{len(folders)} result folders; {time.perf_counter() - started:.0f} s")
    print(f"wrote {args.out}/table_4_3.csv, table_4_4.csv, readings.csv, plan.json and the plots")
    return 0
