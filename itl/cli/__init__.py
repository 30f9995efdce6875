"""The ``itl`` command line.

Each subcommand lives in its own module exposing ``register(subparsers)``; modules import their heavy
dependencies (torch, mujoco) inside their run function so that e.g. ``itl infer`` starts fast.
"""

from __future__ import annotations

import argparse
import importlib
import os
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
    "train": "train_cmd",
    "demo": "demo_cmd",
    "episode": "episode_cmd",
    "chat": "chat_cmd",
}


def build_parser() -> argparse.ArgumentParser:
    from itl import __version__

    parser = argparse.ArgumentParser(prog="itl", description="Interactive task learning from embodied conversation.")
    parser.add_argument("--version", action="version", version=f"itl {__version__}")
    parser.add_argument("--debug", action="store_true",
                        help="show the Python traceback of an unexpected error (also: ITL_DEBUG=1)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in COMMANDS.values():
        importlib.import_module(f"itl.cli.{module}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    from itl.errors import ItlError, SimError

    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    # a positional after an option (`itl infer mpe -o out.txt FILE`): argparse cannot join it to the words
    # before the option, so a subcommand that takes words (``words_dest``) collects it here
    dest = getattr(args, "words_dest", None)
    if extra and dest and not any(e.startswith("-") for e in extra):
        setattr(args, dest, [*getattr(args, dest), *extra])
    elif extra:
        parser.error(f"unrecognized arguments: {' '.join(extra)}")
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
    except KeyboardInterrupt as exc:  # Ctrl-C, or SIGTERM/SIGHUP where a command turns them into this
        print(f"itl {args.command}: {str(exc) or 'interrupted'}", file=sys.stderr)
        return 128 + getattr(exc, "signum", 2)
    except RecursionError:
        if _debug(args):
            raise
        print(f"itl {args.command}: error: input nested too deeply", file=sys.stderr)
        return 1
    except Exception as exc:  # noqa: BLE001 - no traceback reaches a user: one line, the traceback on request
        if _debug(args):
            raise
        first = (str(exc).strip().splitlines() or [""])[0]
        print(f"itl {args.command}: internal error: {type(exc).__name__}: {first} "
              "(run with --debug or ITL_DEBUG=1 for the traceback)", file=sys.stderr)
        return 1


def _debug(args: argparse.Namespace) -> bool:
    return bool(getattr(args, "debug", False)) or os.environ.get("ITL_DEBUG", "") not in ("", "0")


if __name__ == "__main__":
    sys.exit(main())
