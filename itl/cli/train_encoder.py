"""``itl train encoder``: the label-free vision encoder, by SimCLR on patches the simulator renders.

Writes to ``--out``: ``weights.pt`` (loadable as ``get_featurizer("learned", weights=...)`` or
``--featurizer learned --featurizer-dir DIR``), ``history.csv`` (loss per step; separability on the held-out
scenes every ``--eval-every`` steps), ``curve.png`` and ``MODEL_CARD.md``."""

from __future__ import annotations

import argparse

from itl.errors import ItlError


def register(what: argparse._SubParsersAction) -> None:
    from itl.grounding.encoder.settings import TrainingSettings

    d = TrainingSettings()
    p = what.add_parser("encoder", help="train the vision encoder without labels (SimCLR on rendered patches)")
    p.add_argument("--out", required=True, help="output folder: weights.pt, history.csv, curve.png, MODEL_CARD.md")
    p.add_argument("--steps", type=int, default=d.steps, help=f"optimiser steps (default {d.steps})")
    p.add_argument("--batch", type=int, default=d.batch, help=f"images per step, two views each (default {d.batch})")
    p.add_argument("--blocks-scenes", type=int, default=BLOCKS_SCENES, help=f"blocks scenes rendered (default {BLOCKS_SCENES})")
    p.add_argument("--fruit-scenes", type=int, default=FRUIT_SCENES, help=f"fruit scenes rendered (default {FRUIT_SCENES})")
    p.add_argument("--seed", type=int, default=d.seed)
    p.add_argument("--threads", type=int, default=2, help="torch threads (the result depends on it; default 2)")
    p.add_argument("--eval-every", type=int, default=EVAL_EVERY,
                   help=f"steps between separability checks on the held-out scenes, 0: only at the end (default {EVAL_EVERY})")
    p.add_argument("--no-progress", action="store_true")
    p.set_defaults(func=run)


BLOCKS_SCENES = 1200
FRUIT_SCENES = 400
EVAL_EVERY = 100
LIMITS = {"steps": 1_000_000, "batch": 4096, "threads": 256}  # far above any useful run, refused before work
MAX_SCENES = 1_000_000  # the images of this many scenes fill tens of GB


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from itl.experiments.run.shutdown import signals_interrupt

    for name, most in LIMITS.items():
        value = getattr(args, name)
        if value < 1:
            raise ItlError(f"--{name}: expected a positive whole number, got {value}")
        if value > most:
            raise ItlError(f"--{name} {value} is above the limit of {most:,}")
    for name in ("blocks_scenes", "fruit_scenes"):
        if getattr(args, name) > MAX_SCENES:
            raise ItlError(f"--{name.replace('_', '-')} {getattr(args, name)} is above the limit of {MAX_SCENES:,}")
    if args.blocks_scenes < 0 or args.fruit_scenes < 0 or args.blocks_scenes + args.fruit_scenes == 0:
        raise ItlError("--blocks-scenes/--fruit-scenes: expected non-negative counts, not both 0")
    if args.eval_every < 0:
        raise ItlError(f"--eval-every: expected 0 or a positive whole number, got {args.eval_every}")
    if not args.out.strip():
        raise ItlError("--out is empty: name an output folder")
    with signals_interrupt():
        from itl.experiments.thesis.encoder_run import train_encoder

        out = train_encoder(Path(args.out), steps=args.steps, batch=args.batch, blocks_scenes=args.blocks_scenes,
                            fruit_scenes=args.fruit_scenes, seed=args.seed, threads=args.threads,
                            eval_every=args.eval_every, progress=not args.no_progress)
    print(f"wrote {out}/weights.pt, history.csv, curve.png, MODEL_CARD.md")
    return 0
