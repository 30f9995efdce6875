"""The three SARSA trainers: one step each against a hand computation, algorithm2's step never overshoots,
and short training runs with each (finite θ, same bytes twice, the trainer named in the outputs)."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

from itl.cli import main
from itl.dialogue.actions import Act
from itl.dialogue.policy import CandidateScore, Decision, Policy
from itl.dialogue.sarsa import (
    DEFAULT_TRAINER,
    TRAINER_DEFAULTS,
    TRAINERS,
    CodeTrainer,
    SarsaParams,
    SarsaTrainer,
    algorithm2_update,
    make_trainer,
    safe_step_size,
    sarsa_update,
    td_error,
)
from itl.errors import ItlError
from itl.experiments.protocols.base import TRAINER, reading_text
from itl.experiments.protocols.dialogue import DialogueConfig, theta_summary, train_agent
from itl.experiments.run.runner import run_experiment
from itl.language import parse_refexpr
from itl.language.messages import ExplorationQuestion, PointAnswer


def _act(h: tuple[float, float]) -> CandidateScore:
    return CandidateScore(Act(PointAnswer(pointing=("o1",))), h[0], h[1], 0.0, 0.0, 1)


def _question(h: tuple[float, float]) -> CandidateScore:
    return CandidateScore(ExplorationQuestion(ref=parse_refexpr("the one red cube")), h[0], h[1], 0.0, 0.1, 2)


def _decision(chosen: CandidateScore, *others: CandidateScore) -> Decision:
    return Decision(chosen, (chosen, *others), 0.0, 0)


def test_the_settings_default_is_the_trainers_and_the_code_values_are_secure_yaml() -> None:
    assert TRAINER.default == DEFAULT_TRAINER == "code" and set(TRAINER.choices) == set(TRAINERS)
    code = TRAINER_DEFAULTS["code"]
    assert (code.alpha, code.gamma, code.epsilon, code.theta0) == (0.1, 0.99, 0.0, (0.2, 1.5))  # exact: configured defaults
    assert DialogueConfig(trainer="code").sarsa_params() == SarsaParams(0.1, 0.99, 0.0)
    assert DialogueConfig().sarsa_params() == SarsaParams(0.1, 0.99, 0.0)  # the default trainer's
    assert DialogueConfig(trainer="plain").sarsa_params() == SarsaParams(0.1, 0.99, 0.1)
    assert DialogueConfig(trainer="code", epsilon=0.2).sarsa_params().epsilon == 0.2  # exact: the configured value
    with pytest.raises(ItlError, match="trainer 'adam' is not one of"):
        DialogueConfig(trainer="adam")
    with pytest.raises(ItlError, match="algorithm2 needs α ≤ 1"):
        DialogueConfig(trainer="algorithm2", alpha=1.5)


def test_plain_and_algorithm2_one_step_by_hand() -> None:
    # θ = [1, 1], α = 0.1, γ = 0.9; a question h = [2, −0.5], R = −0.5, then h' = [0.5, 0.2]:
    # Q = 1.5, Q' = 0.7, δ = −0.5 + 0.63 − 1.5 = −1.37
    # plain: θ + 0.1·(−1.37)·h = [0.726, 1.0685]
    # algorithm2: c = ‖h‖² − γ·h·h' = 4.25 − 0.9·0.9 = 3.44, α_t = 0.1 / 3.44
    h, h_next = np.array([2.0, -0.5]), np.array([0.5, 0.2])
    theta, delta = sarsa_update(np.array([1.0, 1.0]), h, -0.5, h_next, 0.1, 0.9)
    np.testing.assert_allclose(theta, [0.726, 1.0685], atol=1e-12)
    assert delta == pytest.approx(-1.37, abs=1e-12)
    assert safe_step_size(h, h_next, 0.1, 0.9) == pytest.approx(0.1 / 3.44, abs=1e-15)
    theta, delta = algorithm2_update(np.array([1.0, 1.0]), h, -0.5, h_next, 0.1, 0.9)
    np.testing.assert_allclose(theta, [1 - 0.274 / 3.44, 1 + 0.0685 / 3.44], atol=1e-12)
    assert delta == pytest.approx(-1.37, abs=1e-12)
    # small features keep the printed step: ‖h‖² = 0.25 + 0.09, c < 1 → α
    assert safe_step_size(np.array([0.5, -0.3]), None, 0.1, 0.99) == 0.1  # exact: α / max(1, |c|) with |c| < 1 is α


def test_the_first_question_overshoots_under_plain_but_not_under_algorithm2() -> None:
    # the known problem: θ0 = [1, 1], the act after an exploration question with I = 5.5 (end of episode, R = 1):
    # δ = 1 − 6.3 = −5.3; plain: δ after = δ·(1 − 0.1·30.89) = +11.0717 (sign flips, θ1 = 1 − 2.915 < 0)
    # algorithm2: α_t = 0.1 / 30.89, δ after = δ·(1 − 0.1) = −4.77
    theta0, h = np.array([1.0, 1.0]), np.array([5.5, 0.8])
    plain, _ = sarsa_update(theta0, h, 1.0, None, 0.1, 0.99)
    assert td_error(plain, h, 1.0, None, 0.99) == pytest.approx(11.0717, abs=1e-10) and plain[0] < 0
    safe, _ = algorithm2_update(theta0, h, 1.0, None, 0.1, 0.99)
    assert td_error(safe, h, 1.0, None, 0.99) == pytest.approx(-4.77, abs=1e-12)
    np.testing.assert_allclose(safe, theta0 + 0.1 / 30.89 * -5.3 * h, atol=1e-15)


finite = st.floats(-7.0, 7.0, allow_nan=False)


@given(h=st.tuples(finite, finite), h_next=st.none() | st.tuples(finite, finite),
       theta=st.tuples(st.floats(-10, 10), st.floats(-10, 10)), reward=st.floats(-100, 100),
       alpha=st.floats(1e-3, 1.0), gamma=st.floats(0.0, 1.0))
def test_algorithm2_never_flips_the_td_errors_sign(h, h_next, theta, reward, alpha, gamma) -> None:
    h, theta = np.array(h), np.array(theta)
    nxt = None if h_next is None else np.array(h_next)
    before = td_error(theta, h, reward, nxt, gamma)
    after_theta, delta = algorithm2_update(theta, h, reward, nxt, alpha, gamma)
    after = td_error(after_theta, h, reward, nxt, gamma)
    assert delta == before
    tol = 1e-9 * (1 + abs(before) + float(np.abs(theta).sum()) * 10)
    assert after * math.copysign(1.0, before) >= -tol  # never past the target
    c = float(h @ h) - (0.0 if nxt is None else gamma * float(h @ nxt))
    if c >= 0:  # always at the episode's end: the same sample's error shrinks
        assert abs(after) <= abs(before) + tol
    assert abs(after) <= (1 + alpha) * abs(before) + tol


def test_code_trainer_first_adam_step_target_theta_and_no_update_after_the_act() -> None:
    # θ = θ0 = [0.2, 1.5]; a question h = [2, −0.5], R = −0.5; at b' the act h = [0.5, 0.6] (Q⁻ = 1.0) and a
    # question h = [1, −0.2] (Q⁻ = −0.1): target = −0.5 + 0.99·1.0 = 0.49, Q = 0.4 − 0.75 = −0.35, δ = 0.84,
    # gradient of (Q − target)² = −2δh = [−3.36, 0.84]; Adam's first step: m̂ = g, v̂ = g², θ −= 0.1·g/(|g| + 1e-8)
    policy = Policy((0.2, 1.5))
    trainer = CodeTrainer(policy, SarsaParams(0.1, 0.99, 0.0))
    asked = _decision(_question((2.0, -0.5)))
    following = _decision(_act((0.5, 0.6)), _question((1.0, -0.2)))
    trainer.update(asked, -0.5, following)
    step = [0.1 * 3.36 / (3.36 + 1e-8), -0.1 * 0.84 / (0.84 + 1e-8)]
    np.testing.assert_allclose(policy.theta, [0.2 + step[0], 1.5 + step[1]], rtol=0, atol=1e-15)
    assert trainer.deltas == [pytest.approx(0.84, abs=1e-12)] and trainer.updates == 1
    np.testing.assert_array_equal(trainer.target, [0.2, 1.5])  # not yet copied
    # the second target still uses θ⁻ = θ0 (Q⁻ of the act 1.0, not θ's 0.99): δ = 0.49 − θ·h ≈ 0.49 + 0.1 = 0.59
    trainer.update(asked, -0.5, following)
    assert trainer.deltas[1] == pytest.approx(0.49 - float(np.array([0.2 + step[0], 1.5 + step[1]]) @ [2.0, -0.5]),
                                              abs=1e-12)
    assert trainer.deltas[1] == pytest.approx(0.59, abs=1e-7)
    # after the act: nothing moves (no step, no count, no Adam moment)
    theta, moments = policy.theta.copy(), (trainer.adam.m.copy(), trainer.adam.t)
    trainer.update(_decision(_act((0.5, 0.6))), 1.0, None)
    np.testing.assert_array_equal(policy.theta, theta)
    assert trainer.updates == 2 and trainer.adam.t == moments[1] and len(trainer.deltas) == 2
    np.testing.assert_array_equal(trainer.adam.m, moments[0])


def test_code_trainer_copies_the_target_every_five_updates() -> None:
    policy = Policy((0.2, 1.5))
    trainer = make_trainer("code", policy, DialogueConfig(trainer="code").sarsa_params())
    asked, following = _decision(_question((2.0, -0.5))), _decision(_act((0.5, 0.6)))
    copied = np.array([0.2, 1.5])
    for k in range(1, 11):
        trainer.update(asked, -0.5, following)
        if k % 5 == 0:
            copied = policy.theta.copy()
        else:
            assert not np.array_equal(policy.theta, copied)
        np.testing.assert_array_equal(trainer.target, copied)
    assert trainer.updates == 10
    # a task ending on a question (a turn limit) bootstraps nothing: target = R
    before = policy.theta.copy()
    trainer.update(asked, -0.5, None)
    assert trainer.deltas[-1] == pytest.approx(-0.5 - float(before @ [2.0, -0.5]), abs=1e-12)


def test_make_trainer_names() -> None:
    p = Policy((1.0, 1.0))
    assert [make_trainer(n, p, SarsaParams()).name for n in TRAINERS] == list(TRAINERS)
    assert isinstance(make_trainer("algorithm2", p, SarsaParams()), SarsaTrainer)
    with pytest.raises(ItlError, match="trainer 'x'"):
        make_trainer("x", p, SarsaParams())


@pytest.mark.parametrize("trainer", TRAINERS)
def test_short_training_is_finite_and_deterministic(trainer) -> None:
    cfg = DialogueConfig(runs=1, train_tasks=5, scenes="synthetic", objects=(4, 5), trainer=trainer)
    theta, trajectory = train_agent(cfg, 0, "sem")
    assert len(trajectory) == 5 and all(math.isfinite(x) for x in theta)
    again_theta, again = train_agent(cfg, 0, "sem")
    assert again_theta == theta and again.to_csv(index=False) == trajectory.to_csv(index=False)


def test_a_non_default_trainer_is_named_in_the_reading_theta_csv_and_summary(tmp_path) -> None:
    cfg = DialogueConfig(runs=1, tasks=1, train_tasks=2, scenes="synthetic", agents=("sem",), objects=(4, 5),
                         trainer="algorithm2")
    assert "theta=train, f1=first" in reading_text(cfg) and reading_text(cfg).endswith("trainer=algorithm2")
    assert DialogueConfig().reading()["trainer"] == "code"  # named: away from plain, what results used before
    assert "trainer" not in DialogueConfig(trainer="plain").reading() and "trainer" not in DialogueConfig(
        theta="thesis", trainer="code").reading()
    run_experiment(cfg, tmp_path / "a", progress=False)
    theta = pd.read_csv(tmp_path / "a" / "theta.csv")
    assert list(theta.columns)[-1] == "trainer" and set(theta["trainer"]) == {"algorithm2"}
    summary = pd.read_csv(tmp_path / "a" / "theta_summary.csv")
    assert list(summary["agent"]) == ["sem"] and list(summary["trainer"]) == ["algorithm2"]
    assert summary["theta_info_mean"].iloc[0] == pytest.approx(theta["theta_info"].iloc[0], abs=1e-12)
    assert (summary["thesis_theta_info"].iloc[0], summary["thesis_theta_reward"].iloc[0]) == (0.2, 1.5)  # exact: the thesis constants read back from the CSV
    assert "trainer=algorithm2" in (tmp_path / "a" / "traces.txt").read_text()


def test_theta_summary_by_hand() -> None:
    theta = pd.DataFrame({"run": [0, 0, 1, 1], "agent": ["sem", "mix1", "sem", "mix1"],
                          "theta_info": [0.1, 1.0, 0.3, 2.0], "theta_reward": [1.0, 0.0, 2.0, 0.0]})
    s = theta_summary(theta, "code").set_index("agent")
    assert list(s.index) == ["sem", "mix1"] and set(s["trainer"]) == {"code"} and list(s["runs"]) == [2, 2]
    assert s.loc["sem", "theta_info_mean"] == pytest.approx(0.2, abs=1e-15)
    assert s.loc["sem", "theta_info_sd"] == pytest.approx(math.sqrt(0.02), abs=1e-15)  # (0.1² + 0.1²) / (2 − 1)
    assert s.loc["sem", "theta_reward_sd"] == pytest.approx(math.sqrt(0.5), abs=1e-15)
    assert s.loc["mix1", "theta_reward_sd"] == 0.0  # exact: the sd of equal values is 0
    assert (s.loc["sem", "thesis_theta_info"], s.loc["sem", "thesis_theta_reward"]) == (0.2, 1.5)  # exact: the thesis constants
    assert math.isnan(s.loc["mix1", "thesis_theta_info"])  # the thesis gives the mixed agents no θ


def test_itl_train_takes_the_trainer(tmp_path) -> None:
    out = tmp_path / "t"
    assert main(["train", "dialogue", "--agent", "sem", "--tasks", "2", "--scenes", "synthetic", "--objects", "4-5",
                 "--trainer", "code", "--no-progress", "--out", str(out)]) == 0
    written = json.loads((out / "theta.json").read_text())
    assert written["config"]["trainer"] == "code"
    cfg = DialogueConfig(runs=1, train_tasks=2, scenes="synthetic", objects=(4, 5), trainer="code")
    assert written["theta"]["sem"] == pytest.approx(train_agent(cfg, 0, "sem")[0], abs=0)
