"""The model card of a training run (markdown) and its curve (loss and held-out separability by time)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd

from itl.grounding.encoder import canvas, network, views

FLOOR = 0.80  # nearest-prototype accuracy from 5 examples each concept group must reach (generic-encoder level)


def separability_columns(history: pd.DataFrame) -> list[str]:
    return [c for c in history.columns if c.startswith("sep_")]


def meets_floor(history: pd.DataFrame) -> bool:
    """Whether the last check has every group at or above the floor."""
    last = history.dropna(subset=separability_columns(history)).iloc[-1]
    return all(float(last[c]) >= FLOOR for c in separability_columns(history))


def curve_plot(history: pd.DataFrame, path: Path) -> Path:
    """Loss (left) and each group's held-out separability (right) against training time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from itl.figure_data import save_figure

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.6))
    minutes = history["seconds"] / 60
    left.plot(minutes, history["loss"], lw=0.8)
    left.set(xlabel="training time (min)", ylabel="NT-Xent loss", title="loss")
    checks = history.dropna(subset=separability_columns(history))
    for c in separability_columns(history):
        right.plot(checks["seconds"] / 60, checks[c], marker="o", ms=3, label=c.removeprefix("sep_"))
    right.axhline(FLOOR, color="grey", ls="--", lw=0.8, label=f"floor {FLOOR:.2f}")
    right.set(xlabel="training time (min)", ylabel="accuracy, 5 examples", ylim=(0, 1.02),
              title="held-out separability")
    right.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=120)
    plt.close(fig)
    return path


def _markdown(table: pd.DataFrame) -> str:
    """A pipe table (floats to 3 places) without the optional tabulate package."""
    def cell(v: object) -> str:
        return f"{v:.3f}" if isinstance(v, float) else str(v)

    rows = [" | ".join(map(str, table.columns)), " | ".join("---" for _ in table.columns)]
    rows += [" | ".join(cell(v) for v in r) for r in table.itertuples(index=False)]
    return "\n".join(f"| {r} |" for r in rows)


def model_card(meta: dict[str, Any], history: pd.DataFrame, sha: str) -> str:
    """The card: what the encoder saw, how it was trained, what it is invariant to, how well it separates."""
    s = meta["settings"]
    checks = history.dropna(subset=separability_columns(history))
    table = checks[["step", "seconds", *separability_columns(history)]].copy()
    table["seconds"] = [f"{v / 60:.1f}" for v in table["seconds"]]
    table = table.rename(columns={"seconds": "minutes", **{c: c.removeprefix("sep_") for c in separability_columns(history)}})
    verdict = (f"meets the floor of {FLOOR:.2f} in every group" if meets_floor(history) else
               f"does not meet the floor of {FLOOR:.2f} in every group, so `learned` is an option and the "
               "hand-crafted featurizer stays the default")
    return f"""# The learned encoder

`weights.pt`, SHA-256 `{sha}`.

A vision encoder trained **without labels** on object patches the simulator renders; the
featurizer `learned` (`get_featurizer("learned")`, `--featurizer learned`) loads it offline.

## Data
- {meta["blocks_scenes"]} blocks scenes and {meta["fruit_scenes"]} fruit scenes, seeds from 2^31 on (blocks) and
  2^31 + 2^30 on (fruit): the experiments draw their scene seeds below 2^31 - 1 and the held-out separability
  scenes are 100-139 (blocks) and 100-179 (fruit), so no scene is shared.
- {meta["images"]} images: every object of every scene (blocks, apples, the basket), cut by its box as at
  run time. The loader reads the boxes and nothing else of a scene: no concept label, object id or kind.
- Each patch is centred on a table-coloured square canvas as wide as its diagonal (the aspect ratio is kept and
  any rotation stays inside), stored at {canvas.CANVAS} px; the network reads {canvas.SIZE} px.

## Architecture
Two convolutional streams (3x3 convolutions, batch norm, ReLU), each pooled to its global average and global
maximum: luminance Y at {canvas.SIZE} px ({len(network.LUMA_WIDTHS)} stages, widths
{", ".join(map(str, network.LUMA_WIDTHS))}, strides {", ".join(map(str, network.LUMA_STRIDES))}) and chroma
Cb/Cr at {canvas.SIZE // network.CHROMA_POOL} px ({len(network.CHROMA_WIDTHS)} stages, widths
{", ".join(map(str, network.CHROMA_WIDTHS))}, strides {", ".join(map(str, network.CHROMA_STRIDES))}). Each
stream's vector is unit-normalised and weighted 1/√2; the two concatenated give d = {network.DIM}, as ViT-S/14.
Why two streams: a stream that sees no colour cannot tell instances apart by their exact shade. (In 200-step
pilots an RGB network learnt colour and pattern but no outline, shape 0.32-0.36; the streams alone gave 0.37 and
the whitening below 0.54: docs/perception.md.)
The embedding is then whitened with the statistics of {network.WHITENING_IMAGES} training images (ε =
{network.WHITENING_SHRINK:g} of the largest eigenvalue), so that a cosine between prototypes does not follow the
one factor that took most of the variance (the pattern on an object's top). Each stream has a 2-layer
projection head (to {network.PROJECTION}) used by the loss only. Inference in float64, one thread.

## Training
SimCLR (NT-Xent, temperature {s["temperature"]}, one loss per stream, summed): no teacher, no momentum encoder and no collapse to guard
against, which suits a short CPU run. AdamW, lr {s["lr"]} (warm-up {s["warmup"]} steps, then cosine), weight
decay {s["weight_decay"]}, {s["steps"]} steps of {s["batch"]} images (two views each), seed {s["seed"]},
{meta["threads"]} torch threads, torch {meta["torch"]}. Rendering took {meta["render_seconds"] / 60:.1f} min and
training {meta["train_seconds"] / 60:.1f} min on this machine. The run is deterministic for a seed and thread
count on one CPU; another CPU's rounding takes training elsewhere, which is why the weights ship as a file.

## Augmentations (what the encoder is made invariant to)
- rotation by any angle and mirror flips: an object's yaw is no concept;
- scale x{views.SCALE[0]}-{views.SCALE[1]} and a shift that keeps the object inside the view: size and place;
- brightness x{views.BRIGHTNESS[0]}-{views.BRIGHTNESS[1]}, contrast x{views.CONTRAST[0]}-{views.CONTRAST[1]},
  saturation x{views.SATURATION[0]}-{views.SATURATION[1]}: lighting and shade;
- hue ±{views.HUE_DEGREES:g}° only: hue is a concept (red against magenta, the apples' greens), and the usual
  hue jitter (±36°) would erase it; ±{views.HUE_DEGREES:g}° is below the spread inside a colour;
- blur σ up to {views.BLUR_SIGMA} px on half the views and pixel noise σ {views.NOISE}.
No crop cuts the object: the shape is a concept.

## Separability on the held-out scenes
Nearest prototype by cosine from 5 examples per class, mean over 10 draws (`itl bench separability` uses 20),
during training:

{_markdown(table)}

The last check {verdict} (the floor: what a strong generic encoder is expected to reach on clear renders; see
docs/perception.md).

![loss and separability](curve.png)
"""
