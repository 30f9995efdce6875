"""Stopping an experiment cleanly: SIGTERM and SIGHUP end it as Ctrl-C does, worker processes included.

Ctrl-C reaches every process of the terminal's group, so pool workers die with the parent.  SIGTERM or
SIGHUP sent to the parent alone would leave them running (and holding stdout open, so a caller reading
the pipe hangs): :func:`signals_interrupt` turns those signals into :class:`Terminated` (a
KeyboardInterrupt) in the main thread, and :func:`workers_stopped_on_error` terminates a pool's
workers whenever the block it guards is left by an exception, before the pool waits for them.
SIGKILL reaches no handler: each worker runs :func:`exit_with_parent` and ends itself (within
:data:`PARENT_POLL` seconds) once the driver is gone, so no worker computes on for an absent driver.
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor

PARENT_POLL = 0.5  # seconds between a worker's checks that its driver still exists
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


def parent_gone(parent: int) -> bool:
    """Whether process ``parent`` (this worker's driver) has exited: on POSIX an orphan is adopted by
    another process, so its parent id changes; Windows keeps the creator's id, so ask whether it runs."""
    if os.name == "posix":
        return os.getppid() != parent
    import psutil

    return not psutil.pid_exists(parent)


def _watch_parent(parent: int, poll: float) -> None:
    while not parent_gone(parent):
        time.sleep(poll)
    os._exit(1)  # the driver writes every file, so nothing of this worker's is left half-done


def exit_with_parent(parent: int, poll: float = PARENT_POLL) -> None:
    """Pool-worker initializer: a daemon thread ends this process once ``parent`` has exited (even by
    SIGKILL, which leaves no chance to terminate the workers), instead of computing on for minutes."""
    if parent_gone(parent):
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent, poll), name="itl-parent-watch", daemon=True).start()
