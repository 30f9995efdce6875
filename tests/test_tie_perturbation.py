"""No decision depends on float noise: the seeded protocols give the same outputs when every score the
tie rule compares is perturbed by ±1e-13 (relative) and its candidates are scanned in reverse — identical on
this machine's arithmetic, and equivalent under the reproducibility contract (docs/method.md,
"Reproducibility") on another CPU's, emulated by tests/other_cpu.py (libm, BLAS and torch results perturbed
by up to 1e-14, deterministically).

The perturbation lives inside itl.ties' comparison only (recorded Q values, posteriors and CSVs are
untouched), so any difference in the outputs is a decision that float noise could flip.  The first
test shows the hook flips a naive float argmax on a real decision of the rearrangement protocol.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from pathlib import Path

import pytest

from itl.dialogue.policy import THESIS_THETA, DecisionSettings, Policy
from itl.experiments.protocols.dialogue import DialogueConfig
from itl.experiments.protocols.fruit import FruitConfig
from itl.experiments.protocols.rearrangement import RearrangementConfig
from itl.experiments.protocols.resolution import ResolutionConfig
from itl.experiments.report.equivalence import EQUIVALENT, IDENTICAL, compare_text_files
from itl.experiments.run.runner import run_experiment
from itl.interaction.question_policy import EigQuestions
from itl.ties import best_index, counts, perturbed, tie
from tests.other_cpu import other_cpu
from tests.test_chat_dialogue import chat, oracle_env, show_me, typed, world
from tests.test_chat_dialogue import scene as scene  # noqa: F401 - the fixture
from tests.test_rearrangement_eig import choose, session_for
from tests.test_ties import naive_argmax


def test_the_hook_flips_a_naive_argmax_on_a_protocol_decision() -> None:
    """The rearrangement session of the issue: two questions with equal answers and costs."""
    policy = EigQuestions(Policy(THESIS_THETA["sem"], DecisionSettings("sem")))
    agent, _, _ = session_for(3, "sem", policy=policy)
    choose(agent.session, policy)
    qs = [c.q for c in policy.last.candidates]
    m = max(qs)
    assert sum(tie(q, m) for q in qs) >= 2  # a tie in exact arithmetic
    naive, rule = set(), set()
    for seed in range(12):
        with perturbed(seed, 1e-13):
            naive.add(naive_argmax(qs))
            rule.add(best_index(qs, context="test"))
    assert len(naive) >= 2 and rule == {best_index(qs, context="test")}
    assert policy.last.chosen is policy.last.candidates[rule.pop()]


PROTOCOLS = {
    "resolution": ResolutionConfig(runs=2, tasks=4, tasks_per_scene=2, objects=(4, 5), scenes="synthetic", seed=2,
                                   a_referent="member"),  # "a": point at the likeliest member
    "dialogue": DialogueConfig(runs=2, tasks=2, train_tasks=2, scenes="synthetic", agents=("sem", "base"),
                               objects=(4, 5)),
    "rearrangement": RearrangementConfig(runs=2, tasks=3, objects=(5, 6), scenes="synthetic", seed=1),
    "fruit": FruitConfig(runs=1),
}


def outputs(out: Path) -> dict[str, str]:
    """Every file a run wrote but its wall-clock timing and its pictures (their data are in the CSVs)."""
    return {str(p.relative_to(out)): p.read_text() for p in sorted(out.rglob("*"))
            if p.is_file() and p.name != "timing.json" and p.suffix not in (".png", ".sha256")}


@pytest.fixture(scope="module")
def plain_runs(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], dict[str, str]]:
    """Each protocol's outputs on this machine's arithmetic without the hook, run once for both arithmetics."""
    done: dict[str, dict[str, str]] = {}

    def run(name: str) -> dict[str, str]:
        if name not in done:
            before = counts()
            out = tmp_path_factory.mktemp(f"plain-{name}")
            run_experiment(PROTOCOLS[name], out, progress=False)
            assert counts()["decisions"] > before["decisions"]  # the protocol's decisions went through the rule
            done[name] = outputs(out)
        return done[name]

    return run


def arithmetic(name: str) -> contextlib.AbstractContextManager:
    """This machine's arithmetic, or another CPU's (tests/other_cpu.py)."""
    return other_cpu(seed=5) if name == "other-cpu" else contextlib.nullcontext()


def judge(plain: dict[str, str], noisy: dict[str, str], arithmetic: str) -> None:
    """On this machine the hook touches comparisons only, so every file is identical; on another CPU's
    arithmetic every file is equivalent under the contract (docs/method.md, "Reproducibility")."""
    assert set(plain) == set(noisy)
    verdicts = [compare_text_files(file, text, noisy[file]) for file, text in plain.items()]
    wanted = (IDENTICAL,) if arithmetic == "native" else (IDENTICAL, EQUIVALENT)
    assert all(v.status in wanted for v in verdicts), "\n".join(v.line() for v in verdicts if v.status not in wanted)


@pytest.mark.parametrize("arithmetic_name", ["native", "other-cpu"])
@pytest.mark.parametrize("name", list(PROTOCOLS))
def test_protocol_outputs_do_not_depend_on_float_noise(name: str, arithmetic_name: str, plain_runs,
                                                       tmp_path: Path) -> None:
    """The tie hook (±1e-13 inside every comparison, candidates scanned in reverse), alone or on top of another
    CPU's arithmetic, changes no decision: a decision that survives both does not depend on float noise."""
    plain = plain_runs(name)
    assert "results.csv" in plain
    with arithmetic(arithmetic_name) as cpu, perturbed(seed=7, scale=1e-13):
        run_experiment(PROTOCOLS[name], tmp_path / "perturbed", progress=False)
    assert cpu is None or cpu.hits
    judge(plain, outputs(tmp_path / "perturbed"), arithmetic_name)


TEXTS = ("Show me every cube.", "Show me a red object.", "Show me the one red cube.", "Show me every cylinder.")


def chat_transcript(scene: Path, tmp_path: Path) -> list[str]:
    """The chat's lines and final belief, the person answering as the oracle does."""
    w = world()
    s = chat(scene, tmp_path)
    lines: list[str] = []
    for text in TEXTS:
        env = oracle_env(w, [show_me(0, w, text)])
        env.reset(seed=0)
        r = s.say(text)
        lines += r.lines
        while True:
            reply, _, terminated, _, _ = env.step(r.said)
            r = s.say(typed(reply))
            lines += r.lines
            if terminated:
                break
    lines += [repr(f) for f, _ in s.belief.delta] + [repr(sorted(s.belief.grounded_weights.items()))]
    s.close()
    return [line.replace(str(tmp_path), "OUT") for line in lines]  # the pictures' folder aside


@pytest.mark.parametrize("arithmetic_name", ["native", "other-cpu"])
def test_scripted_chat_does_not_depend_on_float_noise(scene, tmp_path: Path, arithmetic_name: str) -> None:  # noqa: F811
    plain = chat_transcript(scene, tmp_path / "plain")
    with arithmetic(arithmetic_name), perturbed(seed=11, scale=1e-13):
        noisy = chat_transcript(scene, tmp_path / "perturbed")
    assert any(line.startswith("learner: Before that") for line in plain)  # the policy asked
    judge({"transcript": "\n".join(plain)}, {"transcript": "\n".join(noisy)}, arithmetic_name)
