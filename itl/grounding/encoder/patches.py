"""Training images: object patches rendered by the simulator from scene seeds no experiment uses.

The loader reads each record's box and nothing else (no concept label, no object id, no kind): the boxes
stand for an object detector, the pixels inside them are all the encoder ever learns from.  Seeds start at
2^31: the experiments draw their scene seeds below 2^31 - 1 and the separability scenes are 100-139, and the
simulator keeps 32 bits of a seed, so the streams never meet."""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np

from itl.grounding.encoder.canvas import CANVAS, canvas

SEED_BASE = 2**31
DOMAINS = ("blocks", "fruit")


def training_seeds(domain: str, scenes: int) -> range:
    """The scene seeds of one domain's training images: disjoint from every experiment's and each other's."""
    if domain not in DOMAINS:
        raise ValueError(f"unknown domain {domain!r}; expected one of {', '.join(DOMAINS)}")
    start = SEED_BASE + DOMAINS.index(domain) * 2**30
    return range(start, start + scenes)


def patch_images(domain: str, scenes: int, tick: Callable[[], object] | None = None) -> Iterator[np.ndarray]:
    """Canvases (uint8 CANVAS x CANVAS x 3) of every object the scenes of ``domain`` show, scene by scene;
    ``tick`` is called after each scene (a progress bar's update)."""
    from itl_sims.env import TabletopEnv
    from itl_sims.perception import crop

    env = TabletopEnv(domain)
    try:
        for seed in training_seeds(domain, scenes):
            obs, _ = env.reset(seed=seed)
            for record in obs["objects"]:
                yield canvas(crop(obs["image"], record["bbox"]))
            if tick is not None:
                tick()
    finally:
        env.close()


def training_images(blocks_scenes: int, fruit_scenes: int, progress: bool = True) -> np.ndarray:
    """All training canvases as one uint8 array (n, CANVAS, CANVAS, 3): blocks scenes, then fruit scenes."""
    from itl.progress import progress_bar

    images: list[np.ndarray] = []
    with progress_bar(total=blocks_scenes + fruit_scenes, desc="rendering patches", unit="scene",
                      disable=not progress) as bar:
        for domain, scenes in (("blocks", blocks_scenes), ("fruit", fruit_scenes)):
            images.extend(patch_images(domain, scenes, tick=lambda: bar.update(1)))
    return np.stack(images) if images else np.zeros((0, CANVAS, CANVAS, 3), np.uint8)
