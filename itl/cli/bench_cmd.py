"""``itl bench engine|infer|memory|map|scene``: inference vs ProbLog (in- and whole-process), memory, MAP with
the tie rule, simulation speed."""

from __future__ import annotations

import argparse
import json


def _seeds(spec: str) -> list[int]:
    """Seeds from "0-7", "0,3,5" or a mix ("0-2,7")."""
    out: list[int] = []
    for part in (p.strip() for p in spec.split(",") if p.strip()):
        lo, _, hi = part.partition("-")
        out.extend(range(int(lo), int(hi) + 1) if hi else [int(lo)])
    return out


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="benchmark the inference engine against ProbLog")
    p.add_argument(
        "what",
        choices=["engine", "infer", "memory", "map", "scene", "separability", "decision", "update"],
        help="engine: itl vs ProbLog's SDD paths (auto-gc and default); infer: `problog FILE` vs `itl infer FILE` "
        "as whole processes (--peers problog,aspmc: aspmc too, whole and in process); memory: RSS over many hypothetical updates; map: Belief.map_assignment (MAP with the tie "
        "rule) at --objects (first value) x --predicates; scene: simulation + featurizer time per "
        "scene and an executed pick-and-place; separability: nearest-prototype accuracy of the featurizer on "
        "rendered blocks, at each --feature-noise; decision: one dialogue decision (exact EIG over every candidate "
        "action) at --objects (default here 6,8,10) x 13 symbols, with a sample of answer probabilities by ProbLog; "
        "update: one whole belief Update (prototypes included) at --objects (default here 4,8,12,16) x 13 symbols "
        "on chapter-4 beliefs (with known words and with new ones) and on the engine's relational and synthetic "
        "workloads, beside ProbLog on the updated program",
    )
    p.add_argument("--format", choices=["text", "json"], default="text")
    p.add_argument("--objects", default="4,6,8,10,16", help="engine: comma-separated object counts")
    p.add_argument("--workload", default="exactly", metavar="WORKLOADS",
                   help="engine: comma-separated workloads, each row run once per workload: exactly (the default: "
                        "Δ of 'exactly c' constraints, drawn anew for each object count), nested (the same "
                        "constraints at every object count from 6 on, over more objects: a sweep over the object "
                        "count) or relational (analyses of relational instructions, 'the one red cube to the left "
                        "of every dotted cylinder': nested quantifiers; objects default 8,16,32, 13 symbols)")
    p.add_argument("--constraints", type=int, default=4, help="counting constraints in Δ (incl. the new utterance)")
    p.add_argument("--predicates", type=int, default=13)
    p.add_argument("--cap", type=float, default=60.0, help="seconds allowed to each ProbLog run")
    p.add_argument("--mem-cap", type=float, default=6.0, help="address-space limit (GiB) of each subprocess; 0: none")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--seeds", default=None,
                   help="infer: seeds of the 8x6x3 files, e.g. 0-7 or 0,3,5 (default 0-7; with aspmc in --peers: "
                        "none, the files of the seeds given are added to the peers' workload)")
    p.add_argument("--facts", default="10000,40000", metavar="COUNTS",
                   help="infer: comma-separated sizes of the large fact files (N probabilistic facts, three queries: "
                        "loading time, which is linear in N), e.g. 10000,40000,400000; 0: none")
    p.add_argument("--peers", default="problog", metavar="ENGINES",
                   help="infer: comma-separated engines beside `itl infer`: problog (the default, `problog FILE`) "
                        "and aspmc (an answer-set counter, the `peers` extra); with aspmc every file of the peers' "
                        "workload (chapter-4 beliefs at 4, 8, 12, 16 objects x 13 symbols and classic ProbLog "
                        "programs) is answered by each engine, timed as a whole process and in process; an engine "
                        "not installed shows `absent`")
    p.add_argument("--vtree-order", default="fitted", metavar="ORDERS",
                   help="engine: comma-separated predicate orders within an object for the circuit's variables, "
                        "each row run once per order: fitted (the default, a belief's: the components of the base "
                        "Δ, refitted inside the timed update when an utterance joins two), alphabetical "
                        "(object-major, each object's predicates alphabetical), first-use (order of first use in "
                        "the workload's counting constraints, then its other formulas) or components (predicates "
                        "no formula relates get separate stretches of the order, so independent constraints add "
                        "their circuit sizes instead of multiplying them); first-use and components are fitted "
                        "to the base Δ and each utterance, and each utterance measured")
    p.add_argument("--no-problog", action="store_true", help="engine: skip the ProbLog baseline")
    p.add_argument("--updates", type=int, default=10_000, help="memory: number of hypothetical updates")
    p.add_argument("--repeats", type=int, default=5,
                   help="decision: timed decisions per object count, each on a fresh copy of the belief (the "
                        "median and min are over them; the first is cold)")
    p.add_argument("--feature-noise", default="0", metavar="SIGMAS",
                   help="separability: comma-separated noise levels, e.g. 0,0.02,0.05")
    p.add_argument("--scene-seeds", default="100-139", help="separability: scenes to render (8 blocks each)")
    p.add_argument("--draws", type=int, default=20, help="separability: draws of the 5 examples per class")
    p.add_argument("--out", metavar="CSV", help="separability: also write the tidy table to this CSV file")
    p.add_argument("--featurizer", default="handcrafted", metavar="NAMES",
                   help="separability, scene: comma-separated featurizers side by side (separability: on the same "
                        "objects), out of handcrafted and learned (the encoder shipped with the package), e.g. "
                        "handcrafted,learned")
    p.add_argument("--fruit-seeds", default="100-179",
                   help="separability: fruit scenes whose apples are classified by variety ('none': blocks only)")
    p.add_argument("--picture", metavar="PNG",
                   help="separability: also draw each featurizer's embedding (2-D PCA, coloured by concept) here")
    p.set_defaults(func=run)


def _counts(text: str) -> list[int]:
    """``--objects`` as positive whole numbers (comma-separated), each within the experiments' limit of
    objects per scene (a larger scene is refused before any work, not found out of memory)."""
    from itl.errors import ItlError
    from itl.inputs import MAX_EXPERIMENT_OBJECTS

    try:
        values = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        values = []
    if not values or min(values) < 1:
        raise ItlError(f"--objects: expected comma-separated positive whole numbers, got {text!r}")
    if max(values) > MAX_EXPERIMENT_OBJECTS:
        raise ItlError(f"--objects {max(values)} is above the limit of {MAX_EXPERIMENT_OBJECTS} objects per scene")
    return values


def _names(text: str, option: str, known: tuple[str, ...], error: type[Exception] | None = None) -> list[str]:
    """A comma-separated option as a list of known names (each once); else one line naming the option."""
    from itl.errors import ItlError

    names = [v.strip() for v in text.split(",") if v.strip()]
    if not names or any(v not in known for v in names) or len(set(names)) < len(names):
        raise (error or ItlError)(f"{option}: expected comma-separated names out of {', '.join(known)} (each once), "
                                  f"got {text!r}")
    return names


def _orders(text: str) -> list[str]:
    """``--vtree-order`` as a list of known order names."""
    from itl.errors import UnknownVtreeOrder
    from itl.reasoning.vtree import VTREE_ORDERS

    return _names(text, "--vtree-order", VTREE_ORDERS, UnknownVtreeOrder)


def _scene(args: argparse.Namespace) -> int:
    from itl.benchmarking.scene import bench_pick_place, bench_scenes

    featurizers = _names(args.featurizer, "--featurizer", ("handcrafted", "learned"))
    res = {"scenes": [bench_scenes(seed=args.seed, featurizer=f) for f in featurizers], "pick_place": bench_pick_place()}
    if args.format == "json":
        print(json.dumps(res, indent=2))
        return 0
    for s in res["scenes"]:
        print(f"blocks scene ({s['objects']} objects): sample + build + top-down render + crop + featurize "
              f"({s['featurizer']}, d = {s['dim']}) over {s['scenes']} scenes: median {s['median_s']:.3f} s, "
              f"90th percentile {s['p90_s']:.3f} s, max {s['max_s']:.3f} s (first scene, with GL set-up: "
              f"{s['first_scene_s']:.2f} s)")
    for m in res["pick_place"]["moves"]:
        print(f"executed pick-and-place {m['move']}: {m['seconds']:.2f} s, final error {m['error_mm']:.1f} mm")
    return 0


def _separability(args: argparse.Namespace) -> int:
    from itl.errors import ItlError
    from itl.experiments.thesis import separability as sep

    try:
        sigmas = [float(v) for v in args.feature_noise.split(",") if v.strip()]
        seeds = _seeds(args.scene_seeds)
    except ValueError:
        raise ItlError(f"--feature-noise/--scene-seeds: expected numbers, got {args.feature_noise!r} / "
                       f"{args.scene_seeds!r}") from None
    try:
        fruit_seeds = [] if args.fruit_seeds.strip().lower() == "none" else _seeds(args.fruit_seeds)
    except ValueError:
        raise ItlError(f"--fruit-seeds: expected seeds such as 100-179, or none; got {args.fruit_seeds!r}") from None
    from pathlib import Path

    for option, target in (("--out", args.out), ("--picture", args.picture)):
        if target and not Path(target).parent.is_dir():  # refused before minutes of rendering
            raise ItlError(f"{option}: no folder {Path(target).parent} to write {Path(target).name} into")
    if not sigmas or any(not s >= 0 for s in sigmas) or args.draws < 1 or not seeds:
        raise ItlError("--feature-noise needs non-negative values, --draws a positive count, --scene-seeds seeds")
    featurizers = _names(args.featurizer, "--featurizer", ("handcrafted", "learned"))
    from itl.grounding.featurizers import get_featurizer

    for name in featurizers:
        get_featurizer(name)  # a missing or bad weights file fails before any rendering
    rendered = sep.render_patches(seeds, fruit_seeds)
    table = sep.side_by_side(featurizers, rendered, sigmas, draws=args.draws)
    if args.picture:
        from itl.experiments.thesis.embedding_picture import embedding_picture

        embedding_picture(featurizers, rendered, args.picture)
    if args.out:
        from itl.experiments.report.io import atomic_write_csv

        atomic_write_csv(args.out, table)
    if args.format == "json":
        print(table.to_json(orient="records", indent=1))
    else:
        print(sep.format_table(table))
        fruit = f"; {len(fruit_seeds)} fruit scenes, seeds {args.fruit_seeds}" if fruit_seeds else ""
        print(f"({len(seeds)} scenes x {sep.N_OBJECTS} blocks, seeds {args.scene_seeds}{fruit}; {args.draws} draws)")
    return 0


def _update(args: argparse.Namespace) -> int:
    from itl_sims.blocks import LARGEST_SCENE, MIN_OBJECTS

    from itl.benchmarking.update import SIZES, WORKLOADS, bench_update, format_rows
    from itl.errors import ItlError

    sizes = list(SIZES) if args.objects == "4,6,8,10,16" else _counts(args.objects)
    if not all(MIN_OBJECTS <= n <= LARGEST_SCENE for n in sizes):
        raise ItlError(f"--objects: update measures scenes of {MIN_OBJECTS} to {LARGEST_SCENE} objects (the chapter-4 "
                       f"beliefs are MuJoCo blocks scenes), got {args.objects}")
    rows = []
    if args.format == "text":
        print(format_rows([]), flush=True)
    for workload in WORKLOADS:
        for n in sizes:
            rows.append(bench_update(workload, n, seed=args.seed, problog=not args.no_problog, cap=args.cap))
            if args.format == "text":
                print(format_rows(rows[-1:]).splitlines()[1], flush=True)
    if args.format == "json":
        print(json.dumps(rows, indent=2))
    else:
        print("(wall time of one whole Update, median over the consistent utterances x 5; first: each utterance's "
              "first Update, and in brackets the engine's part of it timed alone; ratio = ProbLog s / update + marginals; "
              "docs/commands.md, Benchmarks)")
    return 0


def _decision(args: argparse.Namespace) -> int:
    from itl.benchmarking.decision import bench_decision
    from itl.errors import ItlError

    sizes = [6, 8, 10] if args.objects == "4,6,8,10,16" else _counts(args.objects)
    if args.repeats < 1:
        raise ItlError(f"--repeats must be at least 1, got {args.repeats}")
    rows = [bench_decision(n, repeats=args.repeats, seed=args.seed, problog=not args.no_problog, cap=args.cap)
            for n in sizes]
    if args.format == "json":
        print(json.dumps(rows, indent=2))
        return 0
    print("objects  symbols  candidates  answers  hyp.updates  median s  min s  median CPU s  "
          "ProbLog check (answers: ProbLog s / itl s = ratio, max |diff|)")
    for r in rows:
        check = (f"{r['answers_checked']}: {r['problog_s']:.2f} / {r['itl_con_s']:.4f} = {r['ratio']:.0f}x, "
                 f"{r['max_abs_diff']:.1e}" if r.get("problog_status") == "ok" else r.get("problog_status", "-"))
        print(f"{r['objects']:>7}  {r['symbols']:>7}  {r['candidates']:>10}  {r['answers']:>7}  "
              f"{r['hypothetical_updates']:>11}  {r['median_s']:>8.3f}  {r['min_s']:>5.3f}  "
              f"{r['median_cpu_s']:>12.3f}  {check}")
    return 0


def _peers(text: str) -> list[str]:
    """``--peers`` as known engine names (comma-separated, each once)."""
    from itl.benchmarking.peers import PEERS
    from itl.errors import ItlError

    names = [v.strip() for v in text.split(",") if v.strip()]
    bad = [v for v in names if v not in PEERS]
    if not names or bad or len(set(names)) < len(names):
        raise ItlError(f"--peers: expected comma-separated names out of {', '.join(PEERS)} (each once), got {text!r}")
    return names


def _fact_counts(text: str) -> list[int]:
    """``--facts 10000,40000`` as counts (``0``: none); ItlError naming a bad one."""
    from itl.errors import ItlError

    counts = []
    for part in text.split(","):
        try:
            n = int(part.replace("_", ""))
        except ValueError:
            raise ItlError(f"--facts takes comma-separated fact counts, not {part!r}") from None
        if n < 0:
            raise ItlError(f"--facts: a count is at least 0, not {n}")
        if n:
            counts.append(n)
    return counts


def _infer_peers(args: argparse.Namespace, peers: list[str], mem: float | None) -> int:
    """``bench infer --peers ...`` with aspmc: every file of the peers' workload answered by each engine."""
    from itl.benchmarking import infer, peer_bench, tables

    text = args.format == "text"
    extra = None
    if args.seeds:
        seeds = _seeds(args.seeds)

        def extra(directory):
            return infer.infer_files(seeds, directory)

    if text:
        print("files: chapter-4 beliefs (resolution protocol, agent pi_sem, MuJoCo blocks scenes, seed 0) at 4, 8, "
              "12, 16 objects x 13 symbols; classic ProbLog programs" + (f"; 8x6x3 seeds {args.seeds}" if extra else ""),
              flush=True)
    header = [True]

    def progress(row) -> None:
        print(peer_bench.format_peer_table([row], peers, args.cap, header=header[0], file_width=16 if extra else 10),
              flush=True)
        header[0] = False

    rows = peer_bench.bench_peers(peers, args.cap, mem, progress=progress if text else None, extra_files=extra)
    summary = peer_bench.peer_summary(rows, peers)
    if text:
        print(peer_bench.format_peer_summary(summary))
        print(peer_bench.FOOTNOTE.format(repeats=peer_bench.REPEATS))
    else:
        print(json.dumps({"rows": json.loads(tables.to_json(rows)), "summary": summary}, indent=2))
    return 0


def _check_limits(args: argparse.Namespace) -> None:
    """--cap and --mem-cap as limits a subprocess can be given (one line before any work)."""
    import math

    from itl.errors import ItlError

    if not (math.isfinite(args.cap) and args.cap > 0):
        raise ItlError(f"--cap: expected a positive number of seconds, got {args.cap!r}")
    if not (math.isfinite(args.mem_cap) and args.mem_cap >= 0):
        raise ItlError(f"--mem-cap: expected a non-negative number of GiB (0: none), got {args.mem_cap!r}")


def run(args: argparse.Namespace) -> int:
    _check_limits(args)
    if args.what == "decision":
        return _decision(args)
    if args.what == "update":
        return _update(args)
    if args.what == "scene":
        return _scene(args)
    if args.what == "separability":
        return _separability(args)
    from itl.benchmarking import engine as bench
    from itl.benchmarking import infer, tables

    mem = args.mem_cap or None
    if args.what == "memory":
        res = bench.bench_memory(
            args.updates, _counts(args.objects)[0] if "," not in args.objects else 8, args.seed
        )
        if args.format == "json":
            print(json.dumps(res, indent=2))
        else:
            for k, v in res.items():
                print(f"{k}: {v:.3f}" if isinstance(v, float) else f"{k}: {v}")
        return 0
    if args.what == "map":
        n = _counts(args.objects)[0] if "," not in args.objects else 8
        res = bench.bench_map(n, args.predicates, args.constraints, args.seed)
        if args.format == "json":
            print(json.dumps(res, indent=2))
        else:
            print(f"MAP (tie rule) at {res['objects']} objects x {res['symbols']} symbols, {res['constraints']} "
                  f"constraints (circuit size {res['circuit_size']}):")
            for kind in ("grounded", "base"):
                print(f"  {kind} weights: median {res[kind + '_median_ms']:.1f} ms, min {res[kind + '_min_ms']:.1f} ms")
        return 0
    text = args.format == "text"
    peers = _peers(args.peers) if args.what == "infer" else []
    if args.what == "infer" and peers != ["problog"]:
        return _infer_peers(args, peers, mem)
    if args.what == "infer":
        if text:
            print(infer.format_infer_table([], args.cap), flush=True)
        rows = infer.bench_infer(
            _seeds(args.seeds or "0-7"),
            args.cap,
            mem,
            facts=_fact_counts(args.facts),
            progress=(lambda r: print(infer.format_infer_table([r], args.cap, header=False), flush=True))
            if text
            else None,
        )
        summary = infer.infer_summary(rows)
        if text:
            print(infer.format_infer_summary(summary))
            print("(wall time of each whole process; MB = peak RSS of the child, from os.wait4)")
        else:
            print(json.dumps({"rows": json.loads(tables.to_json(rows)), "summary": summary}, indent=2))
        return 0
    rows = []
    kinds = _names(args.workload, "--workload", bench.WORKLOADS)
    orders = _orders(args.vtree_order)
    if "nested" in kinds and min(_counts(args.objects)) < 4:
        from itl.errors import ItlError

        raise ItlError("--objects: the nested workload needs at least 4 objects (its literals fall on o1..o4)")
    for k, workload in enumerate(kinds):
        sizes = [8, 16, 32] if workload == "relational" and args.objects == "4,6,8,10,16" else _counts(args.objects)
        if text and workload == "relational":
            print("relational workload: Δ = analyses Φ(t) ∧ ξ_sem of 'Show me Q X <rel> Q' Y.' (13 symbols)")
        for i, n in enumerate(sizes):
            for j, order in enumerate(orders):
                rows.append(
                    bench.bench_one(
                        n, args.constraints, args.predicates, args.cap, args.seed, problog=not args.no_problog,
                        mem_gib=mem, workload=workload, vtree_order=order,
                    )
                )
                if text:
                    print(bench.format_table(rows[-1:], args.cap, header=k == i == j == 0, show_order=len(orders) > 1,
                                             show_workload=len(kinds) > 1), flush=True)
    if text:
        print(
            "(PL gc: get_evaluatable('sdd') with sdd_auto_gc=True; PL dflt: get_evaluatable(), the problog command's "
            "path;\n ProbLog s = create_from + evaluate; speedup = faster ProbLog / itl compile + first update; "
            "'>': a lower bound)"
        )
    else:
        print(tables.to_json(rows))
    return 0
