"""The encoder's weights file: one ``torch.save`` of the architecture, the state and the run's settings,
loaded with ``weights_only=True`` (no pickled code runs), checked before use."""

from __future__ import annotations

import hashlib
import warnings
from pathlib import Path
from typing import Any

import torch

from itl.grounding.encoder.network import DIM, Encoder, Whitening

SHIPPED = Path(__file__).with_name("weights.pt")
FORMAT = "itl-encoder"


class WeightsError(ValueError):
    """A weights file that is missing, unreadable, of another format or of another dimension."""


def save_weights(path: str | Path, encoder: Encoder, whitening: Whitening, meta: dict[str, Any]) -> Path:
    """Write ``encoder`` (its widths, strides and state), its whitening and ``meta`` (settings, data, seeds)."""
    path = Path(path)
    stages = [*encoder.luma, *encoder.chroma]
    strides = tuple(int(stage[0].stride[0]) for stage in stages)
    widths = tuple(int(stage[0].out_channels) for stage in stages)
    state = {k: v.detach().clone() for k, v in encoder.state_dict().items()}
    white = {k: v.detach().clone() for k, v in whitening.state_dict().items()}
    torch.save({"format": FORMAT, "dim": encoder.dim, "widths": widths, "strides": strides, "state": state,
                "whitening": white, "meta": meta}, path)
    return path


def load_weights(path: str | Path, dim: int = DIM) -> tuple[Encoder, Whitening, dict[str, Any]]:
    """The encoder stored in ``path`` (eval mode, float64), its whitening and its meta; one-line errors name
    the file."""
    path = Path(path)
    if path.is_dir():
        path = path / SHIPPED.name
    if not path.is_file():
        raise WeightsError(f"{path}: no such encoder weights file")
    try:
        with warnings.catch_warnings():  # a foreign file's pickle protocol warns before it fails
            warnings.simplefilter("ignore")
            blob = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises many types for a truncated or foreign file
        raise WeightsError(f"{path}: not a readable encoder weights file ({type(exc).__name__})") from None
    if not isinstance(blob, dict) or blob.get("format") != FORMAT:
        raise WeightsError(f"{path}: not an itl encoder weights file (written by `itl train encoder`)")
    if blob.get("dim") != dim:
        raise WeightsError(f"{path}: an encoder of dimension {blob.get('dim')}, expected {dim}")
    try:
        encoder = Encoder(tuple(blob["widths"]), tuple(blob["strides"]))
        encoder.load_state_dict(blob["state"])
        whitening = Whitening(encoder.dim)
        whitening.load_state_dict(blob["whitening"])
    except (KeyError, RuntimeError, ValueError, TypeError) as exc:
        raise WeightsError(f"{path}: the weights do not fit the architecture they name ({type(exc).__name__})") from None
    return encoder.double().eval(), whitening.eval(), dict(blob.get("meta", {}))


def sha256(path: str | Path) -> str:
    """The file's SHA-256 (hex), as the model card names it."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
