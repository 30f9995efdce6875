"""Capped subprocesses for benchmarks: wall-clock cap, address-space limit, exact peak RSS.

Every subprocess runs with an address-space limit (``RLIMIT_AS``), so a blow-up is reported as "OOM"
instead of swapping the machine.  Its peak RSS is the kernel's ``ru_maxrss`` for that child, read
with ``os.wait4`` (exact per child, no polling, no ``/usr/bin/time``).
"""

from __future__ import annotations

import os
import resource
import signal
import subprocess
import tempfile
import threading
import time
from dataclasses import dataclass

MEM_CAP_GIB = 6.0

_OOM_MARKERS = ("MemoryError", "bad_alloc", "alloc failed", "Cannot allocate memory", "out of memory")


@dataclass
class Capped:
    """Outcome of one capped subprocess."""

    status: str  # "ok", "cap" (over the time cap), "oom" (address-space limit hit), "error"
    seconds: float  # wall time from start to exit (or to the kill)
    peak_mb: float  # ru_maxrss of the child
    stdout: str
    stderr: str
    returncode: int


def _limit_as(mem_bytes: int | None):
    def set_limit() -> None:
        if mem_bytes:
            resource.setrlimit(resource.RLIMIT_AS, (mem_bytes, mem_bytes))

    return set_limit


def _kill_group(pid: int) -> None:
    try:
        os.killpg(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def run_capped(
    cmd: list[str], cap: float, mem_gib: float | None = MEM_CAP_GIB, stdin_text: str = "", alarm_is_cap: bool = False
) -> Capped:
    """Run ``cmd`` in its own session with a wall-clock ``cap`` (s) and an address-space limit.

    Output goes through temp files (no pipe deadlocks); the process group is killed at the cap.
    ``alarm_is_cap``: the child arms its own SIGALRM at the cap (dying of it means "cap"); the
    parent then waits 60 s longer before killing it.
    """
    mem = int(mem_gib * 2**30) if mem_gib else None
    with (
        tempfile.TemporaryFile("w+") as fin,
        tempfile.TemporaryFile("w+") as fout,
        tempfile.TemporaryFile("w+") as ferr,
    ):
        fin.write(stdin_text)
        fin.seek(0)
        done: dict = {}
        t0 = time.perf_counter()
        proc = subprocess.Popen(
            cmd, stdin=fin, stdout=fout, stderr=ferr, text=True, start_new_session=True, preexec_fn=_limit_as(mem)
        )

        def reap() -> None:
            _, status, ru = os.wait4(proc.pid, 0)
            done.update(t=time.perf_counter(), status=status, ru=ru)

        waiter = threading.Thread(target=reap, daemon=True)
        waiter.start()
        try:
            waiter.join(cap + 60 if alarm_is_cap else cap)
        except BaseException:  # Ctrl-C: the child is in its own session, so it did not get the signal
            _kill_group(proc.pid)
            raise
        killed = waiter.is_alive()
        if killed:
            _kill_group(proc.pid)
            waiter.join()
        rc = os.waitstatus_to_exitcode(done["status"])
        proc.returncode = rc
        fout.seek(0)
        ferr.seek(0)
        out, err = fout.read(), ferr.read()
    seconds = done["t"] - t0
    if killed or (alarm_is_cap and rc == -signal.SIGALRM):
        status = "cap"
    elif rc == 0:
        status = "ok"
    elif any(m in out or m in err for m in _OOM_MARKERS) or rc in (-signal.SIGSEGV, -signal.SIGABRT, -signal.SIGBUS):
        status = "oom"  # under RLIMIT_AS a failed allocation surfaces as one of these
    else:
        status = "error"
    return Capped(status, seconds, done["ru"].ru_maxrss / 1024, out, err, rc)
