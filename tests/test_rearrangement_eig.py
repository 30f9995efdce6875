
"""The EIG question policy of rearrangement (docs/method.md, Dialogue): Q = θ·[I, E[R]] over {act} ∪ questions."""

import itertools

import numpy as np
import pytest

from itl.analysis.reference import xi
from itl.dialogue.actions import Act
from itl.dialogue.answers import question_answers, referent_formula
from itl.dialogue.costs import expected_cost
from itl.dialogue.move_values import move_act_answers
from itl.dialogue.policy import THESIS_THETA, DecisionSettings, Policy
from itl.experiments.protocols.rearrangement import RearrangementConfig, question_policy, texture_priors
from itl.experiments.run.runner import run_experiment
from itl.interaction import Agent, SimulatedTeacher, Stream
from itl.interaction.env import make_env
from itl.interaction.move_tasks import sample_move_task
from itl.interaction.question_policy import EigQuestions, NeverAsk
from itl.interaction.scenes import synthetic_world
from itl.language.messages import ExplorationQuestion
from itl.logic.enumeration import probability
from itl.logic.simplify import mk_and
from itl.ties import tie

TOL = 1e-9


def session_for(seed: int, agent_name: str = "sem", n_objects: int = 4, policy=None):
    """An agent at the start of a sampled move task (decide state), its environment and world."""
    for s in range(seed, seed + 50):
        world = synthetic_world(0, s, n_objects)
        task = sample_move_task(world, 0, np.random.default_rng(s), 0.7)
        if task is not None:
            break
    agent = Agent.make(agent_name, priors=texture_priors("default"), questions=policy or NeverAsk())
    env = make_env(Stream({0: world}, [task]), SimulatedTeacher())
    instruction, info = env.reset()
    agent.begin(instruction, info)
    return agent, env, task


def choose(session, policy):
    """The policy's choice in the session's decide state: a question, or None for the act."""
    action = policy.choose(session.situation(session.candidates()))
    return None if isinstance(action, Act) else action


def designations(ref, objects):
    """Every non-empty object set in scene order (`a`: singletons): the brute-force candidates."""
    sizes = [1] if ref.quantifier.kind == "a" else range(1, len(objects) + 1)
    return [c for k in sizes for c in itertools.combinations(objects, k)]


def brute_act_answers(belief, target, landmark, analysis):
    """(formula, P) of every (D, L) with CON(D, L are the referents) > 0, by trying all pairs of sets."""
    objects, semantic = belief.objects, analysis == "sem"
    items = []
    for d in designations(target, objects):
        ev_d = referent_formula(target, d, objects, "member")
        for lm in designations(landmark, objects):
            ev_l = referent_formula(landmark, lm, objects, "member")
            if ev_d is None or ev_l is None:
                continue
            p = belief.con(mk_and(ev_d, ev_l))
            if p > 0.0:
                f = mk_and(xi(target, d, objects, semantic), xi(landmark, lm, objects, semantic))
                items.append((f, p if semantic else belief.con(f)))
    total = sum(p for _, p in items)
    return [(f, p / total) for f, p in items]


def independent_q(belief, session, theta, analysis):
    """Q(b, a) of the act and of every valid question, from itl.dialogue's parts and brute force."""
    h0 = belief.entropy("grounded")

    def gain(answers):
        return h0 - sum(p * belief.hypothetical(f).entropy("grounded") for f, p in answers)

    plan = session.make_plan()
    objects = belief.objects
    ev = mk_and(referent_formula(session.target, sorted(plan.direct, key=objects.index), objects, "member"),
                referent_formula(session.landmark, sorted(plan.landmarks, key=objects.index), objects, "member"))
    w = belief.weights("grounded")
    delta = belief.delta_formula()
    reward = 2.0 * float(probability(mk_and(delta, ev), w) / probability(delta, w)) - 1.0
    out = {None: (theta[0] * gain(brute_act_answers(belief, session.target, session.landmark, analysis))
                  + theta[1] * reward, reward)}
    for q in session.candidates():
        answers = [(a.formula, a.probability) for a in question_answers(belief, q, analysis)]
        out[q] = (theta[0] * gain(answers) - theta[1] * expected_cost(q, len(objects)), None)
    return out


@pytest.mark.parametrize(("seed", "name"), [(0, "sem"), (3, "sem"), (5, "base"), (2, "base")])
def test_eig_policy_asks_what_q_ranks_highest(seed, name):
    analysis = "sem" if name == "sem" else "base"
    theta = THESIS_THETA[analysis]
    policy = EigQuestions(Policy(theta, DecisionSettings(analysis, act_eig="pairs")))  # independent_q's reading
    agent, env, task = session_for(seed, name, policy=policy)
    session = agent.session
    expected = independent_q(session.decision_belief(), session, theta, analysis)
    chosen = choose(session, policy)
    decision = policy.last
    assert decision is not None and policy.decisions == 1
    got = {None if i == 0 else c.action: c.q for i, c in enumerate(decision.candidates)}
    assert set(got) == set(expected)
    for a, q in got.items():
        assert q == pytest.approx(expected[a][0], abs=TOL), a
    assert decision.candidates[0].expected_reward == pytest.approx(expected[None][1], abs=TOL)
    assert session.act_value() == pytest.approx(expected[None][1], abs=TOL)
    # the tie rule of docs/method.md: the first candidate (the act, then the questions in order) whose
    # Q ties with the largest; equal answers and costs give Q values a few ulps apart
    best = max(v[0] for v in expected.values())
    winners = [a for a, v in expected.items() if tie(v[0], best)]
    assert chosen == winners[0]


@pytest.mark.parametrize("analysis", ["sem", "base"])
def test_act_answers_are_the_referent_pairs_by_brute_force(analysis):
    for seed in (0, 3, 5):
        agent, _, task = session_for(seed)
        b = agent.session.decision_belief()
        got = {a.formula: a.probability for a in move_act_answers(b, task.target, task.landmark, analysis, "pairs")}
        want = dict(brute_act_answers(b, task.target, task.landmark, analysis))
        assert set(got) == set(want)
        for f, p in want.items():
            assert got[f] == pytest.approx(p, abs=TOL)


def test_hypothetical_answers_leave_the_belief_unchanged():
    policy = EigQuestions(Policy(THESIS_THETA["sem"], DecisionSettings("sem")))
    agent, _, _ = session_for(0, policy=policy)
    b = agent.belief
    def snapshot():
        m = b.memory
        return (b.delta, b.marginals("grounded"), b.weights("grounded"), b.vocabulary, b.entropy("grounded"),
                m.symbols, m.past_x.tobytes(), m.past_y.tobytes(), m.scene_y.tobytes())

    before = snapshot()
    choose(agent.session, policy)
    assert policy.last is not None and policy.last.updates > 0
    assert snapshot() == before
    assert agent.belief is b and agent.session.asked == []


def test_corr_never_asks_even_given_an_eig_policy():
    config = RearrangementConfig(scenes="synthetic")
    assert isinstance(question_policy(config, 0, "corr"), NeverAsk)
    assert isinstance(question_policy(config, 0, "sem"), EigQuestions)
    policy = EigQuestions(Policy(THESIS_THETA["sem"], DecisionSettings("sem")))
    agent, env, _ = session_for(0, "corr", policy=policy)
    said = []
    done = False
    while not done:
        m = agent.act()
        said.append(m)
        reply, _, terminated, truncated, step = env.step(m)
        agent.observe(m, reply, step)
        done = terminated or truncated
    assert not any(isinstance(m, ExplorationQuestion) for m in said)
    assert policy.decisions == 0


SHORT = dict(runs=1, tasks=3, objects=(4, 5), scenes="synthetic", seed=2, agents=("sem", "corr"), priors="default")


def test_short_eig_run_is_deterministic_and_differs_from_none_in_questions(tmp_path):
    eig = RearrangementConfig(**SHORT, questions="eig")
    first = run_experiment(eig, tmp_path / "a", progress=False)
    run_experiment(eig, tmp_path / "b", progress=False)
    for name in ("results.csv", "traces.txt"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()  # exact: same machine, same arithmetic: the contract's byte-identity
    none = run_experiment(RearrangementConfig(**SHORT, questions="none"), tmp_path / "c", progress=False)
    assert (none["questions"] == 0).all()
    assert (first[first["agent"] == "corr"]["questions"] == 0).all()
    asked = first[first["agent"] == "sem"]["questions"]
    assert asked.sum() > 0
    assert not first["questions"].equals(none["questions"])
    # every question the sem agent asked shows in its trace, each after a decision line
    trace = (tmp_path / "a" / "traces.txt").read_text().splitlines()
    questions = [i for i, line in enumerate(trace) if line.startswith("Learner: Before that, show me")]
    assert len(questions) == asked.sum()  # exact: a count of questions
    assert all(trace[i - 1].startswith("  [Q: ") for i in questions)
