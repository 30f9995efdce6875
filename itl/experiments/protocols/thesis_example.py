"""The thesis's Table 5.2 task, "Show me the two starry green cubes.", as a probe after each run.

The evaluation streams are drawn at random and need not contain the thesis's own instruction, so each
agent plays it once more after its evaluation tasks, in the state those tasks left it in, on a scene of
its run that has exactly two starry green cubes.  The probe is not scored with the evaluation (its rows
go to their own tables), and it draws from no generator of the stream, so every other output is what
it would be without it.
"""

from __future__ import annotations

import numpy as np
from itl_sims.concepts import COLOURS, SHAPES, TEXTURES

from itl.errors import ItlError
from itl.interaction.scenes import Labels, WorldFactory
from itl.interaction.tasks import ReferenceTask, Stream
from itl.interaction.world import World
from itl.language.messages import ShowMe, render
from itl.language.parser import parse_refexpr
from itl.logic.semantics import candidates

THESIS_5_2_INSTRUCTION = "Show me the two starry green cubes."  # the thesis's Table 5.2, as our English renders it
TARGET = ("green", "cube", "starry")  # (colour, shape, texture) of the two blocks it refers to
PROBE_OBJECTS = 7  # the two targets and five other blocks (the protocol's scenes have 6-8)
PROBE_SALT = 52  # keys the probe's own generator: (seed, run, 52)


def probe_labels(seed: int, run: int, n_objects: int = PROBE_OBJECTS) -> Labels:
    """Two starry green cubes among ``n_objects`` blocks, the others drawn uniformly from every other
    (colour, shape, texture), in a seeded order."""
    rng = np.random.default_rng([seed, run, PROBE_SALT])
    others: Labels = []
    while len(others) < n_objects - 2:
        label = tuple(str(g[int(rng.integers(len(g)))]) for g in (COLOURS, SHAPES, TEXTURES))
        if label != TARGET:
            others.append(label)  # type: ignore[arg-type]
    labels = [TARGET, TARGET, *others]
    order = rng.permutation(len(labels))
    return [labels[int(i)] for i in order]


FIG_5_3_SCENE = "fig_5_3_scene.json"  # in itl_kb: the Fig. 5.3 scene as the text states it, the rest guessed


def fig_5_3_scene() -> dict:
    """The scene file of the thesis's Fig. 5.3 (its ``stated`` and ``guessed`` lists say what is which)."""
    import json
    from importlib.resources import files

    return json.loads(files("itl_kb").joinpath(FIG_5_3_SCENE).read_text(encoding="utf-8"))


def fig_5_3_labels() -> Labels:
    """The Fig. 5.3 scene's objects as (colour, shape, texture) labels, checked against the vocabulary."""
    labels = [tuple(o) for o in fig_5_3_scene()["objects"]]
    for label in labels:
        if len(label) != 3 or any(v not in g for v, g in zip(label, (COLOURS, SHAPES, TEXTURES), strict=True)):
            raise ItlError(f"{FIG_5_3_SCENE}: {list(label)} is not a (colour, shape, texture) of the blocks domain")
    return labels  # type: ignore[return-value]


def probe_stream(factory: WorldFactory, seed: int, run: int, index: int, scene_id: int,
                 a_referent: str = "set", labels: Labels | None = None) -> Stream:
    """The probe's one scene and task (task ``index``, scene ``scene_id``: after the evaluation's); ``labels``
    the scene's objects (default: :func:`probe_labels`; :func:`fig_5_3_labels` the thesis's Fig. 5.3 scene)."""
    labels = probe_labels(seed, run) if labels is None else labels
    world_seed = int(np.random.default_rng([seed, run, PROBE_SALT, 1]).integers(2**31 - 1))
    world: World = factory(scene_id, world_seed, len(labels), labels=labels)
    ref = parse_refexpr(THESIS_5_2_INSTRUCTION.removeprefix("Show me ").removesuffix("."))
    text = render(ShowMe(ref))
    if text != THESIS_5_2_INSTRUCTION:
        raise ItlError(f"the Table 5.2 probe renders as {text!r}")
    task = ReferenceTask(index, scene_id, ref, text, candidates(ref, world.model), a_referent)
    if len(task.satisfiers) != 2:
        raise ItlError(f"the Table 5.2 probe scene has {len(task.satisfiers)} starry green cubes")
    return Stream({scene_id: world}, [task])
