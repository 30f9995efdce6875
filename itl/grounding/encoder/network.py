"""The encoder: two small convolutional streams, one over luminance at full resolution and one over
chroma at a quarter of it, each pooled to a vector (global average and maximum); the embedding is the two,
each unit-normalised and weighted 1/√2, concatenated (d = 384, as the thesis's ViT-S/14).

Why two streams: trained as one network on RGB with hue kept (hue is a concept, so no hue jitter), a
contrastive loss identifies every instance by its exact shade and never learns its outline; a stream that
sees no colour has to tell instances apart by form and pattern.  The split is the split-brain and JPEG one
(luminance Y, chroma Cb/Cr at low resolution), not one built for any vocabulary.  Each stream has its own
projection head and loss (SimCLR's), used in training only."""

from __future__ import annotations

import math

import torch
from torch import nn

DIM = 384
LUMA_WIDTHS = (32, 64, 96, 128, 128)
LUMA_STRIDES = (2, 1, 2, 2, 2)
CHROMA_WIDTHS = (32, 64, 64)
CHROMA_STRIDES = (1, 2, 2)
CHROMA_POOL = 4  # chroma is read at SIZE / 4 px
PROJECTION = 128
WIDTHS = LUMA_WIDTHS + CHROMA_WIDTHS
STRIDES = LUMA_STRIDES + CHROMA_STRIDES
_Y = (0.299, 0.587, 0.114)


def _stage(c_in: int, c_out: int, stride: int) -> nn.Sequential:
    return nn.Sequential(nn.Conv2d(c_in, c_out, 3, stride, 1, bias=False), nn.BatchNorm2d(c_out), nn.ReLU(inplace=True))


def _stream(c_in: int, widths: tuple[int, ...], strides: tuple[int, ...]) -> nn.Sequential:
    if len(widths) != len(strides):
        raise ValueError(f"{len(widths)} widths for {len(strides)} strides")
    chans = (c_in, *widths)
    return nn.Sequential(*(_stage(a, b, s) for a, b, s in zip(chans[:-1], widths, strides, strict=True)))


def _pooled(f: torch.Tensor) -> torch.Tensor:
    return torch.cat([f.mean(dim=(2, 3)), f.amax(dim=(2, 3))], dim=1)


def luma_chroma(x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """RGB in [0, 1] -> (Y centred, (n, 1, H, W); Cb, Cr at 1/CHROMA_POOL resolution, (n, 2, H/4, W/4))."""
    r, g, b = x[:, 0:1], x[:, 1:2], x[:, 2:3]
    y = _Y[0] * r + _Y[1] * g + _Y[2] * b
    chroma = torch.cat([0.564 * (b - y), 0.713 * (r - y)], dim=1)
    return (y - 0.5) / 0.25, nn.functional.avg_pool2d(chroma, CHROMA_POOL) / 0.25


class Encoder(nn.Module):
    """Images (n, 3, H, W) in [0, 1] -> embeddings (n, DIM); :meth:`streams` gives the two parts for the loss."""

    def __init__(self, widths: tuple[int, ...] = WIDTHS, strides: tuple[int, ...] = STRIDES):
        super().__init__()
        n = len(LUMA_WIDTHS)
        self.luma = _stream(1, tuple(widths[:n]), tuple(strides[:n]))
        self.chroma = _stream(2, tuple(widths[n:]), tuple(strides[n:]))
        self.dims = (2 * widths[n - 1], 2 * widths[-1])
        self.dim = sum(self.dims)

    def streams(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        y, c = luma_chroma(x)
        return _pooled(self.luma(y)), _pooled(self.chroma(c))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        a, b = self.streams(x)
        scale = 1 / math.sqrt(2)
        return torch.cat([nn.functional.normalize(a, dim=1) * scale, nn.functional.normalize(b, dim=1) * scale], dim=1)


class ProjectionHead(nn.Module):
    """SimCLR's MLP g(h): the contrastive loss is taken on g(h), the embedding is h."""

    def __init__(self, dim: int, out: int = PROJECTION):
        super().__init__()
        self.net = nn.Sequential(nn.Linear(dim, dim), nn.ReLU(inplace=True), nn.Linear(dim, out))

    def forward(self, h: torch.Tensor) -> torch.Tensor:
        return self.net(h)


WHITENING_SHRINK = 1e-2  # ε of the whitening, relative to the largest eigenvalue
WHITENING_IMAGES = 4000  # the whitening is fitted on an even sample of at most this many training images


class Whitening(nn.Module):
    """x -> (x - μ) W with W = U (Λ + ε)^(-1/2) Uᵀ from the embeddings of the training images (no labels).

    Why: the pooled features of the two streams give most of their variance to a few factors (the pattern
    on an object's top first), and a cosine between 5-example prototypes follows the variance; whitening
    gives every direction the training images vary in an equal share, as retrieval with CNN features does.
    ε keeps directions of almost no variance (noise) from being blown up."""

    def __init__(self, dim: int = DIM):
        super().__init__()
        self.register_buffer("mean", torch.zeros(dim, dtype=torch.float64))
        self.register_buffer("matrix", torch.eye(dim, dtype=torch.float64))

    @torch.no_grad()
    def fit(self, h: torch.Tensor, shrink: float = WHITENING_SHRINK) -> Whitening:
        h = h.double()
        mean = h.mean(0)
        lam, u = torch.linalg.eigh(torch.cov((h - mean).T))
        lam = lam.clamp(min=0)
        self.mean.copy_(mean)
        self.matrix.copy_(u @ torch.diag(1 / torch.sqrt(lam + shrink * lam.max())) @ u.T)
        return self

    def forward(self, h: torch.Tensor) -> torch.Tensor:
        return (h.to(self.matrix.dtype) - self.mean) @ self.matrix
