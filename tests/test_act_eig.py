"""The act's expected information gain per expression (reading ``act-eig``) and the known basket (``basket``)."""

import numpy as np
import pytest

from itl.analysis.reference import xi
from itl.dialogue.actions import Act
from itl.dialogue.answers import PerExpression, referent_formula
from itl.dialogue.move_values import move_act_answers
from itl.dialogue.policy import THESIS_THETA, DecisionSettings, Policy
from itl.interaction import Agent, SimulatedTeacher, Stream
from itl.interaction.env import make_env
from itl.interaction.move_tasks import PutTask
from itl.interaction.question_policy import EigQuestions, NeverAsk
from itl.interaction.scenes import synthetic_world
from itl.interaction.world import World
from itl.language.messages import THE_BASKET
from itl.logic.formula import Atom, RefExpr, Var
from itl.logic.model import Model
from itl.logic.quantifiers import Quantifier
from itl.reasoning.entropy import binary_entropy
from tests.test_rearrangement_eig import designations, session_for

TOL = 1e-9


def brute_expression_gain(belief, ref):
    """One expression's I by brute force: every object set D (scene order) with CON(D is r's referent) > 0,
    each answer adding ξ(r, D) (ξ_sem) with P = CON(D is r's referent) normalised; H of each answer by a
    hypothetical update of the belief."""
    objects = belief.objects
    items = []
    for d in designations(ref, objects):
        event = referent_formula(ref, d, objects, "member")
        if event is None:
            continue
        p = belief.con(event)
        if p > 0.0:
            items.append((xi(ref, d, objects, semantic=True), p))
    total = sum(p for _, p in items)
    h0 = belief.entropy("grounded")
    return h0 - sum(p / total * belief.hypothetical(f).entropy("grounded") for f, p in items)


def act_score(session, act_eig):
    policy = EigQuestions(Policy(THESIS_THETA["sem"], DecisionSettings("sem", act_eig=act_eig)))
    policy.choose(session.situation(session.candidates()))
    act = policy.last.candidates[0]
    assert isinstance(act.action, Act)
    return act, policy.last


@pytest.mark.parametrize("seed", [0, 3, 5, 7])
def test_mean_is_the_mean_of_each_expressions_gain_by_brute_force(seed):
    agent, _, task = session_for(seed)
    session = agent.session
    b = session.decision_belief()
    want = 0.5 * (brute_expression_gain(b, task.target) + brute_expression_gain(b, task.landmark))
    mean, _ = act_score(session, "mean")
    pairs, _ = act_score(session, "pairs")
    assert mean.info_gain == pytest.approx(want, abs=TOL)
    assert mean.expected_reward == pytest.approx(pairs.expected_reward, rel=1e-9, abs=1e-12)  # E[R] of the act does not depend on the reading


def test_mean_answers_are_each_expressions_own_candidates():
    agent, _, task = session_for(3)
    b = agent.session.decision_belief()
    got = move_act_answers(b, task.target, task.landmark, "sem", "mean")
    assert isinstance(got, PerExpression) and len(got.groups) == 2
    for group, ref in zip(got.groups, (task.target, task.landmark), strict=True):
        assert sum(a.probability for a in group) == pytest.approx(1.0, abs=TOL)
        # every answer concerns its own expression only: its formula mentions no other restrictor
        own = {a.pred for a in ref.rstr.atoms()}
        assert all({a.pred for a in ans.formula.atoms()} <= own for ans in group)
    known = move_act_answers(b, task.target, task.landmark, "sem", "mean", landmark_known=True)
    assert known.groups[1] == () and known.groups[0] == got.groups[0]


def test_mean_is_the_default_and_pairs_differs():
    agent, _, task = session_for(0)
    b = agent.session.decision_belief()
    assert DecisionSettings().act_eig == "mean"
    assert move_act_answers(b, task.target, task.landmark, "sem") == move_act_answers(
        b, task.target, task.landmark, "sem", "mean")
    assert move_act_answers(b, task.target, task.landmark, "sem") != move_act_answers(
        b, task.target, task.landmark, "sem", "pairs")


def put_session(seed: int, known: bool):
    """A sem agent at the start of "Put the red cube inside the basket." on a synthetic scene whose first
    object plays the basket (the scene's own labels plus ``basket``)."""
    for s in range(seed, seed + 50):
        w = synthetic_world(0, s, 4)
        basket, rest = w.objects[0], w.objects[1:]
        reds = [o for o in rest if o in w.model.unary.get("red", frozenset())]
        if len(reds) == 1:
            break
    unary = {p: frozenset(v - {basket}) for p, v in w.model.unary.items()}
    unary["basket"] = frozenset({basket})
    world = World(0, Model(w.objects, unary, w.model.binary), w.embeddings, bboxes=w.bboxes)
    x = Var("x")
    target = RefExpr(Quantifier("the", 1), x, Atom("red", (x,)))
    task = PutTask.put(0, 0, target, known_landmark=known)
    agent = Agent.make("sem", questions=NeverAsk())
    env = make_env(Stream({0: world}, [task]), SimulatedTeacher())
    instruction, info = env.reset()
    agent.begin(instruction, info)
    return agent, basket


@pytest.mark.parametrize("act_eig", ["mean", "pairs"])
def test_fixed_basket_is_certain_never_asked_and_adds_no_entropy(act_eig):
    agent, basket = put_session(0, known=True)
    session = agent.session
    b = session.decision_belief()
    assert session.landmark_known
    marginals = b.marginals("grounded")
    for o in b.objects:
        assert marginals[f"basket({o})"] == (1.0 if o == basket else 0.0)
    # H has no basket term: the same sum over the other atoms
    others = [a for a in b.atoms() if not a.startswith("basket(")]
    assert len(others) < len(b.atoms())
    h_others = float(binary_entropy(np.array([marginals[a] for a in others])).sum())
    assert b.entropy("grounded") == pytest.approx(h_others, abs=TOL)
    questions = session.candidates()
    assert questions and all(q.ref.rstr != THE_BASKET.rstr for q in questions)
    assert not any("basket" in {a.pred for a in q.ref.rstr.atoms()} for q in questions)
    act, decision = act_score(session, act_eig)
    assert len(decision.candidates) == 1 + len(questions)
    assert not any("basket" in c.text for c in decision.candidates[1:])
    if act_eig == "mean":  # the known basket gains 0 and counts in the mean (the authors' averaging)
        assert act.info_gain == pytest.approx(0.5 * brute_expression_gain(b, session.target), abs=TOL)


def test_grounded_basket_is_uncertain_and_asked_about():
    agent, basket = put_session(0, known=False)
    session = agent.session
    assert not session.landmark_known
    assert any("basket" in {a.pred for a in q.ref.rstr.atoms()} for q in session.candidates())
