"""The reading ``f1``: F1 of the prediction at a task's first decision, of the last pointing or plan, or the
mean over its decisions — on hand-made scenes whose predictions are worked out by hand."""

from __future__ import annotations

import numpy as np
import pytest

from itl.cli import main
from itl.dialogue.costs import Costs
from itl.errors import ItlError
from itl.experiments.protocols.base import reading_text
from itl.experiments.protocols.dialogue import DialogueConfig, run_agent
from itl.experiments.protocols.fruit import FruitConfig
from itl.experiments.protocols.rearrangement import AgentRunner, RearrangementConfig
from itl.experiments.protocols.resolution import ResolutionConfig, make_stream
from itl.interaction import Agent, SimulatedTeacher, Stream, World
from itl.interaction.env import make_env
from itl.interaction.rollout import Episode
from itl.interaction.scoring import F1_READINGS, reference_f1, task_f1
from itl.interaction.tasks import RearrangementTask, ReferenceTask
from itl.interaction.world import relations_from_boxes
from itl.language.messages import PointAnswer
from itl.language.parser import parse_refexpr
from itl.logic.model import Model

# Every object looks the same (one embedding), so each word's grounded weight is the same for every object:
# the learner can tell objects apart only by what Δ says, its probabilities follow from symmetry, and among
# equally probable models its MAP model is the tie rule's — the lexicographically smallest (false < true,
# objects in scene order, each object's atoms in vocabulary order).


def _world(labels: dict[str, set[str]], boxes: dict[str, tuple]) -> World:
    objects = tuple(boxes)
    model = Model(objects, {p: frozenset(v) for p, v in labels.items()}, relations_from_boxes(objects, boxes))
    return World(0, model, np.ones((len(objects), 4)), bboxes=boxes)


def _show_me_stream() -> Stream:
    """o1 blue cube, o2 red cube, o3 green cylinder; "Show me the one red cube." twice in the scene."""
    world = _world({"blue": {"o1"}, "red": {"o2"}, "cube": {"o1", "o2"}, "green": {"o3"}, "cylinder": {"o3"}},
                   {"o1": (0, 0, 10, 10), "o2": (20, 0, 30, 10), "o3": (40, 0, 50, 10)})
    ref = parse_refexpr("the one red cube")
    return Stream({0: world}, [ReferenceTask(i, 0, ref, "Show me the one red cube.", frozenset({"o2"}))
                               for i in range(2)])


@pytest.mark.parametrize("reading, f1, mean_f1", [("first", [0.0, 1.0], [0.0, 0.5]),
                                                  ("final", [1.0, 1.0], [1.0, 1.0]),
                                                  ("mean", [0.5, 1.0], [0.5, 0.75])])
def test_dialogue_rows_score_the_reading_of_f1(reading, f1, mean_f1) -> None:
    """Task 0: after Φ(t) each object is the one red cube with probability 1/3 and the tie rule's MAP model
    makes it o3 (o1's and o2's atoms false), so the learner would point at o3 (F1 0); with θ = [0, 1] and free
    questions, asking (Q 0) beats acting (Q 2·1/3 − 1), the teacher shows o2, and the learner points at o2
    (Q 1; F1 1).  Task 1, same scene: o2 at once (F1 1)."""
    config = DialogueConfig(agents=("sem",), c_point=0.0, c_ref=0.0, theta="thesis", f1=reading)
    rows, turns, trace = run_agent(config, 0, "sem", [0.0, 1.0], _show_me_stream())
    assert [r["f1"] for r in rows] == f1 and [r["mean_f1"] for r in rows] == pytest.approx(mean_f1, abs=1e-15)
    assert [r["predicted"] for r in rows] == ["o2", "o2"]  # the final pointing, under every reading
    assert [(t["task"], t["kind"]) for t in turns] == [(0, "exploration"), (0, "act"), (1, "act")]
    assert (f"f1={reading}" in trace[0]) == (reading != "final")


def test_dialogue_agent_records_the_pointing_the_policy_saw() -> None:
    config = DialogueConfig(agents=("sem",), c_point=0.0, c_ref=0.0, theta="thesis")
    stream = _show_me_stream()
    from itl.experiments.protocols.dialogue import _env, make_agent

    agent, env = make_agent(config, 0, "sem", [0.0, 1.0]), _env(config, stream)
    turns = Episode(agent, env).play(seed=0)
    assert agent.predictions == [frozenset({"o3"}), frozenset({"o2"})]
    assert turns[0].decision.candidates[0].action.message == PointAnswer(pointing=("o3",))  # the act as it was weighed
    assert isinstance(turns[-1].said, PointAnswer) and turns[-1].said.pointing == ("o2",)


def _move_stream() -> Stream:
    """o1 red cube left of o2 blue: "Move the one red cube to the right of the one blue object."."""
    world = _world({"red": {"o1"}, "cube": {"o1"}, "blue": {"o2"}}, {"o1": (0, 0, 10, 10), "o2": (20, 0, 30, 10)})
    task = RearrangementTask.make(0, 0, parse_refexpr("the one red cube"), "right", parse_refexpr("the one blue object"))
    return Stream({0: world}, [task])


def _move_row(reading: str, questions: str) -> tuple[dict, Agent]:
    config = RearrangementConfig(agents=("sem",), questions=questions, f1=reading)
    runner = AgentRunner(config, 0, "sem", _move_stream(), Costs(0.1, 0.1))
    runner.play_next()
    return runner.finish()[0], runner.agent


WRONG, RIGHT = (frozenset({"o2"}), frozenset({"o1"})), (frozenset({"o1"}), frozenset({"o2"}))


@pytest.mark.parametrize("reading, f1", [("first", 0.0), ("final", 1.0), ("mean", 0.5)])
def test_move_task_first_plan_vs_last_plan_after_a_correction(reading, f1) -> None:
    """Φ(t) (one red cube, one blue object, disjoint) leaves two ways to cast o1 and o2; in vocabulary order
    (red, cube, blue) the tie rule's MAP model makes o1 blue and o2 the red cube: the first plan has both
    referents wrong (F1 0; o2 is already right of o1, so the learner just finishes), the teacher points at
    o1 ("No. This is a red cube."), ζ forces o1 the red cube and o2 blue, and the second plan is right (F1 1)."""
    row, agent = _move_row(reading, "never")
    assert agent.predictions == [WRONG, RIGHT]
    assert (row["attempts"], row["plans"], row["correct"]) == (1, 2, 1)
    assert (row["predicted_direct"], row["predicted_landmarks"], row["f1"]) == ("o1", "o2", f1)


@pytest.mark.parametrize("reading, f1", [("first", 0.0), ("final", 1.0), ("mean", 2 / 3)])
def test_move_task_decisions_with_questions_record_the_plan_weighed(reading, f1) -> None:
    """The fixed policy decides three times before acting: the first plan is the wrong one; the answer to
    "show me the one red cube" (o1) forces o2 blue, so the plans after it (when asking r_indirect, and when
    acting) are right."""
    row, agent = _move_row(reading, "fixed")
    assert agent.predictions == [WRONG, RIGHT, RIGHT]
    assert (row["attempts"], row["questions"], row["correct"]) == (0, 2, 1)
    assert row["f1"] == pytest.approx(f1, abs=1e-15)


def test_chapter_4_decides_once_so_first_is_final() -> None:
    """Reference resolution: one prediction per task, the pointing the environment scored; no f1 field."""
    stream = make_stream(ResolutionConfig(tasks=6, objects=(4, 5), scenes="synthetic", seed=3), 0)
    agent = Agent.make("sem")
    env = make_env(stream, SimulatedTeacher())
    for _ in stream.tasks:
        episode = Episode(agent, env)
        (turn,) = episode.play()
        task = episode.task
        assert agent.predictions == [frozenset(turn.said.pointing)]
        for reading in F1_READINGS:
            f1 = task_f1(reading, turn.info["f1"], agent.predictions,
                         lambda p, t=task: reference_f1(t.ref, p, t.satisfiers, t.a_referent))
            assert f1 == turn.info["f1"]
    assert "f1" not in ResolutionConfig.__dataclass_fields__
    assert "f1" not in ResolutionConfig().reading()


@pytest.mark.parametrize("config", [DialogueConfig, RearrangementConfig, FruitConfig])
def test_the_reading_defaults_to_first_and_is_recorded_only_away_from_final(config) -> None:
    assert config().f1 == "first" and config().reading()["f1"] == "first"
    assert "f1" not in config(f1="final").reading() and "f1=mean," in reading_text(config(f1="mean"))
    old = config().to_dict()
    del old["f1"]  # a results folder from before the reading: F1 of the last pointing or plan then
    assert config.from_dict(old) == config(f1="final")
    with pytest.raises(ItlError, match="f1 'last' is not one of first, final, mean"):
        config(f1="last")


def test_cli_f1_option(tmp_path, capsys) -> None:
    from itl.cli import build_parser

    assert build_parser().parse_args(["experiment", "fruit", "--out", "x", "--f1", "first"]).f1 == "first"
    assert build_parser().parse_args(["experiment", "dialogue", "--out", "x"]).f1 is None  # the config's default
    code = main(["experiment", "resolution", "--f1", "first", "--scenes", "synthetic", "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert code == 1 and err.count("\n") == 1 and "first = final" in err


def test_task_f1_by_hand() -> None:
    scores = {"a": 0.0, "b": 1.0, "c": 0.5}
    assert [task_f1(r, 0.25, ["a", "b", "c"], scores.__getitem__) for r in F1_READINGS] == [0.0, 0.25, 0.5]  # exact: 0 and 1/4 passed through, and the mean of 0, 1, 1/2
    assert [task_f1(r, 0.25, [], scores.__getitem__) for r in F1_READINGS] == [0.25] * 3  # no decision: final
    with pytest.raises(ItlError, match="f1 must be one of first, final, mean, not 'last'"):
        task_f1("last", 0.25, ["a"], scores.__getitem__)
