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
    x, z = _rescaled(x), _rescaled(z)
    zn = torch.linalg.vector_norm(z, dim=1)
    xn = torch.linalg.vector_norm(x, dim=1)
    dots = x @ z.T
    denom = xn[:, None] * zn[None, :]
    return torch.where(denom > 0, dots / torch.where(denom > 0, denom, torch.ones_like(denom)),
                       torch.zeros_like(dots))


def _rescaled(v: torch.Tensor) -> torch.Tensor:
    peak = v.abs().amax(dim=1, keepdim=True)
    return v / torch.where(peak > 0, peak, torch.ones_like(peak))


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
        x = x.to(torch.float64)
        return torch.sigmoid(_cosine(x, self.positive) - _cosine(x, self.negative))

    def predict(self, embeddings: np.ndarray) -> np.ndarray:
        """numpy in, numpy out; validates embeddings (zero / NaN rows are errors)."""
        x = check_embeddings(embeddings, dim=self.positive.shape[1])
        with torch.no_grad():
            return self.forward(torch.from_numpy(np.array(x))).numpy()
