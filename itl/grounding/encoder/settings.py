"""What a training run depends on besides its images: torch-free, so that ``itl --help`` and ``itl infer`` do
not import torch to show the defaults."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class TrainingSettings:
    """What a run depends on besides its images (recorded in the weights file and the model card)."""

    steps: int = 1500
    batch: int = 256
    lr: float = 2e-3
    weight_decay: float = 1e-5
    temperature: float = 0.2
    warmup: int = 50
    seed: int = 0
