"""Three readings of where the thesis and the authors' code differ: the atoms H[b] sums over (entropy_scope), the
label earlier objects get for a new symbol (new_symbol_label) and the rearrangement instructions' quantifiers
(move_quantifiers).  Entropies are checked against brute-force model enumeration."""

from __future__ import annotations

import json
import math
from collections import Counter

import numpy as np
import pytest

from itl.analysis.task import task_theory
from itl.belief import Belief
from itl.dialogue.actions import Act
from itl.dialogue.answers import question_answers
from itl.dialogue.policy import DecisionSettings, Policy
from itl.dialogue.quantities import belief_entropy
from itl.dialogue.questions import candidate_questions
from itl.errors import ItlError
from itl.experiments.protocols.dialogue import DialogueConfig
from itl.experiments.protocols.rearrangement import RearrangementConfig
from itl.experiments.protocols.resolution import ResolutionConfig
from itl.interaction.move_tasks import sample_move_task
from itl.interaction.question_policy import EigQuestions, Situation
from itl.interaction.scenes import synthetic_world
from itl.interaction.tasks import sample_refexpr
from itl.language import parse_refexpr
from itl.language.messages import PointAnswer
from itl.logic.atoms import atom_key
from itl.logic.enumeration import weighted_marginals
from itl.logic.formula import Atom
from itl.logic.semantics import candidates
from itl.logic.simplify import mk_or

TOL = 1e-9
OBJECTS = ["o1", "o2", "o3"]
TASK = "the one red cube"


def h_bernoulli(p: float) -> float:
    return 0.0 if p <= 0.0 or p >= 1.0 else -(p * math.log(p) + (1 - p) * math.log(1 - p))


def brute_entropy(b: Belief, symbols: list[str] | None) -> float:
    """Σ H_B(CON_{w_g}(A | b)) over the atoms of ``symbols`` (all grounded atoms if None), marginals by
    enumerating the models of Δ."""
    atoms = b.atoms()
    _, marg = weighted_marginals(b.delta_formula(), atoms, b.weights("grounded"))
    keep = set(b.vocabulary if symbols is None else symbols)
    return sum(h_bernoulli(float(marg[atom_key(p, o)])) for o in b.objects for p in b.vocabulary if p in keep)


def small_belief() -> tuple[Belief, object]:
    """A belief after "Show me the one red cube." that also knows blue (from an earlier scene's answer), tied to
    red in this scene by blue(o1) ∨ red(o1), so that an answer about red moves blue's labels too."""
    rng = np.random.default_rng(3)
    b = Belief(["p1", "p2"], rng.normal(size=(2, 3)), tau=0.7)
    b.update(Atom.from_key("blue(p1)"), source="earlier")
    b.new_scene(OBJECTS, rng.normal(size=(3, 3)))
    ref = parse_refexpr(TASK)
    b.update(task_theory(ref, OBJECTS), source=TASK)
    b.update(mk_or(Atom.from_key("blue(o1)"), Atom.from_key("red(o1)")), source="o1 is blue or red")
    return b, ref


def test_task_scope_entropy_equals_brute_force_over_the_task_symbols():
    b, ref = small_belief()
    assert set(b.vocabulary) == {"blue", "red", "cube"}
    task = ["red", "cube"]
    h_task = belief_entropy(b, "marginals", task)
    assert h_task == pytest.approx(brute_entropy(b, task), abs=TOL)
    assert belief_entropy(b) == pytest.approx(brute_entropy(b, None), abs=TOL)
    assert belief_entropy(b) - h_task == pytest.approx(brute_entropy(b, ["blue"]), abs=TOL)
    assert brute_entropy(b, ["blue"]) > 0.1  # the scopes differ on this belief
    w = b.weights("grounded")
    by_weights = sum(h_bernoulli(w[atom_key(p, o)]) for o in OBJECTS for p in task)
    assert belief_entropy(b, "weights", task) == pytest.approx(by_weights, abs=TOL)


def test_task_scope_eig_equals_brute_force_and_all_is_unchanged():
    b, ref = small_belief()
    task = ("red", "cube")
    questions = candidate_questions(ref, b.objects)
    act = Act(PointAnswer(pointing=tuple(sorted(b.predict_referent(ref)))), ref)
    scores, h_now, _ = Policy((1.0, 1.0), DecisionSettings("sem", entropy_scope="task")).score(
        b, [act, *questions], symbols=task)
    assert h_now == pytest.approx(brute_entropy(b, list(task)), abs=TOL)
    for q, s in zip(questions, scores[1:], strict=True):
        answers = question_answers(b, q, "sem")
        total = sum(a.probability for a in answers)
        expected = sum(a.probability / total * brute_entropy(b.hypothetical(a.formula), list(task)) for a in answers)
        assert s.info_gain == pytest.approx(h_now - expected, abs=1e-8)
    # under `all` the symbols are ignored: exactly the decision made without them
    plain = Policy((1.0, 1.0), DecisionSettings("sem", entropy_scope="all"))
    with_symbols, h_all, _ = plain.score(b, [act, *questions], symbols=task)
    without, h_all2, _ = plain.score(b, [act, *questions])
    assert h_all == h_all2 == belief_entropy(b)
    assert [s.info_gain for s in with_symbols] == [s.info_gain for s in without]
    assert any(abs(a.info_gain - c.info_gain) > 1e-6 for a, c in zip(scores, without, strict=True))


def test_situation_symbols_and_the_eig_policy_pass_them():
    b, ref = small_belief()
    other = parse_refexpr("every blue cylinder")
    act = Act(PointAnswer(pointing=("o1",)), ref)
    situation = Situation(b, act, candidate_questions(ref, b.objects), own=(ref, other))
    assert situation.symbols == ("red", "cube", "blue", "cylinder")
    one = Situation(b, act, candidate_questions(ref, b.objects), own=(ref,))
    policy = EigQuestions(Policy((0.2, 1.5), DecisionSettings("sem", entropy_scope="task")))
    policy.choose(one)
    assert policy.last.entropy == pytest.approx(brute_entropy(b, ["red", "cube"]), abs=TOL)


def test_scope_errors():
    with pytest.raises(ItlError, match="entropy-scope"):
        DecisionSettings("sem", entropy_scope="everything")
    b, ref = small_belief()
    with pytest.raises(ItlError, match="task's content symbols"):
        Policy((1, 1), DecisionSettings("sem", entropy_scope="task")).score(b, candidate_questions(ref, b.objects))


# ---- new_symbol_label ------------------------------------------------------------------------------

def _two_scenes(label: str) -> Belief:
    rng = np.random.default_rng(0)
    b = Belief(["a1", "a2"], rng.normal(size=(2, 3)), priors={"red": 0.7}, new_symbol_label=label)
    b.new_scene(["b1", "b2"], rng.normal(size=(2, 3)))
    return b


@pytest.mark.parametrize("label, earlier", [("prior", 0.7), ("half", 0.5)])
def test_new_symbol_labels_earlier_records(label, earlier):
    b = _two_scenes(label).extend_vocabulary(["red"])
    y = b.memory.labels("red")
    assert [i for i in b.memory.ids] == [(0, "a1"), (0, "a2"), (1, "b1"), (1, "b2")]
    assert y[:2].tolist() == [earlier, earlier]  # the earlier scene's objects
    assert y[2:] == pytest.approx([0.7, 0.7], abs=TOL)  # the current scene: relabelled from Δ (empty) by w_b


@pytest.mark.parametrize("label, earlier", [("prior", 0.7), ("half", 0.5)])
def test_new_symbol_through_an_update(label, earlier):
    b = _two_scenes(label)
    b.update(Atom.from_key("red(b1)"), source="b1 is red")
    y = b.memory.labels("red")
    assert y[:2].tolist() == [earlier, earlier]
    assert y[2:] == pytest.approx([1.0, 0.7], abs=TOL)


def test_new_symbol_label_persists_and_old_files_load(tmp_path):
    half = _two_scenes("half").extend_vocabulary(["red"])
    half.save(tmp_path / "half.json")
    again = Belief.load(tmp_path / "half.json")
    assert again.config.new_symbol_label == "half"
    again.extend_vocabulary(["cube"])
    assert again.memory.labels("cube")[:2].tolist() == [0.5, 0.5]  # exact: the literal 0.5 of new_symbol_label="half"
    prior = _two_scenes("prior").extend_vocabulary(["red"])
    prior.save(tmp_path / "prior.json")
    doc = json.loads((tmp_path / "prior.json").read_text())
    assert "new_symbol_label" not in doc["config"]  # default files are written as before the reading
    assert Belief.load(tmp_path / "prior.json").config.new_symbol_label == "prior"
    with pytest.raises(ItlError, match="new-symbol-label"):
        Belief(["a1"], np.ones((1, 3)), new_symbol_label="zero")


# ---- move_quantifiers ------------------------------------------------------------------------------

def test_code_quantifiers_only_a_and_the_n_seeded():
    kinds: Counter[str] = Counter()
    for seed in range(12):
        world = synthetic_world(0, seed, 7)
        first = sample_move_task(world, 0, np.random.default_rng(seed), 0.7, quantifiers="code")
        second = sample_move_task(world, 0, np.random.default_rng(seed), 0.7, quantifiers="code")
        assert first == second
        if first is None:
            continue
        for ref in (first.target, first.landmark):
            kinds[ref.quantifier.kind] += 1
            if ref.quantifier.kind == "the":
                assert ref.quantifier.n == len(candidates(ref, world.model))
    assert set(kinds) <= {"a", "the"} and kinds["a"] and kinds["the"]


def test_code_quantifier_mix_is_half_the_n_and_protocol_keeps_every():
    world = synthetic_world(0, 4, 7)
    rng = np.random.default_rng(1)
    code = Counter(sample_refexpr(world, rng, 0.9, mix="code").quantifier.kind for _ in range(400))
    assert set(code) == {"a", "the"}
    assert abs(code["the"] / 400 - 0.5) < 0.1  # 4σ of a fair coin over 400 draws
    rng = np.random.default_rng(1)
    protocol = Counter(sample_refexpr(world, rng, 0.9).quantifier.kind for _ in range(400))
    assert protocol["every"] > 100
    with pytest.raises(ItlError, match="move-quantifiers"):
        sample_move_task(world, 0, np.random.default_rng(0), 0.7, quantifiers="thesis")


# ---- the readings in the protocols' configs ------------------------------------------------------------

def test_readings_recorded_only_away_from_the_values_before_they_existed():
    assert "entropy_scope" not in RearrangementConfig(entropy_scope="all").reading()
    assert "move_quantifiers" not in RearrangementConfig(move_quantifiers="protocol").reading()
    assert "new_symbol_label" not in ResolutionConfig().reading()
    r = RearrangementConfig(new_symbol_label="half").reading()  # the defaults, the authors' code's, are recorded
    assert (r["entropy_scope"], r["new_symbol_label"], r["move_quantifiers"]) == ("task", "half", "code")
    assert "entropy_scope" not in RearrangementConfig(entropy_scope="task", questions="never").reading()
    assert DialogueConfig(entropy_scope="task").reading()["entropy_scope"] == "task"
    assert ResolutionConfig(new_symbol_label="half").reading()["new_symbol_label"] == "half"
    with pytest.raises(ItlError, match="entropy-scope"):
        DialogueConfig(entropy_scope="scene")
