"""``itl experiment resolution``: the reference-resolution protocol, its sweeps, and their outputs."""

from __future__ import annotations

import argparse

from itl.cli.config_options import add_setting, given, question_policy
from itl.cli.executor_options import add_executor_arguments, executor_from_args
from itl.errors import ItlError
from itl.experiments.protocols.base import PRIOR_SETTINGS, Choices
from itl.inputs import MAX_EXPERIMENT_OBJECTS, SIM_OBJECTS

ALL_PRIORS = ",".join(PRIOR_SETTINGS)  # --priors: one rearrangement experiment per setting


def _range(text: str) -> tuple[int, int]:
    try:
        lo, _, hi = text.partition("-")
        out = (int(lo), int(hi or lo))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a range like 6-8, got {text!r}") from None
    return out


def _prior(text: str) -> tuple[str, float]:
    symbol, sep, weight = text.partition("=")
    try:
        w = float(weight)
    except ValueError:
        w = float("nan")
    if not sep or not symbol.strip() or not 0.0 <= w <= 1.0:
        raise argparse.ArgumentTypeError(f"expected SYMBOL=WEIGHT with a weight in [0, 1], got {text!r}")
    return symbol.strip(), w


def _agents(text: str) -> tuple[str, ...]:
    return tuple(a.strip() for a in text.split(",") if a.strip())


def _pairs(text: str) -> list[tuple[str, str]]:
    out = []
    for item in (t.strip() for t in text.split(",") if t.strip()):
        a, sep, b = item.partition("-")
        if not sep or not a or not b:
            raise argparse.ArgumentTypeError(f"expected agent pairs like sem-base,sem-mix1, got {item!r}")
        out.append((a, b))
    return out


def _orderings() -> tuple[str, ...]:
    from itl.experiments.protocols.fruit import ORDERINGS

    return ORDERINGS


def register(sub: argparse._SubParsersAction) -> None:
    from itl.experiments.protocols import base as s

    p = sub.add_parser("experiment", help="run an experiment protocol and write CSV, plots and traces")
    p.add_argument("protocol", choices=["resolution", "dialogue", "rearrangement", "fruit"],
                   help="which experiment (the registered protocols)")
    p.add_argument("--runs", type=int, default=None,
                   help=f"runs (default {s.RUNS.default}; fruit: one per ordering, 24)")
    p.add_argument("--tasks", type=int, default=None)
    p.add_argument("--tasks-per-scene", type=int, default=None)
    p.add_argument("--objects", type=_range, default=None,
                   help=f"objects per scene, e.g. 6-8 (MuJoCo scenes: {SIM_OBJECTS[0]}-{SIM_OBJECTS[1]}; synthetic: "
                        f"at most {MAX_EXPERIMENT_OBJECTS})")
    p.add_argument("--quantifier-prob", type=float, default=None,
                   help="probability of a consequence-bearing quantifier (every / the n)")
    p.add_argument("--relational", type=float, default=None, metavar="P",
                   help="resolution: probability that an instruction's expression carries a prepositional phrase "
                        f"with its own quantifier ('the one red cube to the left of every dotted cylinder'; default "
                        f"{s.RELATIONAL.default:g})")
    p.add_argument("--agents", type=_agents, default=None,
                   help="default: sem,base (resolution); sem,base,mix1,mix2 (dialogue); sem,base,corr "
                        "(rearrangement, fruit)")
    weights = ", ".join(f"{k} {v:g}" for k, v in s.PRIOR_SETTINGS.items())
    p.add_argument("--priors", default=ALL_PRIORS, metavar="SETTING,...",
                   help=f"rearrangement: texture base weights, one experiment per setting ({weights}); "
                        "fruit: one setting")
    add_setting(p, "--question-policy", choices=s.QUESTION_POLICIES,
                type=question_policy(s.QUESTION_POLICY_ALIASES),
                help="rearrangement/fruit: π_sem and π_base ask 'Before that, show me r.' when the EIG policy's "
                     "Q = θ·[I, E[R]] says so (default; π_corr never asks), no agent asks, or a "
                     "fixed non-EIG policy asking r_direct and r_indirect under their own quantifiers once")
    add_setting(p, "--orderings", choices=Choices(_orderings),
                help="fruit: all 24 orders of the 4 environments (default) or the 6 starting with the first")
    add_setting(p, "--act-eig", choices=s.ACT_EIGS,
                help="rearrangement/fruit: I of the act, the mean of the two expressions' gains, each over its "
                     "own referents (the authors' code, default; a known basket gains 0) or one answer per "
                     "(direct, landmark) referent pair")
    add_setting(p, "--basket", choices=s.BASKETS,
                help="fruit: the basket known and fixed: certain from the start and never asked about (thesis "
                     "§6.2, default) or grounded by its detector scores like any object")
    p.add_argument("--confusion", type=float, default=None, metavar="KAPPA",
                   help="fruit: how far each apple's embedding and detector score are pulled towards the scene's "
                        "mean apple and replaced by seeded noise, in [0, 1] (default 0.95, calibrated so that π_corr "
                        "needs about 3 attempts per task, as on the thesis's robot; 0: perception as rendered)")
    p.add_argument("--max-attempts", type=int, default=None,
                   help="rearrangement/fruit: corrections per task")
    p.add_argument("--featurizer", default=None,
                   help="default / handcrafted (offline, 68-d), learned (the label-free encoder shipped with the "
                        "package, 384-d; another run's weights with --featurizer-dir) or dinov2 (needs --featurizer-dir)")
    p.add_argument("--featurizer-dir", metavar="DIR",
                   help="local folder of the featurizer's weights: a DINOv2 checkpoint, or a folder (or file) "
                        "written by `itl train encoder`; never downloaded")
    add_setting(p, "--scenes", choices=s.SCENE_SOURCES,
                help="MuJoCo scenes (default) or the synthetic stand-in used by fast tests")
    p.add_argument("--tau", type=float, default=None,
                   help="entropy threshold of the support sets in nats (default: itl.belief.DEFAULT_TAU, 0.65)")
    p.add_argument("--prior", type=_prior, action="append", default=[], metavar="SYMBOL=W",
                   help="base weight of a symbol (default 0.5), e.g. --prior dotted=0.7; repeatable")
    add_setting(p, "--support-fallback", choices=s.FALLBACK_RULES,
                help="empty support set: a seeded random entry among the extreme ties (thesis, default) "
                     "or the first in memory order")
    p.add_argument("--feature-noise", type=float, default=None, metavar="SIGMA",
                   help="seeded Gaussian noise added to each embedding before normalisation "
                        f"(default {s.FEATURE_NOISE.default:g})")
    add_setting(p, "--a-referent", choices=s.A_REFERENTS,
                help="what 'Show me a φ.' asks for: all satisfiers, correct iff they equal the true ones "
                     "(the thesis, default) or any one satisfier (see docs/method.md, Readings)")
    add_setting(p, "--task-theory", choices=s.TASK_THEORIES,
                help="Φ(t) of each instruction: stored by Update(b, Φ(t)) at the start of the task (the thesis, "
                     "default) or only conjoined to select the MAP referent")
    add_setting(p, "--new-symbol-label", choices=s.NEW_SYMBOL_LABELS,
                help="when a symbol enters the vocabulary, the objects already in the support memory are labelled "
                     "with its base weight (default) or 0.5 (the authors' code)")
    add_setting(p, "--move-quantifiers", choices=s.QUANTIFIER_MIXES,
                help="rearrangement: the instructions' quantifiers drawn as the authors' code draws them (a / "
                     "the n, the n with probability 0.5; default) or as for 'Show me r.' (every / the n with "
                     "--quantifier-prob, else a)")
    add_setting(p, "--f1", choices=s.F1_READINGS,
                help="dialogue/rearrangement/fruit: F1 of the prediction at the task's first decision, before "
                     "any question or attempt (default), of the last pointing or plan, or the mean over its "
                     "decisions; resolution: one decision per task, first = final")
    p.add_argument("--seed", type=int, default=None)
    p.add_argument("--sweep", metavar="NAME|FIELD=V1,V2,...",
                   help="sensitivity analysis over one setting: tasks-per-scene, objects, quantifier-prob, "
                        "or any config field with its values, e.g. tau=0.5,0.65,0.8")
    p.add_argument("--compare", type=_pairs, metavar="A-B,...",
                   help="agent pairs to test (default: every pair of --agents), e.g. sem-base,sem-mix1")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--out", required=True, help="output folder (a rerun with the same folder resumes)")
    p.add_argument("--theta", default=None, metavar="train|thesis|FILE",
                   help="θ of each agent — dialogue: learned by SARSA in each run's train phase (default), the "
                        "thesis's θ_sem/θ_base, or a JSON file (agent -> [θ1, θ2], e.g. itl train's theta.json); "
                        "rearrangement/fruit (--question-policy eig): thesis (default) or FILE")
    p.add_argument("--train-tasks", type=int, default=None,
                   help="dialogue: SARSA training tasks per agent and run")
    from itl.cli.dialogue_options import add_dialogue_arguments

    add_dialogue_arguments(p)
    add_executor_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from itl.experiments.run.shutdown import signals_interrupt

    if not args.out.strip():
        raise ItlError("--out is empty: name an output folder")
    with signals_interrupt():  # SIGTERM/SIGHUP stop the workers too, as Ctrl-C does
        return _run(args)


def theta_source(text: str) -> tuple[str, dict]:
    """--theta: a named source (train, thesis) or a JSON file of θ per agent."""
    from itl.cli.dialogue_options import read_theta_file

    return (text, {}) if text in ("train", "thesis") else ("file", read_theta_file(text))


def _dialogue(args: argparse.Namespace) -> int:
    from itl.cli.dialogue_options import dialogue_fields
    from itl.experiments.protocols.dialogue import DialogueConfig, reading_text
    from itl.experiments.run.runner import run_experiment

    if args.sweep:
        raise ItlError("--sweep is not available for the dialogue protocol")
    theta, values = theta_source(args.theta or "train")
    config = DialogueConfig(**_scene_fields(args), priors=dict(args.prior), theta=theta, theta_values=values,
                            **given(support_fallback=args.support_fallback, feature_noise=args.feature_noise,
                                    a_referent=args.a_referent, train_tasks=args.train_tasks, f1=args.f1,
                                    new_symbol_label=args.new_symbol_label),
                            **dialogue_fields(args))
    with executor_from_args(args) as executor:
        results = run_experiment(config, args.out, workers=args.workers, progress=not args.no_progress,
                                 pairs=args.compare, executor=executor)
    import pandas as pd

    last = results[results["task"] == results["task"].max()]
    print(last.groupby("agent")[["cum_reward", "mean_f1"]].agg(["mean", "std"]).to_string())
    theta_table = pd.read_csv(f"{args.out}/theta.csv")
    print(theta_table.groupby("agent")[["theta_info", "theta_reward"]].agg(["mean", "std"]).to_string())
    print(f"{config.runs} runs × {config.tasks} tasks; reading: {reading_text(config)}")
    print(f"wrote {args.out}/results.csv, turns.csv, stats.csv (Table 5.1), curves.png, traces.txt, table_5_2.txt")
    return 0


def _scene_fields(args: argparse.Namespace) -> dict:
    """The fields of the scene-based protocols (resolution, dialogue) their options set."""
    return given(runs=args.runs, tasks=args.tasks, tasks_per_scene=args.tasks_per_scene, objects=args.objects,
                 quantifier_prob=args.quantifier_prob, agents=args.agents or None, featurizer=args.featurizer,
                 featurizer_dir=args.featurizer_dir, scenes=args.scenes, tau=args.tau, seed=args.seed)


# options that only some protocols have: (option, those protocols, why the others have none)
OPTION_PROTOCOLS: tuple[tuple[str, tuple[str, ...], str], ...] = (
    ("--relational", ("resolution",), ""),
    ("--move-quantifiers", ("rearrangement",), ""),
    ("--entropy-scope", ("dialogue", "rearrangement", "fruit"), " (the resolution protocol asks no questions)"),
    ("--f1", ("dialogue", "rearrangement", "fruit"), " (the resolution protocol decides once per task: first = final)"),
    ("--act-eig", ("rearrangement", "fruit"), ""),
    ("--basket", ("fruit",), ""),
    ("--confusion", ("fruit",), ""),
)


def _run(args: argparse.Namespace) -> int:
    for option, protocols, why in OPTION_PROTOCOLS:
        value = getattr(args, option.lstrip("-").replace("-", "_"))
        used = value is not None and (value != 0 or option != "--relational")  # --relational 0: no PPs, anywhere
        if used and args.protocol not in protocols:
            raise ItlError(f"{option} is an option of the {' and '.join(protocols)} protocol"
                           f"{'s' if len(protocols) > 1 else ''}, not of {args.protocol}{why}")
    if args.protocol in ("rearrangement", "fruit"):
        return _run_chapter6(args)
    if args.protocol == "dialogue":
        return _dialogue(args)
    from itl.experiments.protocols.resolution import ResolutionConfig, reading_text
    from itl.experiments.run.runner import run_experiment
    from itl.experiments.run.sweeps import run_sweep

    config = ResolutionConfig(**_scene_fields(args), priors=dict(args.prior),
                              **given(a_referent=args.a_referent, task_theory=args.task_theory,
                                      support_fallback=args.support_fallback, feature_noise=args.feature_noise,
                                      relational=args.relational, new_symbol_label=args.new_symbol_label))
    with executor_from_args(args) as executor:
        if args.sweep:
            table = run_sweep(config, args.sweep, args.out, workers=args.workers, progress=not args.no_progress,
                              pairs=args.compare, executor=executor)
            print(table.to_string(index=False))
            print(f"wrote {args.out}/sweep.csv and {args.out}/differences.png")
            return 0
        results = run_experiment(config, args.out, workers=args.workers, progress=not args.no_progress,
                                 pairs=args.compare, executor=executor)
    last = results[results["task"] == results["task"].max()]
    summary = last.groupby("agent")[["cum_reward", "mean_f1"]].agg(["mean", "std"])
    print(summary.to_string())
    print(f"{config.runs} runs × {config.tasks} tasks; reading: {reading_text(config)}")
    print(f"wrote {args.out}/results.csv, stats.csv, curves.png, traces.txt")
    return 0


QUESTION_POLICY_TEXT = {"eig": "π_sem and π_base decide by the EIG policy; π_corr never asks",
                        "never": "no agent asks", "fixed": "a fixed non-EIG question policy"}


def decision_fields(args: argparse.Namespace, protocol: str) -> dict:
    """The EIG question policy's config fields for rearrangement / fruit: θ (thesis unless a file is
    given; SARSA training belongs to the dialogue protocol), the dialogue switches, the costs (the
    protocol's own defaults unless --c-point / --c-ref are given)."""
    if args.theta == "train":
        raise ItlError(f"--theta train: the {protocol} protocol learns no θ; use thesis (default) or the "
                       "theta.json of `itl train dialogue`")
    theta, values = theta_source(args.theta or "thesis")
    return {"theta": theta, "theta_values": values,
            **given(entropy=args.entropy, entropy_scope=args.entropy_scope, act_value=args.act_value,
                    act_eig=args.act_eig, eig_samples=args.eig_samples, c_point=args.c_point, c_ref=args.c_ref)}


def _run_chapter6(args: argparse.Namespace) -> int:
    from itl.experiments.protocols.fruit import FruitConfig
    from itl.experiments.protocols.rearrangement import RearrangementConfig
    from itl.experiments.thesis.chapter6 import run_fruit, run_rearrangement

    settings = [s.strip() for s in args.priors.split(",") if s.strip()]
    bad = [s for s in settings if s not in PRIOR_SETTINGS]
    if bad or not settings:
        raise ItlError(f"--priors: {', '.join(bad) or 'nothing'} is not among {', '.join(PRIOR_SETTINGS)}")
    common = {**given(agents=args.agents or None, featurizer=args.featurizer, tau=args.tau, seed=args.seed,
                      questions=args.question_policy, task_theory=args.task_theory,
                      support_fallback=args.support_fallback, max_attempts=args.max_attempts, f1=args.f1,
                      new_symbol_label=args.new_symbol_label),
              **decision_fields(args, args.protocol)}
    with executor_from_args(args) as executor:
        if args.protocol == "fruit":
            if len(settings) > 1 and args.priors != ALL_PRIORS:
                raise ItlError("--priors: the fruit experiment takes one setting")
            from itl.experiments.protocols.fruit import orderings

            config = FruitConfig(**given(runs=len(orderings(args.orderings or "all")) if args.runs is None else args.runs,
                                         orderings=args.orderings, basket=args.basket, confusion=args.confusion),
                                 priors=settings[0] if len(settings) == 1 else "default", **common)
            table = run_fruit(config, args.out, workers=args.workers, progress=not args.no_progress, executor=executor)
            print(table.to_string(index=False))
            print(f"wrote {args.out}/results.csv, turns.csv, stats.csv, curves.png, traces.txt, table_6_4.csv")
            return 0
        config = RearrangementConfig(**given(runs=args.runs, tasks=args.tasks, objects=args.objects,
                                             quantifier_prob=args.quantifier_prob, featurizer_dir=args.featurizer_dir,
                                             scenes=args.scenes, move_quantifiers=args.move_quantifiers),
                                     **common)
        table = run_rearrangement(config, settings, args.out, workers=args.workers, progress=not args.no_progress,
                                  executor=executor)
    cols = ["setting", "metric", "comparison", "thesis_p", "p_value", "mean_difference", "finding_matched"]
    print(table[cols].to_string(index=False))
    print(f"question-policy={config.questions}: " + QUESTION_POLICY_TEXT[config.questions])
    print(f"wrote {args.out}/table_6_2.csv, table_6_3.txt, results.csv, turns.csv, stats.csv, curves_*.png, "
          "differences_*.png, traces.txt")
    return 0
