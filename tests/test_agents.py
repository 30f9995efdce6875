"""π_sem and π_base differ exactly in the analysis they store; priors reach the belief."""

import numpy as np

from itl.interaction.agent import Agent
from itl.interaction.world import World
from itl.language.messages import Correct, NoHereItIs, PointAnswer, ShowMe
from itl.language.parser import parse_refexpr
from itl.logic.formula import content_symbols
from itl.logic.model import Model


def _world():
    objects = ("o1", "o2", "o3")
    model = Model(objects, {"red": frozenset({"o2", "o3"}), "cube": frozenset({"o2"})})
    x = np.array([[0.9, 0.1, 0.2], [0.1, 0.8, 0.3], [0.2, 0.7, 0.9]])
    return World(0, model, x)


def test_sem_stores_consequences_base_does_not():
    ref = parse_refexpr("the one red cube")
    labels = {}
    for name in ("sem", "base"):
        agent = Agent.make(name)
        agent.start_scene(_world())
        agent.instruction = ShowMe(ref)  # the task the reply answers
        agent.observe(PointAnswer(pointing=("o1",)), NoHereItIs(pointing=("o2",)), {})
        labels[name] = agent.belief.labels()
        assert abs(labels[name]["red(o2)"] - 1) < 1e-12 and abs(labels[name]["cube(o2)"] - 1) < 1e-12
    # ξ_sem: ¬(red ∧ cube) for o1, o3 ⇒ P(red | ·) = (1/4)/(3/4) = 1/3 under base weights 0.5
    assert abs(labels["sem"]["red(o1)"] - 1 / 3) < 1e-12
    # ξ_base: nothing about o1
    assert abs(labels["base"]["red(o1)"] - 1 / 2) < 1e-12


def test_correct_keeps_own_pointing_and_priors_apply():
    from itl.analysis.task import task_theory
    from itl.logic.semantics import candidates

    ref = parse_refexpr("a red object")
    for reading in ("member", "set"):
        agent = Agent.make("base", priors={"red": 0.7}, a_referent=reading)
        agent.start_scene(_world())
        assert content_symbols(ref) == ["red"]
        pointed = agent.predict(ref)
        assert agent.belief.base_weights["red(o1)"] == 0.7  # exact: the configured prior read back
        in_map = candidates(ref, agent.belief.map_model("grounded", given=task_theory(ref, agent.belief.objects)))
        if reading == "member":
            assert len(pointed) == 1 and pointed <= in_map
        else:  # every satisfier of the MAP model
            assert pointed == in_map and len(pointed) >= 1
        agent.instruction = ShowMe(ref)  # the task the reply answers
        agent.observe(PointAnswer(pointing=tuple(pointed)), Correct(), {})
        for o in pointed:
            assert abs(agent.belief.labels()[f"red({o})"] - 1.0) < 1e-12
        assert agent.updates == 1
