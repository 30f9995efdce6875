"""The belief's array work runs on one thread and gives the caller's thread counts back (a stalled second
thread cost an Update 30 ms when both cores were busy; ``itl bench update`` measures it)."""

from __future__ import annotations

import numpy as np
import torch
from threadpoolctl import threadpool_info

import itl.belief.state as state
from itl.belief import Belief
from itl.grounding.single_thread import single_threaded
from itl.logic.formula import Atom, Const


def blas_threads() -> list[int]:
    return [lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"]


def test_the_block_runs_on_one_thread_and_the_counts_come_back() -> None:
    torch.set_num_threads(2)
    before = blas_threads()
    try:
        with single_threaded():
            assert torch.get_num_threads() == 1
            assert blas_threads() and set(blas_threads()) == {1}
        assert torch.get_num_threads() == 2
        assert blas_threads() == before
    finally:
        torch.set_num_threads(2)


def test_counts_come_back_after_an_error() -> None:
    torch.set_num_threads(2)
    try:
        with single_threaded():
            raise KeyError("inside")
    except KeyError:
        pass
    assert torch.get_num_threads() == 2


def test_an_update_computes_prototypes_and_weights_on_one_thread(monkeypatch) -> None:
    seen: list[tuple[int, list[int]]] = []
    real_protos, real_ground = state.prototypes_of_labels, state.ground_scenes

    def protos(*a, **k):
        seen.append((torch.get_num_threads(), blas_threads()))
        return real_protos(*a, **k)

    def ground(*a, **k):
        seen.append((torch.get_num_threads(), blas_threads()))
        return real_ground(*a, **k)

    monkeypatch.setattr(state, "prototypes_of_labels", protos)
    monkeypatch.setattr(state, "ground_scenes", ground)
    torch.set_num_threads(2)
    b = Belief(["o1", "o2"], np.array([[1.0, 0.1], [0.2, 1.0]]), tau=0.7)
    b.update(Atom("red", (Const("o1"),)), source="this is red")
    b.hypothetical(Atom("red", (Const("o2"),)))
    assert len(seen) >= 4
    assert all(t == 1 and set(blas) == {1} for t, blas in seen)
    assert torch.get_num_threads() == 2
