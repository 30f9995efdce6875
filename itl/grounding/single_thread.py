"""One thread for the belief's small tensor and array work.

An Update multiplies arrays of a scene's size (16 objects × 13 symbols × d). Split over torch's and
OpenBLAS's thread pools, such a product waits on a second thread that another process may be holding: with
both cores busy, an Update took 32 ms instead of 0.4 ms. Parallelism comes from worker processes (one
conversation each), so inside one the belief's arithmetic runs on one thread. The limit is scoped to the
calls that take it and the caller's thread counts come back after, so a notebook's own torch work keeps its
threads.
"""

from __future__ import annotations

import functools
from collections.abc import Iterator
from contextlib import contextmanager

import torch


@functools.cache
def _blas():  # type: ignore[no-untyped-def]
    """The BLAS libraries loaded in this process (found once: scanning them takes milliseconds)."""
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController().select(user_api="blas")


@contextmanager
def single_threaded() -> Iterator[None]:
    """Run the block with one torch intra-op thread and one BLAS thread, then restore the counts (also as
    a decorator)."""
    threads = torch.get_num_threads()
    if threads != 1:
        torch.set_num_threads(1)
    try:
        with _blas().limit(limits=1):
            yield
    finally:
        if threads != 1:
            torch.set_num_threads(threads)
