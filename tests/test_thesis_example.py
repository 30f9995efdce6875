"""The thesis's Table 5.2 task, played by every agent after its evaluation (itl.experiments.protocols.thesis_example)."""

from __future__ import annotations

import pandas as pd
from hypothesis import given, settings
from hypothesis import strategies as st

from itl.experiments.protocols.dialogue import DialogueConfig
from itl.experiments.protocols.thesis_example import (
    TARGET,
    THESIS_5_2_INSTRUCTION,
    probe_labels,
    probe_stream,
)
from itl.experiments.run.runner import run_experiment
from itl.interaction.scenes import synthetic_world


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), run=st.integers(0, 20), n=st.integers(2, 9))
def test_exactly_two_targets_seeded(seed, run, n) -> None:
    labels = probe_labels(seed, run, n)
    assert len(labels) == n and labels.count(TARGET) == 2
    assert probe_labels(seed, run, n) == labels


def test_the_synthetic_probe_scene_has_the_labels_and_the_task_its_two_referents() -> None:
    stream = probe_stream(synthetic_world, 3, 1, index=60, scene_id=10_000)
    (task,), world = stream.tasks, stream.worlds[10_000]
    assert task.text == THESIS_5_2_INSTRUCTION and (task.index, task.scene_id) == (60, 10_000)
    labels = probe_labels(3, 1)
    targets = {o for o, lab in zip(world.objects, labels, strict=True) if lab == TARGET}
    assert task.satisfiers == targets and len(targets) == 2
    for o, (colour, shape, texture) in zip(world.objects, labels, strict=True):
        assert all(o in world.model.unary[p] for p in (colour, shape, texture))


def test_the_simulated_probe_scene_renders_the_labels() -> None:
    from itl.interaction.scenes import simulated_world_factory

    stream = probe_stream(simulated_world_factory(), 0, 0, index=60, scene_id=10_000)
    assert len(stream.tasks[0].satisfiers) == 2 and len(stream.worlds[10_000].objects) == len(probe_labels(0, 0))


def test_every_agent_plays_it_once_per_run_apart_from_the_scores(tmp_path) -> None:
    cfg = DialogueConfig(runs=2, tasks=3, train_tasks=2, scenes="synthetic", objects=(4, 5), seed=5,
                         agents=("sem", "base"))
    results = run_experiment(cfg, tmp_path / "a", progress=False)
    probe = pd.read_csv(tmp_path / "a" / "table_5_2_results.csv", keep_default_na=False)
    assert sorted(zip(probe["run"], probe["agent"], strict=True)) == [(0, "base"), (0, "sem"), (1, "base"), (1, "sem")]
    assert set(probe["instruction"]) == {THESIS_5_2_INSTRUCTION} and set(probe["task"]) == {3}
    assert set(results["task"]) == {0, 1, 2}  # not among the evaluation's rows
    turns = pd.read_csv(tmp_path / "a" / "table_5_2_turns.csv", keep_default_na=False)
    assert set(turns["task"]) == {3} and (turns.groupby(["run", "agent"]).size() >= 1).all()
    text = (tmp_path / "a" / "table_5_2_thesis.txt").read_text()
    assert text.count(f"T: {THESIS_5_2_INSTRUCTION}") == 2 and "π_sem:" in text and "π_base:" in text

