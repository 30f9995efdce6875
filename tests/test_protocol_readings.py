"""The chapter-4 readings (docs/method.md, Readings): `--a-referent set|member` and `--task-theory stored|hypothetical`.

Set-valued `a` is checked on hand-made scenes against precision/recall written out here; stored Φ(t)
against the brute-force Algorithm 1 of tests/test_belief_update.py (enumeration over every model), with
Φ(t) itself checked against the sentence's truth condition in every world; the readings' recording and
the refusal of a rerun with another reading go through the runner and the CLI.
"""

from __future__ import annotations

import itertools
import json
import random

import numpy as np
import pandas as pd
import pytest

from itl.analysis.reference import xi
from itl.analysis.task import task_sentence, task_theory
from itl.cli import main
from itl.errors import ItlError
from itl.experiments.protocols.resolution import ResolutionConfig, make_stream, run_agent
from itl.experiments.run.runner import run_experiment
from itl.interaction import Agent, GroundTruth, SimulatedTeacher, Stream, World
from itl.interaction.env import make_env
from itl.interaction.scoring import reference_f1
from itl.interaction.tasks import ReferenceTask
from itl.language.messages import Correct, NoHereItIs, PointAnswer, ShowMe, render
from itl.language.parser import parse_refexpr
from itl.logic.model import Model
from itl.logic.semantics import candidates, evaluate
from tests.test_belief_update import Reference, check_against, holds, map_model

OBJECTS = ("o1", "o2", "o3", "o4")
RED = frozenset({"o1", "o3"})
A_RED = parse_refexpr("a red object")


def _world() -> World:
    model = Model(OBJECTS, {"red": RED, "blue": frozenset({"o2", "o4"}), "cube": frozenset(OBJECTS)})
    x = np.array([[0.9, 0.1, 0.3], [0.1, 0.9, 0.3], [0.8, 0.2, 0.4], [0.2, 0.8, 0.2]])
    return World(0, model, x)


def _task(ref, a_referent: str) -> ReferenceTask:
    world = _world()
    return ReferenceTask(0, 0, ref, render(ShowMe(ref)), candidates(ref, world.model), a_referent)


def _f1(predicted: set[str], truth: set[str]) -> float:
    """Eq. 4.12 written out: harmonic mean of precision and recall."""
    tp = len(predicted & truth)
    if tp == 0:
        return 0.0
    precision, recall = tp / len(predicted), tp / len(truth)
    return 2 * precision * recall / (precision + recall)


# ---- a-referent ------------------------------------------------------------------------------------

@pytest.mark.parametrize(("pointed", "correct"), [
    ({"o1", "o3"}, True), ({"o1"}, False), ({"o3"}, False), ({"o1", "o2"}, False),
    ({"o1", "o2", "o3"}, False), ({"o2"}, False), ({"o1", "o2", "o3", "o4"}, False)])
def test_set_valued_a_correctness_f1_and_the_teachers_pointing(pointed, correct):
    """Truth {o1, o3}: only pointing at both is correct; F1 is precision/recall over the satisfier sets;
    "No. Here it is." points at every true satisfier; the reward follows the teacher's word."""
    world = _world()
    env = make_env(Stream({0: world}, [_task(A_RED, "set")]), SimulatedTeacher())
    _, info = env.reset()
    assert info["a_referent"] == "set"
    said = PointAnswer(pointing=tuple(o for o in OBJECTS if o in pointed))
    reply, reward, terminated, _, step = env.step(said)
    assert terminated and step["correct"] == correct and reward == (1.0 if correct else -1.0)
    assert step["f1"] == pytest.approx(_f1(pointed, set(RED)), abs=1e-12)
    assert reply == (Correct() if correct else NoHereItIs(pointing=("o1", "o3")))
    assert GroundTruth(world.model).is_correct(A_RED, pointed, "set") == correct


def test_hand_made_f1_values():
    assert reference_f1(A_RED, {"o1", "o3"}, RED, "set") == 1.0  # exact: F1 of small sets
    assert reference_f1(A_RED, {"o1"}, RED, "set") == pytest.approx(2 / 3, abs=1e-12)
    assert reference_f1(A_RED, {"o1", "o2"}, RED, "set") == pytest.approx(1 / 2, abs=1e-12)
    # member: one true satisfier is a perfect answer, two objects are not an answer to `a`
    assert reference_f1(A_RED, {"o1"}, RED, "member") == 1.0  # exact: F1 of small sets
    assert reference_f1(A_RED, {"o1", "o3"}, RED, "member") == 0.0  # exact: F1 of small sets
    # other quantifiers read the same either way
    every = parse_refexpr("every red object")
    for reading in ("set", "member"):
        assert reference_f1(every, {"o1"}, RED, reading) == pytest.approx(2 / 3, abs=1e-12)
    with pytest.raises(ItlError, match="a-referent"):
        reference_f1(A_RED, {"o1"}, RED, "some")


@pytest.mark.parametrize(("pointed", "reply", "f1"), [
    (("o3",), Correct(), 1.0), (("o2",), NoHereItIs(pointing=("o1",)), 0.0),
    (("o1", "o3"), NoHereItIs(pointing=("o1",)), 0.0)])
def test_member_reading_is_the_previous_behaviour(pointed, reply, f1):
    env = make_env(Stream({0: _world()}, [_task(A_RED, "member")]), SimulatedTeacher())
    _, info = env.reset()
    assert info["a_referent"] == "member"
    got, reward, _, _, step = env.step(PointAnswer(pointing=pointed))
    assert got == reply and step["f1"] == f1 and reward == (1.0 if reply == Correct() else -1.0)


def test_unknown_reading_is_refused():
    with pytest.raises(ItlError, match="a-referent"):
        _task(A_RED, "all")
    with pytest.raises(ItlError, match="a-referent"):
        ResolutionConfig(a_referent="all")
    with pytest.raises(ItlError, match="task-theory"):
        ResolutionConfig(task_theory="maybe")
    with pytest.raises(ItlError, match="task-theory"):
        Agent.make("sem", task_theory="maybe")


@pytest.mark.parametrize("task_theory_reading", ["stored", "hypothetical"])
def test_learner_points_at_all_its_satisfiers_and_sem_base_store_the_same(task_theory_reading):
    """Under "set" the learner's answer is every satisfier of φ in its MAP model of Δ ∧ Φ(t) (the same
    model an independent enumeration finds); after "No. Here it is." π_sem and π_base store the same ξ."""
    deltas, pointings = {}, {}
    for name in ("sem", "base"):
        world = _world()
        again = World(1, world.model, world.embeddings)  # scene 1: the same objects, Δ reset, red known
        every = parse_refexpr("every red object")
        tasks = [_task(every, "set"), ReferenceTask(1, 1, A_RED, render(ShowMe(A_RED)), RED, "set")]
        env = make_env(Stream({0: world, 1: again}, tasks), SimulatedTeacher())
        agent = Agent.make(name, task_theory=task_theory_reading)
        instruction, info = env.reset()
        agent.begin(instruction, info)
        said = agent.act()
        reply, _, _, _, step = env.step(said)
        agent.observe(said, reply, step, source="first answer")
        instruction, info = env.reset()
        assert info["new_scene"]
        agent.begin(instruction, info)
        said = agent.act()  # (under "hypothetical" this is where the learner becomes aware of `red`)
        b = agent.belief
        phi_t = task_theory(A_RED, b.objects)
        delta = [f for f, _ in b.delta] + [phi_t]  # Φ(t) twice under "stored": the same models
        best = map_model(delta, b.atoms(), b.grounded_weights)  # brute force, ties to false first
        expected = frozenset(o for o in b.objects if best[f"red({o})"])
        assert frozenset(said.pointing) == expected and len(expected) >= 1
        reply, _, _, _, step = env.step(said)
        agent.observe(said, reply, step, source="answer")
        designated = said.pointing if isinstance(reply, Correct) else reply.pointing
        assert frozenset(designated) == RED
        deltas[name] = [f for f, src in agent.belief.delta if src == "answer"]
        pointings[name] = expected
    assert deltas["sem"] == deltas["base"] == [xi(A_RED, ["o1", "o3"], OBJECTS, semantic=False)]
    assert pointings["sem"] == RED  # the red learnt in scene 0 makes the learner point at both red objects


# ---- task-theory ---------------------------------------------------------------------------------------

def _worlds(atoms: list[str]):
    for bits in itertools.product((False, True), repeat=len(atoms)):
        yield dict(zip(atoms, bits, strict=True))


@pytest.mark.parametrize("seed", range(12))
def test_stored_task_theory_is_update_with_phi_t(seed):
    """After ``begin`` under "stored" the belief equals the brute-force Algorithm 1 run on Δ ∪ {Φ(t)}
    (labels, prototypes, grounded weights, marginals, MAP); answers in between are ξ of the truth; two
    scenes, so the support memory of the first scene is relabelled-then-frozen like the reference's."""
    rng = random.Random(seed)
    nrng = np.random.default_rng(seed)
    symbols = ["red", "cube"]
    tau = rng.choice([0.65, 0.7])
    agent = Agent.make(rng.choice(["sem", "base"]), tau=tau)
    reference = None
    for scene in range(2):
        objects = tuple(f"{'ab'[scene]}{i}" for i in range(1, rng.randint(2, 3) + 1))
        unary = {p: frozenset(o for o in objects if rng.random() < 0.5) for p in symbols}
        unary["red"] |= {objects[0]}  # something refers
        model = Model(objects, unary)
        x = nrng.normal(size=(len(objects), 2))
        world = World(scene, model, x)
        if reference is None:
            reference = Reference(list(objects), x, tau, {})
        else:
            reference.start(list(objects), x)
        for k in range(2):
            text = rng.choice(["a red object", "every red object", "a red cube", "every cube"])
            ref = parse_refexpr(text)
            if not GroundTruth(model).referent(ref):
                text = "a red object"
                ref = parse_refexpr(text)
            n = len(candidates(ref, model))
            if rng.random() < 0.4:
                ref = parse_refexpr(f"the {['one', 'two', 'three'][n - 1]} {text.split(' ', 1)[1]}"
                                    + ("s" if n > 1 else ""))
            phi_t = task_theory(ref, objects)
            # Φ(t) is the sentence Q x.(φ, object(x)): true in exactly the worlds where the sentence holds
            atoms = sorted({a.key for a in phi_t.atoms()})
            for w in _worlds(atoms):
                m = Model(objects, {p: frozenset(o for o in objects if w.get(f"{p}({o})", False)) for p in symbols})
                assert holds(phi_t, w) == evaluate(task_sentence(ref), m)
            before = agent.belief.delta if agent.belief is not None else ()
            agent.begin(ShowMe(ref), {"new_scene": k == 0, "percept": world, "a_referent": "set"})
            reference.update(phi_t)
            assert agent.belief.delta == ((() if k == 0 else before) + ((phi_t, render(ShowMe(ref))),))
            check_against(agent.belief, reference)
            # the teacher's (truthful) answer, analysed as the agent's switches say
            shown = GroundTruth(model).shown(ref, "set")
            agent.instruction = ShowMe(ref)  # the task the reply answers
            agent.observe(PointAnswer(pointing=("o1",)), NoHereItIs(pointing=tuple(sorted(shown))), {}, source="answer")
            reference.update(xi(ref, sorted(shown), objects, semantic=agent.spec.semantic))
            check_against(agent.belief, reference)


def test_hypothetical_task_theory_leaves_delta_unchanged():
    agent = Agent.make("sem", task_theory="hypothetical")
    world = _world()
    agent.begin(ShowMe(A_RED), {"new_scene": True, "percept": world, "a_referent": "set"})
    assert agent.belief.delta == ()
    agent.instruction = ShowMe(A_RED)  # the task the reply answers
    agent.observe(PointAnswer(pointing=("o1",)), NoHereItIs(pointing=("o1", "o3")), {}, source="answer")
    delta, labels = agent.belief.delta, agent.belief.labels()
    agent.begin(ShowMe(parse_refexpr("the two blue objects")), {"new_scene": False, "percept": world})
    assert agent.belief.delta == delta and agent.belief.labels() == labels
    # the stored reading does change Δ: the soft exemplars Φ(t) alone creates
    stored = Agent.make("sem")
    stored.begin(ShowMe(A_RED), {"new_scene": True, "percept": world})
    assert len(stored.belief.delta) == 1
    # CON_{w_b}(red(o1) | some object is red) = (1/2) / (1 − 1/2⁴) = 8/15
    assert stored.belief.labels()["red(o1)"] == pytest.approx(8 / 15, abs=1e-12)


@pytest.mark.parametrize("reading", [("set", "stored"), ("member", "hypothetical"), ("set", "hypothetical")])
def test_truthful_teacher_keeps_the_ground_truth_a_model_of_delta(reading):
    """No InconsistentEvidence can arise: after every task the ground-truth scene satisfies Δ."""
    a_referent, theory = reading
    cfg = ResolutionConfig(runs=1, tasks=8, tasks_per_scene=4, objects=(4, 5), scenes="synthetic", seed=5,
                           a_referent=a_referent, task_theory=theory)
    stream = make_stream(cfg, 0)
    for name in ("sem", "base"):
        agent = Agent.make(name, task_theory=theory, a_referent=a_referent)
        env = make_env(stream, SimulatedTeacher())
        for _ in stream.tasks:
            instruction, info = env.reset()
            agent.begin(instruction, info)
            said = agent.act()
            reply, _, _, _, step = env.step(said)
            agent.observe(said, reply, step, source="answer")
            world = stream.worlds[info["task"].scene_id]
            truth = {a: any(f"{p}({o})" == a for p, ext in world.model.unary.items() for o in ext)
                     for a in agent.belief.atoms()}
            assert holds(agent.belief.delta_formula(), truth)
            assert len(agent.belief.delta) == (2 if theory == "stored" else 1) * (info["task"].index % 4 + 1)


# ---- recording, refusal, determinism --------------------------------------------------------------------

CFG = ResolutionConfig(runs=2, tasks=6, tasks_per_scene=2, objects=(4, 5), scenes="synthetic", seed=7)


def test_readings_recorded_and_a_rerun_with_another_reading_is_refused(tmp_path):
    out = tmp_path / "x"
    run_experiment(CFG, out, progress=False)
    config = json.loads((out / "config.json").read_text())
    assert (config["a_referent"], config["task_theory"]) == ("set", "stored")
    stats = pd.read_csv(out / "stats.csv")
    assert list(stats.columns[:2]) == ["a_referent", "task_theory"]
    assert set(stats["a_referent"]) == {"set"} and set(stats["task_theory"]) == {"stored"}
    assert "a-referent=set, task-theory=stored" in (out / "traces.txt").read_text()
    before = (out / "results.csv").read_bytes()
    for field, value in (("a_referent", "member"), ("task_theory", "hypothetical")):
        other = ResolutionConfig(**{**CFG.to_dict(), "objects": CFG.objects, "agents": CFG.agents, field: value})
        with pytest.raises(ItlError, match=field):
            run_experiment(other, out, progress=False)
    assert json.loads((out / "config.json").read_text()) == config
    assert (out / "results.csv").read_bytes() == before  # exact: a refused run leaves the file untouched


def test_folder_from_before_the_readings_counts_as_the_previous_reading(tmp_path):
    """A config.json without the fields was written by code that pointed at one member and kept Φ(t)
    hypothetical; resuming it under the new defaults is refused, under the old reading accepted."""
    out = tmp_path / "old"
    old = ResolutionConfig(**{**CFG.to_dict(), "objects": CFG.objects, "agents": CFG.agents,
                              "a_referent": "member", "task_theory": "hypothetical"})
    run_experiment(old, out, progress=False)
    legacy = json.loads((out / "config.json").read_text())
    del legacy["a_referent"], legacy["task_theory"]
    (out / "config.json").write_text(json.dumps(legacy))
    with pytest.raises(ItlError, match="a_referent, task_theory"):
        run_experiment(CFG, out, progress=False)
    run_experiment(old, out, progress=False)  # same reading: resumes (nothing left to run)


def test_cli_flags_summary_line_and_refusal(tmp_path, capsys):
    out = tmp_path / "cli"
    args = ["experiment", "resolution", "--scenes", "synthetic", "--runs", "1", "--tasks", "4", "--objects", "4-5",
            "--out", str(out), "--no-progress"]
    assert main(args + ["--a-referent", "member", "--task-theory", "hypothetical"]) == 0
    assert "reading: a-referent=member, task-theory=hypothetical" in capsys.readouterr().out
    config = json.loads((out / "config.json").read_text())
    assert (config["a_referent"], config["task_theory"]) == ("member", "hypothetical")
    assert main(args) == 1  # the defaults are another reading
    err = capsys.readouterr().err
    assert "other settings (a_referent, task_theory)" in err and "Traceback" not in err


def test_seeded_run_is_deterministic_and_every_reading_sees_the_same_stream(tmp_path):
    run_experiment(CFG, tmp_path / "a", progress=False)
    run_experiment(CFG, tmp_path / "b", progress=False)
    assert (tmp_path / "a" / "results.csv").read_bytes() == (tmp_path / "b" / "results.csv").read_bytes()  # exact: same machine, same arithmetic: the contract's byte-identity
    member = ResolutionConfig(**{**CFG.to_dict(), "objects": CFG.objects, "agents": CFG.agents, "a_referent": "member"})
    for run in range(CFG.runs):
        s, m = make_stream(CFG, run), make_stream(member, run)
        assert [t.text for t in s.tasks] == [t.text for t in m.tasks]
        assert [t.a_referent for t in s.tasks] == ["set"] * CFG.tasks
    # under "set" the learner's answers to `a` are its whole predicted satisfier set
    rows, _ = run_agent(CFG, 0, "sem", make_stream(CFG, 0))
    results = pd.read_csv(tmp_path / "a" / "results.csv", keep_default_na=False)
    for r in results.itertuples():
        if r.quantifier == "_a_q":
            assert r.correct == int(set(r.predicted.split()) == set(r.truth.split()))
    assert [r["predicted"] for r in rows] == results[(results.run == 0) & (results.agent == "sem")]["predicted"].tolist()
