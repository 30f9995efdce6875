"""Table 5.2's Fig. 5.3 scene file and Table 6.3 from the fruit traces."""

from __future__ import annotations

import pandas as pd
import pytest

from itl.experiments.protocols.thesis_example import fig_5_3_labels, fig_5_3_scene, probe_stream
from itl.experiments.thesis.chapter6 import table_6_3_fruit
from itl.interaction.scenes import world_factory

TARGET = ("green", "cube", "starry")


def test_fig_5_3_scene_holds_what_the_text_states() -> None:
    labels = fig_5_3_labels()
    scene = fig_5_3_scene()
    assert scene["instruction"] == "Show me the two starry green cubes." and scene["stated"] and scene["guessed"]
    assert labels.count(TARGET) == 2  # exactly two starry green cubes
    others = [lab for lab in labels if lab != TARGET]
    assert any(lab[2] != "starry" for lab in others)  # π_mix2's "No": an object that is not starry
    assert any(lab[1] == "cube" for lab in others)  # π_base's wrong pair of cubes is possible
    assert 6 <= len(labels) <= 8  # the blocks scenes' range (the count itself is guessed)


def test_the_probe_plays_on_the_fig_5_3_scene() -> None:
    stream = probe_stream(world_factory("synthetic"), seed=0, run=0, index=60, scene_id=10_000,
                          labels=fig_5_3_labels())
    task, world = stream.tasks[0], stream.worlds[10_000]
    assert task.text == "Show me the two starry green cubes." and len(task.satisfiers) == 2
    assert len(world.model.objects) == len(fig_5_3_labels())
    seeded = probe_stream(world_factory("synthetic"), seed=0, run=0, index=60, scene_id=10_000)
    assert len(seeded.worlds[10_000].model.objects) == 7 and len(seeded.tasks[0].satisfiers) == 2


def turns_frame() -> pd.DataFrame:
    rows = []
    for agent, task, lines in (
            ("corr", 0, [("teacher", "Put the two granny smiths inside the basket.", 0.0),
                         ("learner", "(picks up o4)", 0.0), ("teacher", "No. This is a russet object.", -1.0),
                         ("teacher", "You have executed the task correctly.", 1.0)]),
            ("corr", 1, [("teacher", "Put the two granny smiths inside the basket.", 0.0),
                         ("teacher", "You have executed the task correctly.", 1.0)]),
            ("sem", 0, [("teacher", "Put the two granny smiths inside the basket.", 0.0),
                        ("learner", "Before that, show me the two granny smiths.", 0.0),
                        ("teacher", "Here it is. (points to o1, o2)", -1.0),
                        ("teacher", "You have executed the task correctly.", 1.0)]),
            ("sem", 2, [("teacher", "not shown: a third environment", 0.0)])):
        rows += [{"run": 0, "agent": agent, "task": task, "turn": i, "speaker": s, "utterance": u, "reward": r}
                 for i, (s, u, r) in enumerate(lines)]
    rows.append({"run": 1, "agent": "sem", "task": 0, "turn": 0, "speaker": "teacher", "utterance": "other run",
                 "reward": 0.0})
    return pd.DataFrame(rows)


def test_table_6_3_is_two_consecutive_fruit_environments_per_agent() -> None:
    text = table_6_3_fruit(turns_frame())
    blocks = [b for b in text.split("\n\n") if b.startswith("π_")]
    assert [b.splitlines()[0].split(" (")[0] for b in blocks] == [
        "π_corr, environment 1", "π_corr, environment 2", "π_sem, environment 1", "π_sem, environment 2"]
    assert "(rewards [-1] [1], net +0)" in blocks[0] and "(rewards [1], net +1)" in blocks[1]
    assert "  T: Here it is. (points to o1, o2)  [-1]" in blocks[2].splitlines()
    assert "other run" not in text and "third environment" not in text


@pytest.mark.parametrize("tasks", [(0, 1), (1, 2)])
def test_table_6_3_environments_follow_the_tasks(tasks) -> None:
    text = table_6_3_fruit(turns_frame(), tasks=tasks)
    assert f"environment {tasks[1] + 1}" in text and f"its tasks {tasks[0]}, {tasks[1]}" in text


RESULTS = __import__("pathlib").Path(__file__).resolve().parent.parent / "docs" / "results"


@pytest.mark.skipif(not (RESULTS / "chapter6/fruit/code/turns.csv").is_file(), reason="no committed results")
def test_chapter_6_tables_rebuilt_from_the_committed_csvs(tmp_path) -> None:
    """rescore_tables rebuilds a fruit folder's Tables 6.3 and 6.4 from its results.csv and turns.csv alone."""
    import shutil

    from itl.experiments.protocols.fruit import FruitConfig
    from itl.experiments.protocols.rearrangement import RearrangementConfig
    from itl.experiments.thesis import chapter6

    src = RESULTS / "chapter6/fruit/code"
    dst = tmp_path / "fruit" / "code"
    dst.mkdir(parents=True)
    for name in ("results.csv", "turns.csv"):
        shutil.copyfile(src / name, dst / name)
    runs = [r for r in chapter6.default_plan() if r.folder == "fruit/code"]
    assert chapter6.rescore_tables(runs, RearrangementConfig(), FruitConfig(), tmp_path) == ["fruit/code"]
    assert (dst / "table_6_3.txt").read_text() == (src / "table_6_3.txt").read_text()
    pd.testing.assert_frame_equal(pd.read_csv(dst / "table_6_4.csv"), pd.read_csv(src / "table_6_4.csv"),
                                  rtol=1e-9, atol=1e-12)


def test_the_probe_over_two_workers_writes_what_one_writes(tmp_path) -> None:
    """``itl reproduce table-5.2 --workers 2`` spreads the runs over spawned processes; every file is the same."""
    from itl.experiments.thesis import table_5_2

    cfg = table_5_2.config(runs=2, scenes="synthetic", tasks=2)
    one = table_5_2.reproduce(tmp_path / "one", cfg)
    two = table_5_2.reproduce(tmp_path / "two", cfg, workers=2)
    pd.testing.assert_frame_equal(one, two)
    assert sorted(one["run"].unique()) == [0, 1]
    for name in ("table_5_2.txt", "table_5_2_results.csv", "table_5_2_turns.csv", "scene.json"):
        a, b = (tmp_path / "one" / name).read_bytes(), (tmp_path / "two" / name).read_bytes()
        assert a == b, name  # exact: same machine, same arithmetic: the contract's byte-identity
