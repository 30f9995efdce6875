"""Relational tasks (issue 17): PPs with their own quantifier refer in the ground truth, the teacher
points at the head's objects, π_head stores the head-only analysis, and P = 0 changes nothing."""

from dataclasses import replace

import numpy as np
import pytest

from itl.analysis.head import head_only
from itl.analysis.reference import xi_sem
from itl.analysis.task import task_theory
from itl.errors import InconsistentEvidence, ItlError
from itl.experiments.protocols.resolution import ResolutionConfig, make_stream
from itl.experiments.run.sweeps import parse_sweep
from itl.interaction.agent import Agent
from itl.interaction.env import make_env
from itl.interaction.ground_truth import GroundTruth
from itl.interaction.scenes import synthetic_world
from itl.interaction.tasks import ReferenceTask, Stream, sample_refexpr, sample_task
from itl.interaction.world import World
from itl.language.description import Description
from itl.language.messages import NoHereItIs, PointAnswer, ShowMe, render
from itl.language.parser import parse_refexpr
from itl.logic.model import Model
from itl.logic.propositional import condition


def _holds(kind: str, n: int | None, restrictor: frozenset, body: frozenset) -> bool:
    """The quantifiers the sampler uses, straight from the truth-condition column (docs/method.md, Semantics)."""
    both = restrictor & body
    if kind == "a":
        return len(both) >= 1
    if kind == "every":
        return both == restrictor and len(restrictor) >= 1
    assert kind == "the"
    return len(both) == n and len(restrictor) == n


def _head_referent(d: Description, model: Model) -> frozenset[str]:
    """The objects the whole expression designates, computed set-theoretically from its parts."""
    def sat(symbols):
        return frozenset(o for o in model.objects if all(o in model.unary.get(s, ()) for s in symbols if s != "object"))

    landmarks = sat(d.landmark.symbols)
    rel = model.binary.get(d.relation, frozenset())
    lq = d.landmark.quantifier
    return frozenset(x for x in sat(d.symbols)
                     if _holds(lq.kind, lq.n, landmarks, frozenset(y for y in model.objects if (x, y) in rel)))


def _tasks(relational: float, scenes: int = 40, seed: int = 0) -> list[tuple[World, ReferenceTask]]:
    rng = np.random.default_rng(seed)
    out = []
    for s in range(scenes):
        world = synthetic_world(s, 1000 + s, int(rng.integers(4, 9)))
        out += [(world, sample_task(world, 2 * s + i, rng, 0.7, relational=relational)) for i in range(2)]
    return out


def test_relational_tasks_refer_and_the_teacher_points_at_the_heads_objects():
    informative = landmark_quantifiers = 0
    kinds = set()
    for world, task in _tasks(1.0):
        d = Description.from_refexpr(task.ref)
        assert d.relation is not None, task.text  # P = 1: every expression carries a PP
        assert parse_refexpr(task.text.removeprefix("Show me ").removesuffix(".")) == task.ref
        heads = _head_referent(d, world.model)
        q = d.quantifier
        assert heads and (q.kind != "the" or len(heads) == q.n), task.text  # refers in the ground truth
        assert task.satisfiers == heads
        oracle = GroundTruth(world.model)
        assert oracle.shown(task.ref, "set") == heads
        wrong = tuple(o for o in world.objects if o not in heads)[:1]
        feedback = oracle.feedback(task.ref, wrong, "set")
        assert isinstance(feedback, NoHereItIs) and frozenset(feedback.pointing) == heads
        assert oracle.is_correct(task.ref, oracle.ordered(heads), "set")
        head_sat = frozenset(o for o in world.objects if all(o in world.model.unary.get(s, ()) for s in d.symbols
                                                             if s != "object"))
        informative += heads < head_sat  # the PP excludes some head satisfiers
        landmark_quantifiers += d.landmark.quantifier.kind != "a"
        kinds.add((q.kind, d.landmark.quantifier.kind))
    assert informative >= 10 and landmark_quantifiers >= 10 and len(kinds) >= 6


def test_relational_probability_mixes_plain_and_relational_expressions():
    tasks = _tasks(0.5, scenes=60)
    with_pp = sum(Description.from_refexpr(t.ref).relation is not None for _, t in tasks)
    assert 40 <= with_pp <= 80  # 120 tasks at P = 0.5
    assert all(Description.from_refexpr(t.ref).relation is None for _, t in _tasks(0.0, scenes=20))


def test_relational_zero_draws_exactly_what_the_plain_sampler_draws():
    for seed in range(5):
        world = synthetic_world(0, seed, 7)
        a, b = np.random.default_rng(seed), np.random.default_rng(seed)
        for i in range(6):
            task = sample_task(world, i, a, 0.7, relational=0.0)
            assert task.ref == sample_refexpr(world, b, 0.7)
        assert a.bit_generator.state == b.bit_generator.state
    config = ResolutionConfig(runs=1, tasks=12, scenes="synthetic", seed=3)
    plain = make_stream(config, 0)
    assert make_stream(replace(config, relational=0.0), 0).tasks == plain.tasks
    assert make_stream(replace(config, relational=0.5), 0).tasks != plain.tasks


def test_relational_option_validated_and_sweepable():
    with pytest.raises(ItlError, match="relational"):
        ResolutionConfig(relational=1.5)
    with pytest.raises(ItlError, match="relational"):
        ResolutionConfig(relational=float("nan"))
    assert parse_sweep(ResolutionConfig, "relational=0,0.5") == ("relational", "relational", [0.0, 0.5])


def _play(agent: Agent, stream: Stream) -> list[tuple]:
    env = make_env(stream)
    stored = []
    for _ in stream.tasks:
        instruction, info = env.reset()
        before = len(agent.belief.delta) if agent.belief and not info["new_scene"] else 0
        agent.begin(instruction, info)
        said = agent.act()
        reply, _, _, _, step = env.step(said)
        agent.observe(said, reply, step)
        stored.append((info["task"], said, reply, agent.belief.delta[before:], _known(agent.belief)))
    return stored


def _known(belief):
    rel = belief.relations
    return lambda a: (a.key in rel) if len(a.args) == 2 else (True if a.pred == "object" else None)


def test_head_agent_stores_the_analysis_of_the_head_only_expression():
    config = ResolutionConfig(runs=1, tasks=16, scenes="synthetic", seed=1, relational=1.0)
    stream = make_stream(config, 0)
    head, sem = Agent.make("head"), Agent.make("sem")
    differ = 0
    for (task, said, reply, delta, known), (*_, sem_delta, sem_known) in zip(_play(head, stream), _play(sem, stream),
                                                                              strict=True):
        d = Description.from_refexpr(task.ref)
        short = Description(d.quantifier, d.symbols).to_refexpr()  # "the one red cube": the PP dropped
        assert head_only(task.ref) == short
        objects = stream.worlds[task.scene_id].objects
        designated = said.pointing if not isinstance(reply, NoHereItIs) else reply.pointing
        expected = [task_theory(short, objects), xi_sem(short, designated, objects)]
        assert [f for f, _ in delta] == [condition(f, known) for f in expected], task.text
        assert sem_delta[0][0] == condition(task_theory(task.ref, objects), sem_known)
        differ += sem_delta[0][0] != delta[0][0]
    assert differ >= 8
    assert head.rejected == 0  # this stream's misreadings never contradict (the next test makes one)


def _contradiction_world() -> World:
    # o1, o2 red cubes; only o1 is left of the dotted cylinder o3
    objects = ("o1", "o2", "o3")
    model = Model(objects, {"red": frozenset({"o1", "o2"}), "cube": frozenset({"o1", "o2"}),
                            "dotted": frozenset({"o3"}), "cylinder": frozenset({"o3"})},
                  {"left": frozenset({("o1", "o3")}), "right": frozenset({("o3", "o1")})})
    return World(0, model, np.array([[0.9, 0.1, 0.2], [0.8, 0.2, 0.3], [0.1, 0.3, 0.9]]))


def test_head_agent_skips_a_misreading_that_contradicts_its_belief():
    world = _contradiction_world()
    first = parse_refexpr("the one red cube to the left of every dotted cylinder")
    second = parse_refexpr("the two red cubes")
    tasks = [ReferenceTask(i, 0, r, render(ShowMe(r)), GroundTruth(world.model).satisfiers(r)) for i, r in
             enumerate((first, second))]
    assert tasks[0].satisfiers == {"o1"} and tasks[1].satisfiers == {"o1", "o2"}
    stream = Stream({0: world}, tasks)
    head = Agent.make("head")
    played = _play(head, stream)
    # "the one red cube" + o1: ¬(red ∧ cube)(o2), false in the scene; then "the two red cubes" contradicts
    assert head.rejected >= 1
    assert len(played[1][3]) < 2  # not both analyses of the second task were stored
    assert all(isinstance(p[1], PointAnswer) for p in played)
    sem = Agent.make("sem")
    _play(sem, stream)
    assert sem.rejected == 0 and sem.belief.con("red(o2)", "base") == 1.0  # exact: Δ entails red(o2): the engine's 1.0 (φ ∧ Δ is Δ)
    with pytest.raises(InconsistentEvidence):  # only the head-only agent tolerates a contradiction
        sem.store_task(parse_refexpr("the one red cube"))
