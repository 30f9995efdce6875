"""Where experiment runs are computed: the ``--workers / --executor / --ray-address`` options.

Every command that runs experiment jobs shares them::

    from itl.cli.executor_options import add_executor_arguments, executor_from_args

    add_executor_arguments(parser)                  # in register()
    with executor_from_args(args) as executor:      # in run(); bad combinations -> ItlError
        run_experiment(config, out, workers=args.workers, executor=executor, ...)

The ``with`` block ends a local Ray instance that the executor started (one instance serves every
experiment of the block, e.g. all the settings of a sweep).
"""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING

from itl.errors import ItlError

if TYPE_CHECKING:
    from itl.experiments.run.executors import Executor

EXECUTOR_CHOICES = ("local", "ray")  # = itl.experiments.run.executor_factory.EXECUTORS (kept here: no pandas at parse time)


def add_executor_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the execution options (an argument group) to ``parser``."""
    g = parser.add_argument_group("execution")
    g.add_argument("--workers", type=int, default=1,
                   help="parallel runs: local processes, or the CPUs of a local Ray instance (default 1)")
    g.add_argument("--executor", choices=EXECUTOR_CHOICES, default="local",
                   help="local: this machine's processes (default); ray: Ray tasks (extra itl[ray]), "
                        "on a local instance of --workers CPUs or on the cluster at --ray-address")
    g.add_argument("--ray-address", metavar="auto|HOST:PORT",
                   help="a running Ray cluster (after `ray start --head`); its CPUs, not --workers, "
                        "set the parallelism")


@contextmanager
def executor_from_args(args: argparse.Namespace) -> Iterator[Executor]:
    """The executor the options ask for; closed (a local Ray instance shut down) on leaving."""
    from itl.experiments.run.executor_factory import make_executor

    if args.workers < 1:
        raise ItlError(f"--workers must be at least 1, got {args.workers}")
    if args.ray_address and args.executor != "ray":
        raise ItlError("--ray-address needs --executor ray")
    executor = make_executor(args.workers, args.executor, args.ray_address)
    try:
        yield executor
    finally:
        close = getattr(executor, "close", None)
        if close is not None:
            close()
