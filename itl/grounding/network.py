"""The prototype network: grounded weights w_g(p(o)) = σ(cos(x_o, z⁺_p) − cos(x_o, z⁻_p)).

docs/method.md, Update step 4 (difference-of-cosines form).  The network is a torch module so that it can stand in
a DeepProbLog-style program as ``nn(grounder, [o]) :: p(o).``; its outputs are the probabilities those
neural facts resolve to before compilation.  It computes in float64: its outputs become exact-inference
weights, and the tables of the thesis are compared to many digits.

A zero prototype (fallback entry whose weight y or 1 − y is 0) carries no direction; its cosine is
defined as 0, i.e. "no evidence" on that side.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch

from itl.grounding.prototypes import Prototypes
from itl.grounding.support import check_embeddings

NETWORK_NAME = "grounder"


def _cosine(x: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
    """(n, d) x (V, d) -> (n, V) cosines; 0 where a prototype is the zero vector.

    Cosines do not depend on scale, so every row is first divided by its largest magnitude: huge finite
    embeddings (1e200) would otherwise overflow the norms to inf and the cosines to NaN."""
    return _cosine_of_rows(cosine_rows(x), z)


def cosine_rows(x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """The embeddings' side of :func:`_cosine` (rescaled rows and their norms): a scene's embeddings do
    not change while its labels do, so a belief computes this once per scene."""
    r = _rescaled(x)
    return r, torch.linalg.vector_norm(r, dim=1)


def _cosine_of_rows(rows: tuple[torch.Tensor, torch.Tensor], z: torch.Tensor) -> torch.Tensor:
    x, xn = rows
    z = _rescaled(z)
    zn = torch.linalg.vector_norm(z, dim=1)
    dots = x @ z.T
    denom = torch.outer(xn, zn)
    defined = denom > 0
    return torch.where(defined, dots / torch.where(defined, denom, 1.0), 0.0)


def _rescaled(v: torch.Tensor) -> torch.Tensor:
    peak = v.abs().amax(dim=1, keepdim=True)
    return v / torch.where(peak > 0, peak, 1.0)


def grounded_probabilities(rows: tuple[torch.Tensor, torch.Tensor], positive: torch.Tensor,
                           negative: torch.Tensor) -> torch.Tensor:
    """σ(cos(x, z⁺) − cos(x, z⁻)) from :func:`cosine_rows` of the embeddings: the network's forward pass
    without building the module (the belief's hypothetical updates call it many times per decision)."""
    return torch.sigmoid(_cosine_of_rows(rows, positive) - _cosine_of_rows(rows, negative))


class PrototypeGrounder(torch.nn.Module):
    """Maps embeddings (n, d) to grounded probabilities (n, |V|), one column per symbol."""

    def __init__(self, symbols: Sequence[str], positive: np.ndarray, negative: np.ndarray):
        super().__init__()
        self.symbols = tuple(symbols)
        pos = torch.tensor(np.array(positive, dtype=np.float64))
        neg = torch.tensor(np.array(negative, dtype=np.float64))
        if pos.ndim != 2 or pos.shape != neg.shape or pos.shape[0] != len(self.symbols):
            raise ValueError(f"prototypes must both have shape ({len(self.symbols)}, d), got "
                             f"{tuple(pos.shape)} and {tuple(neg.shape)}")
        self.register_buffer("positive", pos)
        self.register_buffer("negative", neg)

    @classmethod
    def from_prototypes(cls, protos: Prototypes) -> PrototypeGrounder:
        return cls(protos.symbols, protos.positive, protos.negative)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return grounded_probabilities(cosine_rows(x.to(torch.float64)), self.positive, self.negative)

    def predict(self, embeddings: np.ndarray) -> np.ndarray:
        """numpy in, numpy out; validates embeddings (zero / NaN rows are errors)."""
        x = check_embeddings(embeddings, dim=self.positive.shape[1])
        with torch.no_grad():
            return self.forward(torch.from_numpy(np.array(x))).numpy()


def ground_scene(protos: Prototypes, x: torch.Tensor, norms: np.ndarray) -> np.ndarray:
    """(n, |V|) grounded probabilities of the scene whose :func:`cosine_rows` are ``x`` and the norms
    ``norms`` (as a numpy array): the same numbers, bit for bit, as
    ``PrototypeGrounder.from_prototypes(protos).predict(embeddings)``."""
    return ground_scenes(protos.positive[None], protos.negative[None], x, norms)[0]


def ground_scenes(positive: np.ndarray, negative: np.ndarray, x: torch.Tensor, norms: np.ndarray) -> np.ndarray:
    """(H, n, |V|): :func:`ground_scene` of each h of (H, |V|, d) prototype stacks (a decision's
    hypothetical updates of one scene, see :func:`~itl.grounding.prototypes.prototypes_of_labels`).

    The belief calls this for every hypothetical update of a decision, where torch's per-call overhead
    dominated: the exact element-wise steps (rescaling, the outer product of the norms, the division,
    the zero-prototype guard) run in numpy on the whole stack, whose IEEE operations round exactly as
    torch's whatever the shape; the steps whose rounding may depend on the kernel (the norms, the dot
    products, the sigmoid) stay torch's own, once per h, on tensors of a single scene's shape, layout
    and allocator."""
    difference = _cosines_np(x, norms, positive)
    difference -= _cosines_np(x, norms, negative)
    for h in range(len(difference)):
        difference[h] = torch.sigmoid(torch.from_numpy(difference[h])).numpy()
    return difference


def _cosines_np(x: torch.Tensor, xn: np.ndarray, z: np.ndarray) -> np.ndarray:
    """:func:`_cosine_of_rows` of each (|V|, d) prototype matrix of the stack ``z``, with numpy for the exact
    element-wise steps (see :func:`ground_scenes`)."""
    z = np.asarray(z, dtype=np.float64)
    peak = np.maximum.reduce(np.abs(z), axis=2, keepdims=True)
    scale = peak if np.minimum.reduce(peak, axis=None) > 0 else np.where(peak > 0, peak, 1.0)
    dots = np.empty((len(z), len(xn), z.shape[1]))
    zn = np.empty(z.shape[:2])
    for h in range(len(z)):
        zt = torch.empty(z.shape[1:], dtype=torch.float64)  # torch-allocated, as _rescaled's result
        np.divide(z[h], scale[h], out=zt.numpy())
        dots[h] = torch.mm(x, zt.t()).numpy()
        zn[h] = torch.linalg.vector_norm(zt, dim=1).numpy()
    denom = np.multiply(xn[:, None], zn[:, None, :])  # the outer product of the norms, per h
    if np.minimum.reduce(denom, axis=None) > 0:  # no zero prototype: the guard selects every quotient
        return np.divide(dots, denom, out=dots)
    defined = denom > 0
    return np.where(defined, dots / np.where(defined, denom, 1.0), 0.0)
