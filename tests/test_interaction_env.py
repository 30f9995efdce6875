"""The conversation environment's contract (reset / step, termination, reward) and the agents' switches."""

import dataclasses

import numpy as np
import pytest

from itl.errors import ItlError
from itl.experiments.protocols.resolution import ResolutionConfig, make_stream
from itl.interaction import (
    PRESETS,
    Agent,
    GroundTruth,
    Pick,
    Place,
    RearrangementTask,
    SimulatedTeacher,
    Stream,
    Teacher,
    World,
    agent_spec,
)
from itl.interaction.env import make_env
from itl.interaction.scoring import reference_f1
from itl.interaction.world import relations_from_boxes
from itl.language.messages import (
    Answer,
    ClarificationQuestion,
    Correct,
    ExplorationQuestion,
    Finished,
    NoHereItIs,
    PointAnswer,
    ShowMe,
    Shown,
    TaskCorrect,
    ThisIs,
)
from itl.language.parser import parse_refexpr
from itl.logic.model import Model

CFG = ResolutionConfig(runs=1, tasks=6, tasks_per_scene=2, objects=(4, 5), scenes="synthetic", seed=3)


def test_reset_step_termination_and_reward():
    stream = make_stream(CFG, 0)
    env = make_env(stream, SimulatedTeacher())
    scenes = []
    for task in stream.tasks:
        instruction, info = env.reset()
        assert instruction == ShowMe(task.ref) and info["task"] is task
        assert info["percept"].objects == stream.worlds[task.scene_id].objects
        scenes.append(info["new_scene"])
        oracle = GroundTruth(stream.worlds[task.scene_id].model)
        truth = oracle.shown(task.ref, task.a_referent)
        wrong = tuple(o for o in info["percept"].objects if o not in truth)[:1] or truth
        for pointing, expect in ((tuple(sorted(truth)), 1.0), (wrong, -1.0 if set(wrong) != set(truth) else 1.0)):
            env.reset(options={"task": task.index})
            reply, reward, terminated, truncated, step = env.step(PointAnswer(pointing=pointing))
            assert terminated and not truncated and reward == expect
            assert isinstance(reply, Correct) == (expect > 0) and isinstance(reply, Correct | NoHereItIs)
            assert step["correct"] == (expect > 0)
            assert step["f1"] == reference_f1(task.ref, pointing, oracle.satisfiers(task.ref), task.a_referent)
            with pytest.raises(RuntimeError, match="episode is over"):
                env.step(PointAnswer(pointing=pointing))
    assert scenes == [True, False] * 3  # two tasks per scene; options={"task"} does not reset the scene twice
    with pytest.raises(IndexError):
        env.reset(options={"task": len(stream.tasks)})


def test_questions_cost_and_do_not_terminate():
    stream = make_stream(CFG, 0)
    env = make_env(stream)
    _, info = env.reset()
    task, world = info["task"], stream.worlds[info["task"].scene_id]
    sat = GroundTruth(world.model).satisfiers(task.ref)
    o = world.objects[0]
    reply, reward, terminated, truncated, _ = env.step(ClarificationQuestion(task.ref, pointing=(o,)))
    assert reply == Answer(yes=o in sat) and not terminated and not truncated
    n_sym = len({a.pred for a in task.ref.rstr.atoms() if a.pred != "object"})
    assert reward == pytest.approx(-(0.1 * 1 + 0.1 * n_sym))
    reply, reward, terminated, _, _ = env.step(ExplorationQuestion(parse_refexpr("every object")))
    assert isinstance(reply, Shown) and reply.pointing == world.objects and not terminated
    assert reward == pytest.approx(-0.1 * len(world.objects))


class ScriptedTeacher:
    """A stand-in for a human: says the task, answers every act with "Correct."."""

    def begin(self, world, task, *, seed=None):
        return task.instruction

    def respond(self, message):
        return Correct()


def test_any_teacher_protocol_plugs_in():
    assert isinstance(ScriptedTeacher(), Teacher) and isinstance(SimulatedTeacher(), Teacher)
    stream = make_stream(CFG, 0)
    env = make_env(stream, ScriptedTeacher())
    env.reset()
    _, reward, terminated, _, _ = env.step(PointAnswer(pointing=("o1",)))
    assert reward == 1.0 and terminated  # exact: rewards are ±1
    with pytest.raises(TypeError, match="Teacher protocol"):
        make_env(stream, object())


def _blocks():
    objects = ("o1", "o2", "o3", "o4")
    boxes = {o: (i * 100 + 10, 10, i * 100 + 70, 70) for i, o in enumerate(objects)}
    unary = {"red": frozenset({"o1", "o4"}), "cube": frozenset({"o1", "o2", "o3", "o4"}),
             "blue": frozenset({"o2"}), "dotted": frozenset({"o3"})}
    return World(0, Model(objects, unary, relations_from_boxes(objects, boxes)), np.eye(4), bboxes=boxes)


def test_rearrangement_monitoring_corrections_undo_and_success():
    world = _blocks()
    task = RearrangementTask.make(0, 0, parse_refexpr("every red cube"), "behind", parse_refexpr("the one blue cube"))
    env = make_env(Stream({0: world}, [task]), max_attempts=4)
    instruction, _ = env.reset()
    assert instruction == task.instruction
    before = world.relation_atoms()
    reply, reward, terminated, truncated, _ = env.step(Pick("o3"))  # not a red cube
    assert reply == ThisIs(parse_refexpr("a dotted cube"), pointing=("o3",)) and reward == -1.0  # exact: rewards are ±1
    assert world.holding is None and world.relation_atoms() == before and not (terminated or truncated)
    assert env.step(Pick("o1"))[:2] == (None, 0.0)  # exact: silence earns the reward 0
    reply, reward, *_ = env.step(Place("behind", "o3"))  # wrong landmark: the move is undone
    assert reply.pointing == ("o3",) and reward == -1.0 and world.relation_atoms() == before  # exact: rewards are ±1
    env.step(Pick("o1"))
    assert env.step(Place("behind", "o2"))[0] is None
    reply, reward, terminated, _, _ = env.step(Finished())  # o4 is still to be moved
    assert reply == ThisIs(parse_refexpr("a red cube"), pointing=("o4",)) and reward == -1.0 and not terminated  # exact: rewards are ±1
    env.step(Pick("o4"))
    _, _, _, _, info = env.step(Place("behind", "o2"))
    assert {"behind(o1,o2)", "behind(o4,o2)"} <= set(info["percept"].relations)
    reply, reward, terminated, truncated, _ = env.step(Finished())
    assert isinstance(reply, TaskCorrect) and reward == 1.0 and terminated and not truncated  # exact: rewards are ±1


def test_perform_carries_a_move_out_before_the_teacher_is_asked():
    """perform() then step() (a person sees the move, then judges) = step() alone (the oracle judges)."""
    def run(performed: bool) -> list:
        world = _blocks()
        task = RearrangementTask.make(0, 0, parse_refexpr("every red cube"), "behind", parse_refexpr("the one blue cube"))
        env = make_env(Stream({0: world}, [task]), restore=False)
        env.reset()
        out = []
        for action in (Pick("o1"), Place("behind", "o3"), Pick("o1"), Place("behind", "o2")):
            if performed:
                seen = env.perform(action)["percept"].relations
                assert seen == tuple(world.relation_atoms())  # what the person sees is already the new world
            reply, reward, terminated, truncated, info = env.step(action)
            out.append((reply, reward, terminated, truncated, info["percept"].relations, world.holding))
        return out

    assert run(True) == run(False)


def test_attempts_are_bounded():
    world = _blocks()
    task = RearrangementTask.make(0, 0, parse_refexpr("every red cube"), "behind", parse_refexpr("the one blue cube"))
    env = make_env(Stream({0: world}, [task]), max_attempts=2)
    env.reset()
    assert env.step(Pick("o2"))[3] is False
    _, _, terminated, truncated, info = env.step(Pick("o3"))
    assert truncated and not terminated and info["attempts"] == 2


@pytest.mark.parametrize("name,grounding,decision,asks,coherence", [
    ("sem", "sem", "sem", True, True),
    ("base", "base", "base", True, True),
    ("mix1", "base", "sem", True, None),
    ("mix2", "sem", "base", True, None),
    ("corr", "corrections-only", None, False, True),
])
def test_presets_are_design_table_11(name, grounding, decision, asks, coherence):
    spec = agent_spec(name)
    assert spec is PRESETS[name] and spec.name == name
    assert (spec.grounding, spec.decision, spec.asks_questions, spec.correction_coherence) == (
        grounding, decision, asks, coherence)
    with pytest.raises(dataclasses.FrozenInstanceError):
        spec.grounding = "base"


def test_grounding_switch_decides_what_is_stored():
    objects = ("o1", "o2", "o3")
    world = World(0, Model(objects, {"red": frozenset({"o2"})}), np.eye(3))
    ref = parse_refexpr("the one red object")
    labels = {}
    for name in PRESETS:
        agent = Agent.make(name)
        agent.start_scene(world)
        agent.instruction = ShowMe(ref)  # the task the reply answers
        agent.observe(PointAnswer(pointing=("o1",)), NoHereItIs(pointing=("o2",)), {})
        labels[name] = agent.belief.labels()
    for name in ("sem", "mix2"):  # ξ_sem: o1, o3 are not red
        assert labels[name]["red(o1)"] == pytest.approx(0.0, abs=1e-12)
    for name in ("base", "mix1"):  # ξ_base: o2 is red, nothing about the others
        assert labels[name]["red(o2)"] == pytest.approx(1.0, abs=1e-12)
        assert labels[name]["red(o1)"] == pytest.approx(0.5, abs=1e-12)
    assert labels["corr"] == {}  # corrections only: the answer to "Show me" is not stored, nothing learnt
    with pytest.raises(ItlError, match="unknown agent"):
        agent_spec("robot")
