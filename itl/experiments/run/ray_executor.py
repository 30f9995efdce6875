"""The runs of an experiment as Ray tasks: a local Ray instance, or a cluster (``ray start --head``).

Each job is :func:`~itl.experiments.run.executors.execute` run as a remote task (one CPU each); the
driver receives every :class:`RunOutput` and writes it, so results are the same bytes as with the
local executors.  A task that raises (or whose worker dies) is retried once by Ray, then returned as
a :class:`Failure` carrying its job (and so its run index) while the other runs still land.

The protocol registered in the driver travels with the jobs (its functions pickle by reference), so
a protocol defined outside :data:`~itl.experiments.protocols.registry.BUILTIN` runs on workers that can import
its module.  Ray is imported lazily: the default install does not need it (extra ``itl[ray]``).

Lifetime: with no ``address`` the executor starts a local instance (``num_cpus=workers``, no
dashboard, no usage statistics, loopback only) on its first :meth:`RayExecutor.run` and shuts it
down in :meth:`RayExecutor.close` (``with`` block), on Ctrl-C or SIGTERM, or at exit.  With an
``address`` (``auto`` or ``HOST:PORT``) it connects to that cluster and only disconnects.  A Ray
session already initialised by the caller (e.g. a test fixture) is used as is and left running.
"""

from __future__ import annotations

import os
import signal
import socket
import threading
import traceback
from collections.abc import Sequence
from typing import Any

from itl.errors import ItlError
from itl.experiments.run.executors import Failure, Job, OnDone, OnProgress, RunOutput, execute, units

INSTALL_HINT = "pip install 'itl[ray]'"
RETRIES = 1  # attempts after the first one, for exceptions and for lost workers alike
_POLL_SECONDS = 0.5  # ray.wait timeout: lets Ctrl-C / SIGTERM in between waits

# No usage statistics, no log forwarding noise; set before Ray is imported (workers inherit them).
_QUIET_ENV = {"RAY_USAGE_STATS_ENABLED": "0", "RAY_USAGE_STATS_PROMPT_ENABLED": "0",
              "RAY_DISABLE_DOCKER_CPU_WARNING": "1", "RAY_DEDUP_LOGS": "0",
              "RAY_enable_output_error_log_if_still_retry": "0"}  # a retry is not an error; the last failure is reported
# Read when Ray is imported: false makes a node take the loopback address (Ray's setting for
# single-machine platforms) instead of the address of its route to the internet.
_LOOPBACK_ENV = {"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0"}
_FORWARDED_ENV = ("MUJOCO_GL", "PYOPENGL_PLATFORM")  # to a cluster's workers


def import_ray(loopback: bool = False) -> Any:
    """``ray``, quietly configured (``loopback``: a local instance on 127.0.0.1, if Ray is not yet
    imported); a one-line :class:`ItlError` when it is not installed."""
    import sys

    settings = {**_QUIET_ENV, **(_LOOPBACK_ENV if loopback and "ray" not in sys.modules else {})}
    for key, value in settings.items():
        os.environ.setdefault(key, value)
    try:
        import ray
    except ImportError:
        raise ItlError(f"--executor ray needs Ray, which is not installed: {INSTALL_HINT}") from None
    return ray


def _execute_task(job: Job, protocol: Any) -> RunOutput:
    """The remote side: make the driver's protocol known to this worker, then compute the job."""
    from itl.experiments.protocols.registry import register

    register(protocol)  # by name: a builtin is replaced by its own copy
    return execute(job)


def _cause(exc: BaseException) -> BaseException:
    """The worker's own exception inside Ray's wrapper (a lost worker stays as Ray reports it)."""
    return getattr(exc, "cause", None) or exc


def _failure(job: Job, exc: BaseException) -> Failure:
    cause = _cause(exc)
    message = f"{type(cause).__name__}: {cause}".splitlines()[0]
    if cause is not exc:  # RayTaskError's text is the remote traceback
        details = str(exc)
    else:
        details = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    return Failure(job, f"{message} (after {1 + RETRIES} attempts)", details)


def _probe(address: str, timeout: float = 10.0) -> None:
    """Fail fast on a ``HOST:PORT`` nobody listens on (``ray.init`` would retry for ever)."""
    host, sep, port = address.rpartition(":")
    if not sep or not port.isdigit():
        if address == "auto" or address.startswith(("ray://", "local")):
            return
        raise ItlError(f"--ray-address {address!r}: expected auto or HOST:PORT")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout).close()
    except OSError as exc:
        raise ItlError(f"cannot reach the Ray cluster at {address}: {exc.strerror or exc}") from None


class _Terminated(SystemExit):
    """SIGTERM as an exception, so that ``finally`` clauses shut Ray down before the process ends."""


class RayExecutor:
    """Jobs as Ray tasks; progress is reported per finished run (see the module docstring)."""

    def __init__(self, workers: int = 2, address: str | None = None):
        if workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        self.workers = workers
        self.address = address or None
        self._ray = import_ray(loopback=self.address is None)  # fail now, before any output is touched
        if self.address is not None:
            _probe(self.address)
        self._started = False  # whether this executor initialised the Ray session (and so ends it)
        self._previous_sigterm: Any = None
        self._sigterm: int | None = None  # the signal received, if any (Ray rewrites the exception)

    def __enter__(self) -> RayExecutor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """End the Ray session if this executor started it (a local instance is shut down)."""
        if self._started:
            self._started = False
            self._ray.shutdown()
            if self._previous_sigterm is not None:
                signal.signal(signal.SIGTERM, self._previous_sigterm)
                self._previous_sigterm = None

    def start(self) -> None:
        """Start the local instance or connect to the cluster (nothing if a session is already up)."""
        ray = self._ray
        if ray.is_initialized():
            return
        options: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False, "logging_level": "WARNING"}
        try:
            if self.address is None:  # "local": a new instance even if `ray start` runs on this machine
                ray.init(address="local", num_cpus=self.workers, _node_ip_address="127.0.0.1", **options)
            else:  # remote workers do not inherit this shell: pass on how MuJoCo renders
                env = {k: os.environ[k] for k in _FORWARDED_ENV if k in os.environ}
                ray.init(address=self.address, runtime_env={"env_vars": env} if env else None, **options)
        except (ConnectionError, RuntimeError, ValueError) as exc:
            where = f"the Ray cluster at {self.address}" if self.address else "a local Ray instance"
            raise ItlError(f"could not start or reach {where}: {str(exc).splitlines()[0]}") from None
        self._started = True
        if threading.current_thread() is threading.main_thread():  # after ray.init, which sets its own
            previous = signal.signal(signal.SIGTERM, self._on_sigterm)
            self._previous_sigterm = signal.SIG_DFL if previous is None else previous

    def _on_sigterm(self, signum: int, frame: object) -> None:
        self._sigterm = signum
        raise _Terminated(128 + signum)

    def run(self, jobs: Sequence[Job], on_done: OnDone, on_progress: OnProgress | None = None) -> list[Failure]:
        failures: list[Failure] = []
        if not jobs:
            return failures
        from itl.experiments.protocols.registry import get_protocol

        ray = self._ray
        self.start()
        task = ray.remote(num_cpus=1, max_retries=RETRIES, retry_exceptions=True)(_execute_task)
        protocols = {name: ray.put(get_protocol(name)) for name in {job.protocol for job in jobs}}
        pending = {task.remote(job, protocols[job.protocol]): job for job in jobs}
        try:
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=1, timeout=_POLL_SECONDS)
                for ref in ready:
                    job = pending.pop(ref)
                    try:
                        output = ray.get(ref)
                    except Exception as exc:  # noqa: BLE001 - reported to the caller, other runs continue
                        failures.append(_failure(job, exc))
                        continue
                    on_done(job, output)
                    if on_progress:
                        on_progress(units(job))
        except BaseException:  # Ctrl-C, SIGTERM, a failing on_done: stop the cluster's work too
            for ref in pending:
                try:
                    ray.cancel(ref, force=True)
                except Exception:  # noqa: BLE001, S110 - already finished or lost: nothing to cancel
                    pass
            self.close()
            if self._sigterm is not None:  # inside ray.wait, Ray turns our exception into SystemExit(1)
                raise _Terminated(128 + self._sigterm) from None
            raise
        return failures
