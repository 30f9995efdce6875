"""Another CPU's arithmetic, emulated: the results of the operations whose rounding depends on the hardware
come out a few ulps off, deterministically.

On another x86-64 machine the same wheels run other code paths: torch dispatches its kernels by CPU capability
(AVX2, AVX-512), numpy's SIMD loops and OpenBLAS's kernels are chosen at run time, and glibc's libm picks
``exp``/``log`` variants by CPU features.  IEEE's basic operations (+ − × ÷ √) round the same everywhere, so
it is exactly the results of those dispatched operations that differ, by a few ulps.  This module replaces,
inside the itl modules that call them, these operations by versions whose results are multiplied by
``1 + u`` with ``|u| ≤ scale``.  The default, 1e-14 (about 45 ulps), is far more than the one or two ulps by
which a CPU's kernel or libm differs per operation, yet keeps the emulation physical where a real difference
is amplified: for a probability 1 − ε near certainty, a relative change u of p is a change u/ε of ε, so at
1e-13 an entropy of 1e-14 nats became 2e-12 (past the contract's absolute 1e-12), where one ulp moves it by
1e-15.  Decisions are tested against far larger noise by the tie rule's own hook (``itl.ties.perturbed``).
The sites:

- libm: ``math.exp`` in the engine (every marginal, conditional and WMC ratio leaves log space through it;
  the SDD library's WMC runs in log space), ``np.log`` in the entropy;
- BLAS: ``np.matmul`` in the prototype network's weighted sums;
- torch: ``torch.mm``, ``torch.linalg.vector_norm`` and ``torch.sigmoid`` in the grounding.

``u`` is a hash of the exact result (and the seed), so the emulated CPU is deterministic, as a real one is:
the same operation on the same inputs gives the same output, and results that every CPU gets exactly stay
exact (a 0 stays 0, ``exp(0)`` is 1, ``sigmoid(0)`` is 0.5; outputs stay in the function's range).
:attr:`OtherCpu.hits` counts the perturbed calls per site, so a test can check that the emulation reached
the code it is meant to (a renamed call would otherwise leave it silently inert).
"""

from __future__ import annotations

import contextlib
import math
import struct
from collections.abc import Callable, Iterator
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
import torch

MASK = (1 << 64) - 1


def _mix(bits: int) -> int:
    """splitmix64's finaliser: a well-spread 64-bit hash of 64 bits."""
    z = (bits + 0x9E3779B97F4A7C15) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


def _mix_array(bits: np.ndarray) -> np.ndarray:
    with np.errstate(over="ignore"):
        z = bits + np.uint64(0x9E3779B97F4A7C15)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


class OtherCpu:
    """The perturbation: ``value · (1 + u)``, ``u`` in ±scale from a hash of the value's bits and the seed."""

    def __init__(self, seed: int, scale: float):
        self.seed, self.scale = seed & MASK, scale
        self.hits: dict[str, int] = {}

    def scalar(self, y: float, site: str) -> float:
        if y == 0.0 or not math.isfinite(y):  # exact: a zero stays zero
            return y
        self.hits[site] = self.hits.get(site, 0) + 1
        h = _mix(struct.unpack("<Q", struct.pack("<d", y))[0] ^ self.seed)
        return y * (1.0 + self.scale * (h / 2.0**63 - 1.0))

    def array(self, y: np.ndarray, site: str) -> np.ndarray:
        y = np.asarray(y, dtype=np.float64)
        self.hits[site] = self.hits.get(site, 0) + 1
        h = _mix_array(np.ascontiguousarray(y).view(np.uint64) ^ np.uint64(self.seed)).astype(np.float64)
        out = y * (1.0 + self.scale * (h / 2.0**63 - 1.0))
        return np.where(np.isfinite(y), out, y)

    def tensor(self, t: torch.Tensor, site: str) -> torch.Tensor:
        return torch.from_numpy(self.array(t.detach().numpy(), site)).to(t.dtype)


class _Namespace:
    """A module whose named functions are replaced and whose other names pass through."""

    def __init__(self, module: Any, **functions: Callable):
        self._module, self._functions = module, functions

    def __getattr__(self, name: str) -> Any:
        return self._functions[name] if name in self._functions else getattr(self._module, name)


def _math(cpu: OtherCpu, site: str) -> _Namespace:
    def exp(x: float) -> float:
        y = math.exp(x)
        return y if x == 0.0 else cpu.scalar(y, site)  # exact: exp(0) = 1 on every CPU

    return _Namespace(math, exp=exp)


def _entropy_numpy(cpu: OtherCpu) -> _Namespace:
    def log(x: Any, *args: Any, **kwargs: Any) -> Any:
        y = np.log(x, *args, **kwargs)
        return cpu.array(y, "entropy: np.log") if isinstance(y, np.ndarray) else cpu.scalar(float(y), "entropy: np.log")

    return _Namespace(np, log=log)


def _prototype_numpy(cpu: OtherCpu) -> _Namespace:
    def matmul(a: Any, b: Any, *args: Any, **kwargs: Any) -> np.ndarray:
        return cpu.array(np.matmul(a, b, *args, **kwargs), "prototypes: np.matmul")

    return _Namespace(np, matmul=matmul)


def _grounding_torch(cpu: OtherCpu) -> _Namespace:
    def mm(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
        return cpu.tensor(torch.mm(a, b), "grounding: torch.mm")

    def vector_norm(x: torch.Tensor, *args: Any, **kwargs: Any) -> torch.Tensor:
        return cpu.tensor(torch.linalg.vector_norm(x, *args, **kwargs), "grounding: torch.linalg.vector_norm")

    def sigmoid(x: torch.Tensor) -> torch.Tensor:
        y = torch.sigmoid(x)
        perturbed = cpu.tensor(y, "grounding: torch.sigmoid").clamp(0.0, 1.0)
        return torch.where(x == 0, y, perturbed)  # σ(0) = 0.5 on every CPU

    return _Namespace(torch, mm=mm, sigmoid=sigmoid, linalg=SimpleNamespace(vector_norm=vector_norm))


SITES = ("engine: math.exp", "entropy: np.log", "prototypes: np.matmul", "grounding: torch.mm",
         "grounding: torch.linalg.vector_norm", "grounding: torch.sigmoid")


@contextlib.contextmanager
def other_cpu(seed: int = 1, scale: float = 1e-14) -> Iterator[OtherCpu]:
    """Within the block, itl computes as on another CPU (see the module's docstring)."""
    import itl.grounding.network as network
    import itl.grounding.prototypes as prototypes
    import itl.reasoning.circuit as circuit
    import itl.reasoning.entropy as entropy
    import itl.reasoning.theory as theory

    cpu = OtherCpu(seed, scale)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(theory, "math", _math(cpu, "engine: math.exp"))
        patch.setattr(circuit, "math", _math(cpu, "engine: math.exp"))
        patch.setattr(entropy, "np", _entropy_numpy(cpu))
        patch.setattr(prototypes, "np", _prototype_numpy(cpu))
        patch.setattr(network, "torch", _grounding_torch(cpu))
        yield cpu
