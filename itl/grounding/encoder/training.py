"""SimCLR on the simulator's patches: two views of each image, the NT-Xent loss over the batch, taken
on each of the encoder's two streams (luminance, chroma) through its own head and summed.

Why SimCLR rather than DINO or BYOL: it has no teacher network, no momentum schedule and no collapse to
guard against, so a short CPU run has one knob less to go wrong; its weakness (it wants large batches) is
small here, where a batch of 256 images already holds most of what tells objects apart."""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np
import pandas as pd
import torch
import torch.nn.functional as F

from itl.grounding.encoder.network import Encoder, ProjectionHead
from itl.grounding.encoder.settings import TrainingSettings
from itl.grounding.encoder.views import view_pairs


def nt_xent(za: torch.Tensor, zb: torch.Tensor, temperature: float) -> torch.Tensor:
    """SimCLR's loss: each view must pick its partner out of the 2n - 1 other views, by cosine / temperature."""
    z = F.normalize(torch.cat([za, zb]), dim=1)
    sim = z @ z.T / temperature
    n = za.shape[0]
    sim = sim.masked_fill(torch.eye(2 * n, dtype=torch.bool), float("-inf"))
    target = torch.cat([torch.arange(n, 2 * n), torch.arange(0, n)])
    return F.cross_entropy(sim, target)


def learning_rate(step: int, s: TrainingSettings) -> float:
    """Linear warm-up, then cosine decay to zero."""
    if step < s.warmup:
        return s.lr * (step + 1) / s.warmup
    return s.lr * 0.5 * (1 + math.cos(math.pi * (step - s.warmup) / max(1, s.steps - s.warmup)))


def train(images: np.ndarray, settings: TrainingSettings | None = None, progress: bool = True,
          evaluate: Callable[[Encoder, int], dict[str, float]] | None = None, every: int = 0
          ) -> tuple[Encoder, pd.DataFrame]:
    """Train an encoder on ``images`` (uint8 canvases); returns it (eval mode) and a tidy history, one row per
    step (``step``, ``seconds``, ``loss``) plus the columns ``evaluate(encoder, step)`` returns every
    ``every`` steps and after the last one."""
    from itl.progress import progress_bar

    settings = settings or TrainingSettings()
    if len(images) < 2:
        raise ValueError(f"need at least 2 training images, got {len(images)}")
    torch.manual_seed(settings.seed)
    rng = np.random.default_rng(settings.seed)
    encoder = Encoder()
    heads = [ProjectionHead(d) for d in encoder.dims]
    params = [*encoder.parameters(), *(p for h in heads for p in h.parameters())]
    opt = torch.optim.AdamW(params, lr=settings.lr, weight_decay=settings.weight_decay)
    rows: list[dict[str, float]] = []
    start = time.perf_counter()
    batch = min(settings.batch, len(images))
    with progress_bar(total=settings.steps, desc="training encoder", unit="step", disable=not progress) as bar:
        for step in range(settings.steps):
            encoder.train()
            for h in heads:
                h.train()
            idx = rng.choice(len(images), size=batch, replace=False)
            a, b = view_pairs(images[idx], rng)
            for group in opt.param_groups:
                group["lr"] = learning_rate(step, settings)
            sa, sb = encoder.streams(torch.from_numpy(a)), encoder.streams(torch.from_numpy(b))
            loss = sum(nt_xent(h(x), h(y), settings.temperature) for h, x, y in zip(heads, sa, sb, strict=True))
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            row = {"step": step + 1, "seconds": time.perf_counter() - start, "loss": float(loss.detach())}
            if evaluate is not None and ((every and (step + 1) % every == 0) or step + 1 == settings.steps):
                encoder.eval()
                with torch.no_grad():
                    row.update(evaluate(encoder, step + 1))
            rows.append(row)
            bar.set_postfix(loss=f"{float(loss.detach()):.3f}")
            bar.update(1)
    encoder.eval()
    return encoder, pd.DataFrame(rows)
