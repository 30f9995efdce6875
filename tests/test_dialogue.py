"""The dialogue policy (docs/method.md, Dialogue): questions, costs, candidate referents, exact EIG against brute
force (models enumerated, Algorithm 1 step by step, entropies directly), side-effect freedom, SARSA."""

from __future__ import annotations

import copy
import itertools
import random

import numpy as np
import pytest

from itl.analysis.reference import xi
from itl.analysis.task import task_theory
from itl.belief import Belief
from itl.dialogue.actions import Act
from itl.dialogue.costs import expected_cost
from itl.dialogue.policy import CandidateScore, Decision, DecisionSettings, Policy
from itl.dialogue.questions import candidate_questions, clarification_questions, exploration_questions
from itl.dialogue.referents import satisfier_sets, single_satisfiers
from itl.dialogue.sarsa import SarsaParams, SarsaTrainer, sarsa_update
from itl.interaction.scoring import question_cost
from itl.language import parse_refexpr
from itl.language.messages import (
    Answer,
    ClarificationQuestion,
    ExplorationQuestion,
    PointAnswer,
    Shown,
    parse_message,
    render,
)
from itl.logic.formula import content_symbols
from itl.logic.propositional import instantiate_ref
from itl.logic.simplify import mk_and, mk_not
from tests.test_belief_update import Reference, con, entropy, holds, models

TOL = 1e-9
OBJECTS = ["o1", "o2", "o3"]
TASKS = ["the one red cube", "every red object", "a red cube", "the two cubes", "a cube"]


def scene(seed: int, objects=OBJECTS):
    x = np.random.default_rng(seed).normal(size=(len(objects), 3))
    return x


def setup(task: str, seed: int, extra: str | None = None) -> tuple[Belief, Reference, object]:
    """A belief and the brute-force reference, both after Update(b, Φ(t)) (and an earlier answer)."""
    ref = parse_refexpr(task)
    x = scene(seed)
    b = Belief(OBJECTS, x, tau=0.7)
    r = Reference(OBJECTS, x, 0.7, {})
    phi = task_theory(ref, OBJECTS)
    b.update(phi)
    r.update(phi)
    if extra:
        f = instantiate_ref(parse_refexpr(extra), "o1", OBJECTS)
        b.update(f)
        r.update(f)
    return b, r, ref


def brute_entropy(r: Reference, formula=None) -> float:
    if formula is not None:
        r = copy.deepcopy(r)
        r.update(formula)
    atoms = r.atoms()
    c = con(r.delta, atoms, r.wg)
    return entropy([c[a] for a in atoms])


def brute_prob(r: Reference, formula) -> float:
    atoms = r.atoms()
    ms = models(r.delta, atoms, r.wg)
    z = sum(p for _, p in ms)
    return sum(p for bits, p in ms if holds(formula, dict(zip(atoms, bits, strict=True)))) / z


def exact_event(ref, d, objects=OBJECTS):
    phis = {o: instantiate_ref(ref, o, objects) for o in objects}
    return mk_and(*(phis[o] if o in d else mk_not(phis[o]) for o in objects))


def admitted(ref, d) -> bool:
    q = ref.quantifier
    if q.kind == "the":
        return len(d) == q.n
    return len(d) >= 1


def brute_answers(r: Reference, action, analysis: str):
    """(formula, P) of every answer by brute force: all subsets / objects, P from enumerated models."""
    sem = analysis == "sem"
    if isinstance(action, ClarificationQuestion):
        phi = instantiate_ref(action.ref, action.pointing[0], OBJECTS)
        items = [(phi, brute_prob(r, phi)), (mk_not(phi), brute_prob(r, mk_not(phi)))]
    else:
        ref = action.ref
        items = []
        if isinstance(action, ExplorationQuestion) and ref.quantifier.kind == "a":
            for o in OBJECTS:
                phi = instantiate_ref(ref, o, OBJECTS)
                items.append((phi, brute_prob(r, phi)))
        else:
            for k in range(len(OBJECTS) + 1):
                for d in itertools.combinations(OBJECTS, k):
                    if not admitted(ref, d):
                        continue
                    p = brute_prob(r, exact_event(ref, d))
                    if p == 0:
                        continue
                    f = xi(ref, d, OBJECTS, semantic=sem)
                    items.append((f, p if sem else brute_prob(r, f)))
    items = [(f, p) for f, p in items if p > 0]
    z = sum(p for _, p in items)
    return [(f, p / z) for f, p in items]


@pytest.mark.parametrize("analysis", ["sem", "base"])
@pytest.mark.parametrize("task,seed,extra", [(t, s, e) for s, t in enumerate(TASKS) for e in (None,)]
                         + [("every red object", 7, "cube"), ("the one red cube", 8, "red")])
def test_expected_information_gain_equals_brute_force(task: str, seed: int, extra: str | None, analysis: str) -> None:
    b, r, ref = setup(task, seed, extra and f"a {extra}")
    h_now = brute_entropy(r)
    assert b.entropy() == pytest.approx(h_now, abs=1e-8)
    policy = Policy((1.0, 1.0), DecisionSettings(analysis))
    act = Act(PointAnswer(pointing=tuple(sorted(b.predict_referent(ref)) or ("o1",))), ref)
    actions = [act, *candidate_questions(ref, OBJECTS)]
    scores, h, updates = policy.score(b, actions)
    assert h == pytest.approx(h_now, abs=1e-8)
    for s in scores:
        action = s.action
        if isinstance(action, Act):
            if ref.quantifier.kind == "a":  # the set reading of `a`: its own test below
                continue
            answers = brute_answers(r, ExplorationQuestion(ref), analysis)  # r's candidate referents
        else:
            answers = brute_answers(r, action, analysis)
        expected = h_now - sum(p * brute_entropy(r, f) for f, p in answers)
        assert s.info_gain == pytest.approx(expected, abs=1e-8), s.text
        assert s.answers == len(answers), s.text


def test_act_information_gain_for_a_set_reading_equals_brute_force() -> None:
    b, r, ref = setup("a red cube", 3)
    policy = Policy((1.0, 1.0), DecisionSettings("sem"))
    act = Act(PointAnswer(pointing=("o1",)), ref)
    (score,), h_now, _ = policy.score(b, [act])
    items = []
    for k in range(1, 4):
        for d in itertools.combinations(OBJECTS, k):
            p = brute_prob(r, exact_event(ref, d))
            if p > 0:
                items.append((mk_and(*(instantiate_ref(ref, o, OBJECTS) for o in d)), p))
    z = sum(p for _, p in items)
    expected = brute_entropy(r) - sum(p / z * brute_entropy(r, f) for f, p in items)
    assert score.info_gain == pytest.approx(expected, abs=1e-8)
    # E[R] = 2·P(R̂ is all the satisfiers) − 1
    assert score.expected_reward == pytest.approx(2 * brute_prob(r, exact_event(ref, ("o1",))) - 1, abs=TOL)


@pytest.mark.parametrize("task,seed", [(t, s) for s, t in enumerate(TASKS)])
def test_candidate_referents_are_exactly_the_nonzero_subsets(task: str, seed: int) -> None:
    b, r, ref = setup(task, seed)
    if ref.quantifier.kind == "a":
        got = {c.objects: c.probability for c in single_satisfiers(b, ref)}
        want = {(o,): brute_prob(r, instantiate_ref(ref, o, OBJECTS)) for o in OBJECTS}
        want = {k: v for k, v in want.items() if v > 0}
    else:
        got = {c.objects: c.probability for c in satisfier_sets(b, ref)}
        want = {}
        for k in range(4):
            for d in itertools.combinations(OBJECTS, k):
                p = brute_prob(r, exact_event(ref, d)) if admitted(ref, d) else 0.0
                if p > 0:
                    want[d] = p
    assert set(got) == set(want)
    for d, p in want.items():
        assert got[d] == pytest.approx(p, abs=TOL)


def test_every_question_enumerates_only_what_delta_allows() -> None:
    """10 objects, Δ says exactly two are red and o1 is not: 36 answers, not 1,023 subsets."""
    objects = [f"o{i}" for i in range(1, 11)]
    b = Belief(objects, np.random.default_rng(0).normal(size=(10, 4)))
    ref = parse_refexpr("the two red objects")
    b.update(task_theory(ref, objects))
    b.update(mk_not(instantiate_ref(parse_refexpr("a red object"), "o1", objects)))
    policy = Policy((1.0, 1.0), DecisionSettings("sem"))
    (score,), _, updates = policy.score(b, [ExplorationQuestion(parse_refexpr("every red object"))])
    assert score.answers == 36 and updates == 36


def snapshot(b: Belief) -> tuple:
    return (b.vocabulary, b.delta, b.labels(), b.grounded_weights, b.marginals(), b.memory.all_y().tolist(),
            b.program(resolved=True))


@pytest.mark.parametrize("samples", [0, 5])
def test_hypothetical_answers_leave_the_belief_unchanged(samples: int) -> None:
    b, _, ref = setup("the one red cube", 1)
    before = snapshot(b)
    policy = Policy((0.2, 1.5), DecisionSettings("sem", eig_samples=samples), seed=3)
    decision = policy.decide(b, [Act(PointAnswer(pointing=("o2",)), ref), *candidate_questions(ref, OBJECTS)])
    assert decision.updates > 0
    assert snapshot(b) == before


def test_monte_carlo_is_seeded_and_exact_when_the_answer_is_certain() -> None:
    b, _, ref = setup("the one red cube", 2, "a red")  # red(o1) known: "is this red?" at o1 has one answer
    q = ClarificationQuestion(parse_refexpr("a red object"), pointing=("o1",))
    exact = Policy((1, 1), DecisionSettings("sem")).score(b, [q])[0][0]
    mc = Policy((1, 1), DecisionSettings("sem", eig_samples=4), seed=1).score(b, [q])[0][0]
    assert exact.answers == 1 and mc.info_gain == pytest.approx(exact.info_gain, abs=1e-12)
    qs = candidate_questions(ref, OBJECTS)
    a = [s.info_gain for s in Policy((1, 1), DecisionSettings("sem", eig_samples=3), seed=5).score(b, qs)[0]]
    c = [s.info_gain for s in Policy((1, 1), DecisionSettings("sem", eig_samples=3), seed=5).score(b, qs)[0]]
    assert a == c


# ---- costs ------------------------------------------------------------------------------------------

def test_cost_examples() -> None:
    the_one = ExplorationQuestion(parse_refexpr("the one red cube"))
    assert question_cost(the_one, Shown(pointing=("o3",))) == pytest.approx(0.3, abs=TOL)
    clar = ClarificationQuestion(parse_refexpr("a red object"), pointing=("o1",))
    assert render(clar) == "Before that, is this a red object? (points to o1)"
    assert question_cost(clar, Answer(False)) == pytest.approx(0.2, abs=TOL)
    two = ExplorationQuestion(parse_refexpr("the two starry green cubes"))
    assert question_cost(two, Shown(pointing=("o1", "o4"))) == pytest.approx(0.5, abs=TOL)
    for q, c in ((the_one, 0.3), (clar, 0.2), (two, 0.5)):
        assert expected_cost(q, 8) == pytest.approx(c, abs=TOL)
    every = ExplorationQuestion(parse_refexpr("every red cube"))
    assert expected_cost(every, 8) == pytest.approx(0.1 * 3.5 + 0.2, abs=TOL)
    assert question_cost(every, Shown(pointing=("o1", "o2", "o5"))) == pytest.approx(0.5, abs=TOL)


# ---- question generation ------------------------------------------------------------------------------

@pytest.mark.parametrize("mode", ["code", "subsets"])
@pytest.mark.parametrize("seed", range(6))
def test_question_generation_never_emits_a_forbidden_question(mode: str, seed: int) -> None:
    rng = random.Random(seed)
    labels = rng.sample(["red", "green", "starry", "dotted", "cube", "cylinder"], rng.randint(1, 3))
    det = rng.choice(["a", "every", "the one", "the two"])
    text = f"{det} {' '.join(labels)}"
    try:
        ref = parse_refexpr(text)
    except Exception:  # e.g. two nouns: not an expression of the fragment
        pytest.skip(f"{text!r} is not in the fragment")
    symbols = set(content_symbols(ref))
    objects = ["o1", "o2", "o3", "o4"]
    asked = set(rng.sample(candidate_questions(ref, objects, mode=mode), 2))
    qs = candidate_questions(ref, objects, asked, mode=mode)
    assert len(qs) == len(set(qs)) and not asked & set(qs)
    for q in qs:
        assert set(content_symbols(q.ref)) <= symbols, render(q)  # only symbols of r
        assert parse_message(render(q)) == q  # English round trip
        if isinstance(q, ClarificationQuestion):
            assert len(content_symbols(q.ref)) == 1 and q.ref.quantifier.kind == "a" and q.pointing[0] in objects
        elif q.ref != ref:  # never "the one cylinder", never "two green cylinders"
            assert q.ref.quantifier.kind in ("a", "every"), render(q)
    if mode == "code":
        assert len(exploration_questions(ref, mode)) <= 3
    assert len(clarification_questions(ref, objects)) == len(symbols) * len(objects)


def test_exploration_answer_round_trips() -> None:
    msg = Shown(pointing=("o2", "o5"))
    assert render(msg) == "Here it is. (points to o2, o5)"
    assert parse_message(render(msg)) == msg
    assert render(parse_message("No. Here it is.", pointing=("o1",))) == "No. Here it is. (points to o1)"


# ---- SARSA --------------------------------------------------------------------------------------------

def _decision(h: tuple[float, float]) -> Decision:
    c = CandidateScore(Act(PointAnswer(pointing=("o1",))), h[0], h[1], 0.0, 0.0, 1)
    return Decision(c, (c,), 0.0, 0)


def test_sarsa_update_on_a_hand_computed_two_step_episode() -> None:
    # θ = [1, 1], α = 0.1, γ = 0.99; a question (h = [0.5, −0.3], R = −0.3), then the act (h = [0.1, 0.6], R = +1)
    # step 1: Q = 0.2, Q' = 0.7, δ = −0.3 + 0.99·0.7 − 0.2 = 0.193, θ = [1.00965, 0.99421]
    # step 2: Q = 0.100965 + 0.596526 = 0.697491, δ = 0.302509, θ = [1.0126750900, 1.0123605400]
    policy = Policy((1.0, 1.0))
    trainer = SarsaTrainer(policy, SarsaParams(alpha=0.1, gamma=0.99))
    first, second = _decision((0.5, -0.3)), _decision((0.1, 0.6))
    trainer.update(first, -0.3, second)
    np.testing.assert_allclose(policy.theta, [1.00965, 0.99421], atol=1e-12)
    trainer.update(second, 1.0, None)
    np.testing.assert_allclose(policy.theta, [1.01267509, 1.01236054], atol=1e-12)
    np.testing.assert_allclose(trainer.deltas, [0.193, 0.302509], atol=1e-12)
    theta, delta = sarsa_update(np.array([1.0, 1.0]), np.array([0.5, -0.3]), -0.3, np.array([0.1, 0.6]), 0.1, 0.99)
    np.testing.assert_allclose(theta, [1.00965, 0.99421], atol=1e-12)


def test_greedy_ties_go_to_the_first_candidate_and_epsilon_explores() -> None:
    b, _, ref = setup("the one red cube", 4)
    acts = [Act(PointAnswer(pointing=("o1",)), ref), Act(PointAnswer(pointing=("o1",)), ref)]
    assert Policy((1, 1)).decide(b, acts).chosen.action is acts[0]
    qs = candidate_questions(ref, OBJECTS)
    picks = {Policy((1, 1), seed=s).decide(b, qs, epsilon=1.0).action for s in range(8)}
    assert len(picks) > 1
