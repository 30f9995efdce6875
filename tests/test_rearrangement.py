"""Rearrangement (docs/method.md, Protocols): corrections vs enumeration, monitoring vs set theory, undo, fluents, the planner,
the learner's session, and the protocol's determinism and resume."""

import itertools

import numpy as np
import pytest

from itl.analysis.correction import correction
from itl.analysis.reference import xi
from itl.analysis.task import task_theory
from itl.belief import Belief
from itl.experiments.protocols.rearrangement import RearrangementConfig, make_stream, turns_from_trace
from itl.experiments.run.runner import run_experiment
from itl.interaction import Agent, Pick, Place, SimulatedTeacher, Stream, World
from itl.interaction.env import make_env
from itl.interaction.move_session import MoveSession, move_questions
from itl.interaction.move_tasks import extreme_landmark, sample_move_task
from itl.interaction.planner import make_plan
from itl.interaction.question_policy import FixedQuestions
from itl.interaction.scenes import synthetic_world
from itl.interaction.world import relations_from_boxes
from itl.language.messages import Execute, ExplorationQuestion, Finished, Move, Sorry, TaskCorrect, ThisIs
from itl.language.parser import parse_refexpr
from itl.logic.atoms import atom_key
from itl.logic.enumeration import models, probability, weighted_marginals
from itl.logic.formula import OBJECT
from itl.logic.model import Model
from itl.logic.simplify import mk_and

OBJS = ("o1", "o2", "o3")


def restrictor_symbols(ref):
    return sorted({a.pred for a in ref.rstr.atoms() if len(a.args) == 1 and a.pred != OBJECT})


def satisfies(world, ref, obj):
    return all(atom_key(p, obj) in world for p in restrictor_symbols(ref))


@pytest.mark.parametrize("corr, wrong", [("a dotted red cube", "every red object"), ("a blue cube", "the one cube"),
                                         ("a red object", None), ("a dotted cube", "a dotted red cube")])
@pytest.mark.parametrize("coherence", [True, False])
@pytest.mark.parametrize("obj", OBJS)
def test_correction_models_equal_set_theoretic_definition(corr, wrong, coherence, obj):
    r_corr = parse_refexpr(corr)
    r_wrong = parse_refexpr(wrong) if wrong else None
    symbols = sorted(set(restrictor_symbols(r_corr)) | set(restrictor_symbols(r_wrong) if r_wrong else []))
    atoms = [atom_key(p, o) for o in OBJS for p in symbols]
    f = correction(r_corr, obj, OBJS, r_wrong, semantic=True, with_coherence=coherence)
    expect = {w for w in map(frozenset, itertools.chain.from_iterable(
        itertools.combinations(atoms, k) for k in range(len(atoms) + 1)))
        if satisfies(w, r_corr, obj) and not (coherence and r_wrong is not None and satisfies(w, r_wrong, obj))}
    assert set(models(f, atoms)) == expect


def test_belief_after_correction_matches_enumeration():
    """Φ(t) ∧ ζ stored in a belief: its CON under the base weights equals brute-force enumeration."""
    rng = np.random.default_rng(4)
    target, landmark = parse_refexpr("every red cube"), parse_refexpr("the one blue object")
    b = Belief(list(OBJS), rng.random((3, 4)) + 0.01, priors={"red": 0.3, "cube": 0.6, "blue": 0.45})
    phi = task_theory(target, b.objects, landmark)
    zeta = correction(parse_refexpr("a red cylinder"), "o2", b.objects, target, with_coherence=True)
    b.update(phi).update(zeta)
    atoms = b.atoms()
    _, exact = weighted_marginals(mk_and(phi, zeta), atoms, b.base_weights)
    got = b.marginals("base")
    for a in atoms:
        assert got[a] == pytest.approx(float(exact[a]), abs=1e-9)


def _set_theoretic_done(task, model):
    rel = model.binary.get(task.relation, frozenset())

    def sets(ref):
        sat = [o for o in model.objects if all(o in model.unary.get(p, ()) for p in restrictor_symbols(ref))]
        return [frozenset([o]) for o in sat] if ref.quantifier.kind == "a" else ([frozenset(sat)] if sat else [])

    return any(all(any(all((o, lm) in rel for lm in L) for L in sets(task.landmark)) for o in D)
               for D in sets(task.target))


@pytest.mark.parametrize("seed", range(6))
def test_monitoring_agrees_with_set_theory_on_random_scenes(seed):
    rng = np.random.default_rng(seed)
    world = synthetic_world(0, seed, 7)
    task = sample_move_task(world, 0, rng, 0.7)
    assert task is not None
    teacher = SimulatedTeacher()
    teacher.begin(world, task)
    m = world.model
    direct = {o for o in m.objects if all(o in m.unary.get(p, ()) for p in restrictor_symbols(task.target))}
    land = {o for o in m.objects if all(o in m.unary.get(p, ()) for p in restrictor_symbols(task.landmark))}
    assert direct and land and not direct & land and not _set_theoretic_done(task, m)  # the sampler's promises
    for o in m.objects:
        reply = teacher.respond(Pick(o))
        assert (reply is None) == (o in direct)
        if reply is not None:
            assert isinstance(reply, ThisIs) and reply.pointing == (o,) and reply.ref.quantifier.kind == "a"
            assert set(restrictor_symbols(reply.ref)) == {p for p, ext in m.unary.items() if o in ext}
        assert (teacher.respond(Place(task.relation, o)) is None) == (o in land)
    # move direct objects next to landmarks one by one: "finished" is judged as the set-theoretic check says
    anchor = extreme_landmark(task.relation, land, world.bboxes)
    for o in sorted(direct):
        reply = teacher.respond(Finished())
        assert isinstance(reply, TaskCorrect) == _set_theoretic_done(task, world.model)
        if isinstance(reply, ThisIs):
            (pending,) = reply.pointing
            assert pending in direct
        world.move(o, task.relation, anchor)
    assert isinstance(teacher.respond(Finished()), TaskCorrect) and _set_theoretic_done(task, world.model)


@pytest.fixture(scope="module")
def sim_world():
    from itl.interaction.scenes import simulated_world_factory

    return simulated_world_factory()(0, 11, 6)


def _poses(world):
    return {o.id: o.pose for o in world.simulator.scene.objects}


def test_undo_restores_positions_exactly(sim_world):
    w = sim_world
    boxes, model, poses = w.bboxes, w.model, _poses(w)
    qpos = w.simulator.data.qpos.copy()
    a, b = w.objects[0], w.objects[1]
    w.pick(a)
    w.undo()
    assert w.bboxes == boxes and w.model == model and _poses(w) == poses
    assert np.array_equal(w.simulator.data.qpos, qpos)
    for rel in ("left", "right", "front", "behind"):
        if w.can_place(a, rel, b):
            w.move(a, rel, b)
            assert (a, b) in w.model.binary.get(rel, ())
            w.undo_move()
            assert w.bboxes == boxes and w.model == model and _poses(w) == poses
            assert np.array_equal(w.simulator.data.qpos, qpos)
    w.move(a, "left", b) if w.can_place(a, "left", b) else w.move(a, "right", b)
    w.pick(b)
    w.restore()
    assert w.bboxes == boxes and w.model == model and _poses(w) == poses and w.holding is None
    assert np.array_equal(w.simulator.data.qpos, qpos)


def test_planner_placements_satisfy_the_relation_and_collide_with_nothing(sim_world):
    from itl_sims.scene import boxes_overlap

    w = sim_world
    for seed in range(4):
        task = sample_move_task(w, 0, np.random.default_rng(seed), 0.7)
        assert task is not None
        b = Belief(w.objects, w.embeddings, relations=w.relation_atoms())
        truth = [atom_key(p, o) if o in w.model.unary.get(p, ()) else f"\\+{atom_key(p, o)}"
                 for p in restrictor_symbols(task.target) + restrictor_symbols(task.landmark) for o in w.objects]
        from itl.logic.formula import Atom

        b.update(mk_and(*(~Atom.from_key(k[2:]) if k.startswith("\\+") else Atom.from_key(k) for k in truth)))
        plan = make_plan(b, task.target, task.relation, task.landmark, w.bboxes)
        assert plan.landmarks and plan.anchor in plan.landmarks
        for step in plan.steps:
            if isinstance(step, Pick):
                w.pick(step.object)
                moved = step.object
            elif isinstance(step, Place):
                w.place(step.relation, step.landmark)
                for lm in plan.landmarks:
                    assert (moved, lm) in w.model.binary.get(task.relation, ())
                objs = list(w.simulator.scene.objects)
                fp = {o.id: o.footprint() for o in objs}
                assert not any(boxes_overlap(fp[moved], fp[o.id]) for o in objs if o.id != moved)
        assert isinstance(_finished(w, task), TaskCorrect)
        w.restore()


def _finished(world, task):
    t = SimulatedTeacher()
    t.begin(world, task)
    return t.respond(Finished())


def test_relations_after_moves_never_change_earlier_messages_meaning():
    world = synthetic_world(0, 5, 5)
    ref = parse_refexpr("every cube to the left of the one red object")
    b = Belief(world.objects, world.embeddings, relations=world.relation_atoms())
    said = xi(ref, [world.objects[0]], world.objects)
    b.update(said, source="then")
    before_delta, before = b.delta, b.marginals("base")
    # what the message meant: conditioned on the relations observed when it was said
    rels = world.model
    o1, o5 = world.objects[0], world.objects[-1]
    world.move(o1, "right", o5)
    assert world.model != rels
    b.set_relations(world.relation_atoms())
    assert b.delta == before_delta
    assert b.marginals("base") == pytest.approx(before, abs=1e-12)


def test_session_states_candidates_and_act_value_by_enumeration():
    world = synthetic_world(0, 2, 4)
    task = sample_move_task(world, 0, np.random.default_rng(2), 0.7)
    stream = Stream({0: world}, [task])
    agent = Agent.make("sem", questions=FixedQuestions())
    env = make_env(stream, SimulatedTeacher())
    instruction, info = env.reset()
    agent.begin(instruction, info)
    s = agent.session
    assert isinstance(s, MoveSession)
    qs = move_questions(task.target, task.landmark)
    assert ExplorationQuestion(task.target) in qs and ExplorationQuestion(task.landmark) in qs
    assert {q.ref.quantifier.kind for q in qs} <= {"a", "every", task.target.quantifier.kind,
                                                   task.landmark.quantifier.kind}
    assert len(qs) == len(set(qs))
    # act value = 2 P(ξ(r_d, D̂) ∧ ξ(r_i, L̂) | Δ) - 1 under w_g, by enumeration
    b = agent.belief
    plan = s.make_plan()
    f = mk_and(xi(task.target, plan.direct, b.objects), xi(task.landmark, plan.landmarks, b.objects))
    w = b.weights("grounded")
    delta = b.delta_formula()
    exact = probability(mk_and(delta, f), w) / probability(delta, w)
    assert s.act_value() == pytest.approx(2 * float(exact) - 1, abs=1e-9)
    # the fixed policy asks r_direct, then r_indirect, then acts; only pick/place/finish while executing
    said = []
    terminated = truncated = False
    while not (terminated or truncated):
        m = agent.act()
        said.append(m)
        reply, _, terminated, truncated, step = env.step(m)
        if s.state == "execute":
            assert s.candidates() == []
        agent.observe(m, reply, step)
    assert said[0] == ExplorationQuestion(task.target) and said[1] == ExplorationQuestion(task.landmark)
    assert isinstance(said[2], Execute)
    after_exec = [m for m in said[3:] if not isinstance(m, Execute | Sorry | ExplorationQuestion)]
    assert all(isinstance(m, Pick | Place | Finished) for m in after_exec)
    assert world.moves == 0  # the environment put the world back


def test_corrections_update_with_zeta_per_switch():
    """A wrong pick: π with coherence stores ξ(r_corr, {o}) ∧ ¬φ_direct(o); without, only ξ(r_corr, {o})."""
    objects = ("o1", "o2", "o3")
    model = Model(objects, {"red": frozenset({"o1"}), "cube": frozenset({"o1", "o2"}), "blue": frozenset({"o3"})},
                  relations_from_boxes(objects, {"o1": (0, 0, 10, 10), "o2": (20, 0, 30, 10), "o3": (40, 0, 50, 10)}))
    world = World(0, model, np.eye(3) + 0.1, bboxes={"o1": (0, 0, 10, 10), "o2": (20, 0, 30, 10),
                                                     "o3": (40, 0, 50, 10)})
    target, landmark = parse_refexpr("the one red cube"), parse_refexpr("the one blue object")
    from itl.interaction.tasks import RearrangementTask

    task = RearrangementTask.make(0, 0, target, "right", landmark)
    for coherence in (True, False):
        import dataclasses

        agent = Agent.make("sem")
        agent.spec = dataclasses.replace(agent.spec, correction_coherence=coherence)
        env = make_env(Stream({0: world}, [task]), SimulatedTeacher())
        instruction, info = env.reset()
        agent.begin(instruction, info)
        n = len(agent.belief.delta)
        reply, _, _, _, step = env.step(Pick("o2"))
        assert isinstance(reply, ThisIs)
        agent.session.state = "execute"
        agent.observe(Pick("o2"), reply, step)
        (stored, _src), = agent.belief.delta[n:]
        expect = correction(reply.ref, "o2", objects, target, with_coherence=coherence)
        assert stored == expect
        assert agent.session.state == "sorry" and isinstance(agent.act(), Sorry)
        assert agent.session.state == "decide" and world.moves == 0


def test_instruction_phi_t_has_existence_and_disjointness():
    target, landmark = parse_refexpr("every red cube"), parse_refexpr("a blue object")
    phi = task_theory(target, OBJS, landmark)
    atoms = [atom_key(p, o) for o in OBJS for p in ("blue", "cube", "red")]
    for world in models(phi, atoms):
        d = {o for o in OBJS if {atom_key("red", o), atom_key("cube", o)} <= world}
        lm = {o for o in OBJS if atom_key("blue", o) in world}
        assert d and lm and not d & lm
    assert Move(target, "left", landmark)  # renders: the moved object has no PP


CFG = RearrangementConfig(runs=2, tasks=3, objects=(5, 6), scenes="synthetic", seed=1, questions="fixed")


def test_stream_reproducible_per_seed_and_run():
    a, b, c = make_stream(CFG, 0), make_stream(CFG, 0), make_stream(CFG, 1)
    assert [t.text for t in a.tasks] == [t.text for t in b.tasks] != [t.text for t in c.tasks]
    assert len({t.scene_id for t in a.tasks}) == len(a.tasks)  # one task per scene


def test_short_run_is_deterministic_and_resumable(tmp_path):
    first = run_experiment(CFG, tmp_path / "a", progress=False)
    run_experiment(CFG, tmp_path / "b", progress=False)
    for name in ("results.csv", "traces.txt", "stats.csv"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()  # exact: same machine, same arithmetic: the contract's byte-identity
    (tmp_path / "b" / "runs" / "run_001.csv").unlink()
    again = run_experiment(CFG, tmp_path / "b", progress=False)
    assert (tmp_path / "a" / "results.csv").read_bytes() == (tmp_path / "b" / "results.csv").read_bytes()  # exact: same machine, same arithmetic: the contract's byte-identity
    assert again.equals(first)
    turns = turns_from_trace((tmp_path / "a" / "traces.txt").read_text())
    per_task = first.groupby(["run", "agent", "task"])["reward"].sum()
    from_turns = turns.groupby(["run", "agent", "task"])["reward"].sum()
    assert np.allclose(per_task.sort_index().to_numpy(), from_turns.sort_index().to_numpy())


def test_table_6_2_shape_and_turns(tmp_path):
    from itl.experiments.thesis.chapter6 import run_rearrangement

    table = run_rearrangement(CFG, ["default"], tmp_path, progress=False)
    assert len(table) == 3 * 3 * 2  # prior settings × comparisons × metrics
    assert set(table["setting"]) == {"priors=default", "priors=optimistic", "priors=pessimistic"}
    ran = table[table["setting"] == "priors=default"]
    assert (ran["status"] == "ok").all() and ran["p_value"].notna().all()
    assert table[table["setting"] != "priors=default"]["status"].str.startswith("not run").all()
    assert ran["thesis_p"].notna().all()  # the thesis gives every default-priors p-value
    for name in ("results.csv", "turns.csv", "stats.csv", "traces.txt", "table_6_3.txt", "curves_default.png",
                 "differences_sem-base.png"):
        assert (tmp_path / name).exists(), name


def test_fruit_orderings_detector_priors_and_put_task():
    from itl.experiments.protocols.fruit import ENVIRONMENTS, FruitConfig, make_stream, orderings
    from itl.interaction.move_tasks import PutTask

    assert len(orderings("all")) == 24 and len(set(orderings("all"))) == 24
    assert len(orderings("6")) == 6 and all(p[0] == 0 for p in orderings("6"))
    assert all(v.count("granny_smith") == 2 for _, v in ENVIRONMENTS)
    stream = make_stream(FruitConfig(runs=1), 0)
    task = stream.tasks[0]
    assert isinstance(task, PutTask) and task.text == "Put the two granny smiths inside the basket."
    world = stream.worlds[0]
    agent = Agent.make("sem", priors={})
    env = make_env(stream, SimulatedTeacher())
    instruction, info = env.reset()
    agent.begin(instruction, info)
    w_b = agent.belief.base_weights
    for o in world.objects:
        if o != "basket":
            assert 0.4 <= w_b[atom_key("granny_smith", o)] <= 0.7
            assert w_b[atom_key("granny_smith", o)] == world.detector[atom_key("granny_smith", o)]
    plan = agent.session.make_plan()
    assert plan.landmarks == {"basket"} and plan.relation == "inside"


def test_episode_writes_captioned_gif(tmp_path):
    import imageio.v3 as iio

    from itl.experiments.run.episode import run_episode

    summary = run_episode("fruit", 0, tmp_path, executed=False)
    gif = iio.imread(tmp_path / "episode.gif", index=None)
    assert gif.shape[0] == summary["frames"] == len(list((tmp_path / "frames").glob("*.png")))
    lines = (tmp_path / "conversation.txt").read_text().splitlines()
    assert lines[0] == "Teacher: Put the two granny smiths inside the basket."
