"""The ``itl`` command line.

Each subcommand lives in its own module exposing ``register(subparsers)``; modules import their heavy
dependencies (torch, mujoco) inside their run function so that e.g. ``itl infer`` starts fast.
"""

from __future__ import annotations

import argparse
import importlib
import sys

# subcommand name -> module under itl.cli
COMMANDS = {
    "parse": "parse_cmd",
    "refer": "refer_cmd",
    "analyse": "analyse_cmd",
    "infer": "infer_cmd",
    "bench": "bench_cmd",
    "reproduce": "reproduce_cmd",
    "scene": "scene_cmd",
    "experiment": "experiment_cmd",
    "demo": "demo_cmd",
}


def build_parser() -> argparse.ArgumentParser:
    from itl import __version__

    parser = argparse.ArgumentParser(prog="itl", description="Interactive task learning from embodied conversation.")
    parser.add_argument("--version", action="version", version=f"itl {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in COMMANDS.values():
        importlib.import_module(f"itl.cli.{module}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    from itl.errors import ItlError, SimError

    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except (ItlError, SimError) as exc:
        print(f"itl {args.command}: error: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:  # unreadable input, unwritable output folder, full disk, ...
        where = f": {exc.filename}" if exc.filename else ""
        print(f"itl {args.command}: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"itl {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
