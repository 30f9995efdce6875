"""Stopping an experiment cleanly: SIGTERM and SIGHUP end it as Ctrl-C does, worker processes included.

Ctrl-C reaches every process of the terminal's group, so pool workers die with the parent.  SIGTERM or
SIGHUP sent to the parent alone would leave them running (and holding stdout open, so a caller reading
the pipe hangs): :func:`signals_interrupt` turns those signals into :class:`Terminated` (a
KeyboardInterrupt) in the main thread, and :func:`workers_stopped_on_error` terminates a pool's
workers whenever the block it guards is left by an exception, before the pool waits for them.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor

SIGNALS = tuple(s for s in (getattr(signal, "SIGTERM", None), getattr(signal, "SIGHUP", None)) if s is not None)


class Terminated(KeyboardInterrupt):
    """The process received SIGTERM or SIGHUP; ``signum`` says which (exit status 128 + signum)."""

    def __init__(self, signum: int):
        self.signum = signum
        super().__init__(f"terminated by {signal.Signals(signum).name}")


@contextlib.contextmanager
def signals_interrupt(signals: tuple[int, ...] = SIGNALS) -> Iterator[None]:
    """Within the block, SIGTERM/SIGHUP raise :class:`Terminated`; previous handlers are restored after."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, _frame: object) -> None:
        raise Terminated(signum)

    previous = {s: signal.signal(s, handler) for s in signals}
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def terminate_workers(pool: ProcessPoolExecutor, timeout: float = 5.0) -> None:
    """Cancel pending work and end the pool's worker processes now (SIGTERM, then SIGKILL)."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        if p.is_alive():
            p.terminate()
    for p in processes:
        p.join(timeout)
        if p.is_alive():
            p.kill()
            p.join(timeout)


@contextlib.contextmanager
def workers_stopped_on_error(pool: ProcessPoolExecutor) -> Iterator[ProcessPoolExecutor]:
    """Use inside ``with ProcessPoolExecutor(...) as pool:`` so that an exception (Ctrl-C, SIGTERM,
    a failed run) ends the workers instead of waiting for their runs to finish."""
    try:
        yield pool
    except BaseException:
        terminate_workers(pool)
        raise
