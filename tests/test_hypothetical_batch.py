"""A decision's hypothetical updates built together are the ones built one by one, bit for bit.

``Belief.hypotheticals`` computes the prototypes and grounded weights of many hypothetical updates of one
scene in one vectorised pass (``prototypes_of_labels``, ``ground_scenes``), and the policy builds the
updates of all its candidates' answers that way.  Every float must be the one of a single update.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch

from itl.belief import Belief
from itl.dialogue.answers import question_answers
from itl.dialogue.policy import DecisionSettings, Policy
from itl.dialogue.questions import candidate_questions
from itl.errors import InconsistentEvidence
from itl.grounding.fallback import SupportFallback
from itl.grounding.network import cosine_rows, ground_scene, ground_scenes
from itl.grounding.prototypes import Prototypes, compute_prototypes, fallback_ties, prototypes_of_labels
from itl.grounding.support import SupportMemory, support_masks
from itl.language import parse_refexpr
from itl.logic.formula import Not
from itl.logic.propositional import instantiate_ref
from itl.ties import compared, perturbed

# (0.5·(1 ± 1e-9) sits at the edge of a tie with 0.5: inside perturbed(), the noise drawn for its column decides)
LABELS = np.array([0.0, 1.0, 0.5, 0.5 + 1e-16, 0.5 - 1e-16, 0.5 * (1 + 1e-9), 0.5 * (1 - 1e-9), 0.45, 0.55, 0.9, 0.1,
                   0.97, 0.03, 1 / 3])


def _memory(rng: np.random.Generator, v: int, d: int, n: int) -> SupportMemory:
    symbols = tuple(f"p{j}" for j in range(v))
    mem = SupportMemory.empty(d, symbols)
    for k in range(int(rng.integers(0, 3))):  # earlier scenes, frozen into the past
        m = int(rng.integers(1, 4))
        mem = mem.start_scene([f"s{k}_{i}" for i in range(m)], rng.normal(size=(m, d)), dict.fromkeys(symbols, 0.5))
        mem = mem.with_scene_labels(rng.choice(LABELS, size=(m, v)))
    return mem.start_scene([f"o{i}" for i in range(n)], rng.normal(size=(n, d)), dict.fromkeys(symbols, 0.5))


def _same_prototypes(a: Prototypes, b: Prototypes) -> bool:
    return (a.symbols == b.symbols and a.pos_fallback == b.pos_fallback and a.neg_fallback == b.neg_fallback
            and a.positive.tobytes() == b.positive.tobytes() and a.negative.tobytes() == b.negative.tobytes())


@pytest.mark.parametrize("seed", range(40))
@pytest.mark.parametrize("rule", ["first", "random"])
def test_prototypes_of_many_labellings_are_each_labellings(seed: int, rule: str) -> None:
    """Supports empty and not, ties at 0.5 and an ulp off it, labels 0 and 1, earlier scenes or none; inside
    perturbed() too, where the noise must be drawn in the order of the labellings one after the other."""
    rng = np.random.default_rng(seed)
    v, d, n, count = int(rng.integers(1, 6)), int(rng.integers(2, 6)), int(rng.integers(1, 6)), int(rng.integers(1, 7))
    mem = _memory(rng, v, d, n)
    labels = rng.choice(LABELS, size=(count, n, v))
    fb, draw = SupportFallback(rule, seed), seed % 3
    stack = prototypes_of_labels(mem, labels, 0.7, fb, draw)
    assert len(stack) == count
    for h in range(count):
        assert _same_prototypes(stack[h], compute_prototypes(mem.with_scene_labels(labels[h]), 0.7, fb, draw))
    with perturbed(seed, 1e-13):
        shaken = prototypes_of_labels(mem, labels, 0.7, fb, draw)
        after = compared([1.0])  # the next noise drawn: the same only if the draws came in the same order
    with perturbed(seed, 1e-13):
        one_by_one = [compute_prototypes(mem.with_scene_labels(labels[h]), 0.7, fb, draw) for h in range(count)]
        assert compared([1.0]) == after
    assert all(_same_prototypes(shaken[h], one_by_one[h]) for h in range(count))


@pytest.mark.parametrize("seed", range(30))
def test_inside_perturbed_each_column_draws_the_noise_it_draws_alone(seed: int) -> None:
    """Every label at the edge of a tie, so that the noise decides every fallback on both sides."""
    rng = np.random.default_rng(seed)
    v, n, count = int(rng.integers(1, 4)), int(rng.integers(2, 5)), int(rng.integers(2, 5))
    mem = _memory(rng, v, 3, n)
    labels = rng.choice([0.5, 0.5 * (1 + 1e-9), 0.5 * (1 - 1e-9)], size=(count, n, v))
    with perturbed(seed, 1e-13):
        shaken = prototypes_of_labels(mem, labels, 0.1)
    with perturbed(seed, 1e-13):
        one_by_one = [compute_prototypes(mem.with_scene_labels(labels[h]), 0.1) for h in range(count)]
    assert all(_same_prototypes(shaken[h], one_by_one[h]) for h in range(count))
    with perturbed(seed, 1e-13):  # the rule itself, one column at a time: labellings, symbols, + before −
        want = []
        for h in range(count):
            y = mem.with_scene_labels(labels[h]).all_y()
            support = support_masks(y, 0.1)
            want.append([[-1 if support[k][:, j].any() else int(fallback_ties(y[:, j], k == 0)[0]) for k in (0, 1)]
                         for j in range(v)])
    assert [[[p, q] for p, q in zip(s.pos_fallback, s.neg_fallback, strict=True)] for s in
            (shaken[h] for h in range(count))] == want


def test_prototypes_of_labels_checks_the_labels_shape() -> None:
    mem = _memory(np.random.default_rng(0), 2, 3, 4)
    with pytest.raises(ValueError, match=r"shape \(4, 3\), expected \(4, 2\)"):
        prototypes_of_labels(mem, np.full((2, 4, 3), 0.5), 0.7)


@pytest.mark.filterwarnings("error")  # no 0/0 on the way to a zero prototype's cosine
@pytest.mark.parametrize("seed", range(40))
def test_grounding_of_a_stack_is_each_scenes_grounding(seed: int) -> None:
    """Zero prototypes in some labellings only (the guard then runs on the stack), huge and tiny scales."""
    rng = np.random.default_rng(seed)
    count, n, v = int(rng.integers(1, 6)), int(rng.integers(1, 12)), int(rng.integers(1, 15))
    d = int(rng.choice([2, 3, 16, 68]))
    x = rng.normal(size=(n, d)) * rng.choice([1e-150, 1.0, 1e200])
    zp = rng.normal(size=(count, v, d)) * rng.choice([1e-3, 1.0, 1e100])
    zn = rng.normal(size=(count, v, d))
    zp[rng.random((count, v)) < 0.2] = 0.0
    if seed % 3 == 0:
        zn[0] = 0.0
    rows, norms = cosine_rows(torch.from_numpy(x))
    got = ground_scenes(zp, zn, rows, norms.numpy())
    assert got.shape == (count, n, v)
    for h in range(count):
        protos = Prototypes(tuple(f"p{j}" for j in range(v)), zp[h], zn[h], (-1,) * v, (-1,) * v)
        assert got[h].tobytes() == ground_scene(protos, rows, norms.numpy()).tobytes()


def _belief(seed: int, rule: str) -> tuple[Belief, object]:
    """A second scene (the first one's entries in the past) told "the two red cubes" and one answer."""
    from itl.analysis.task import task_theory

    rng = np.random.default_rng(seed)
    vocabulary = ("red", "blue", "cube", "sphere")
    b = Belief(["a1", "a2", "a3"], rng.normal(size=(3, 6)), vocabulary=vocabulary, support_fallback=rule,
               fallback_seed=seed)
    b.update(instantiate_ref(parse_refexpr("a red cube"), "a1", b.objects), source="this is a red cube")
    objects = [f"o{i}" for i in range(1, int(rng.integers(3, 6)))]
    b.new_scene(objects, rng.normal(size=(len(objects), 6)))
    ref = parse_refexpr("the two red cubes")
    b.update(task_theory(ref, objects), source="Show me the two red cubes.")
    return b, ref


def _fingerprint(b: Belief) -> list[str]:
    s = b._s
    out = [v.hex() for v in b.marginals("grounded").values()] + [v.hex() for v in b.marginals("base").values()]
    out += [v.hex() for v in b.weights("grounded").values()] + [b.entropy().hex(), b.entropy("base").hex()]
    out += [s.memory.scene_y.tobytes().hex(), s.prototypes.positive.tobytes().hex(),
            s.prototypes.negative.tobytes().hex(), repr((s.prototypes.pos_fallback, s.prototypes.neg_fallback))]
    return out + [repr(s.delta), repr(s.vocabulary)]


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("rule", ["first", "random"])
def test_hypotheticals_are_each_hypothetical(seed: int, rule: str) -> None:
    """Every answer of every question, a repeated one, and one with a word the belief has not heard (which
    takes the path of a new theory): the beliefs built together are those built alone."""
    b, ref = _belief(seed, rule)
    formulas = [a.formula for q in candidate_questions(ref, b.objects) for a in question_answers(b, q, "sem")]
    formulas += [formulas[0], instantiate_ref(parse_refexpr("a shiny cube"), b.objects[0], b.objects)]
    together = b.hypotheticals(formulas, source="hypothetical answer")
    assert len(together) == len(formulas)
    before = _fingerprint(b)
    for f, got in zip(formulas, together, strict=True):
        assert _fingerprint(got) == _fingerprint(b.hypothetical(f, source="hypothetical answer"))
    assert _fingerprint(b) == before  # the belief itself is untouched
    assert "shiny" in together[-1].vocabulary and "shiny" not in b.vocabulary


def test_hypotheticals_raise_as_the_update_alone_does() -> None:
    b, _ = _belief(0, "first")
    cube = instantiate_ref(parse_refexpr("a cube"), b.objects[0], b.objects)
    sphere = instantiate_ref(parse_refexpr("a sphere"), b.objects[1], b.objects)
    b.update(cube, source="o1 is a cube")
    with pytest.raises(InconsistentEvidence) as alone:
        b.hypothetical(Not(cube), source="o1 is not a cube")
    with pytest.raises(InconsistentEvidence) as together:
        b.hypotheticals([sphere, Not(cube), Not(sphere)], source="o1 is not a cube")
    assert str(together.value) == str(alone.value) and "o1 is not a cube" in str(alone.value)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("scope", [None, ("red", "cube")])
@pytest.mark.parametrize("literals", [True, False])
def test_a_decision_scores_the_same_with_its_updates_built_together(seed: int, scope, literals: bool,
                                                                   monkeypatch) -> None:
    """The policy compiles each answer's Δ ∧ φ as its action's answers come and builds the rest of all the
    updates at once; one by one (the path inside perturbed()) gives the same information gains, rewards, Q
    values and update count, and the circuits are made in the same order: the same SDD node ids, on two
    copies of the belief built alike.  Where an entropy would build query circuits of its own
    (``literals`` False), every update is built one by one."""
    import itl.belief.state as state_module
    import itl.dialogue.policy as policy_module
    from itl.dialogue.actions import Act
    from itl.language.messages import PointAnswer
    from itl.reasoning.theory import Theory

    if not literals:
        monkeypatch.setattr(Theory, "reads_literals", lambda self, atoms: False)
    settings = DecisionSettings("sem", entropy_scope="all" if scope is None else "task")
    made: list[int] = []
    with_theory = state_module._with_theory

    def recording(s, **kw):
        out = with_theory(s, **kw)
        made.append(out.theory._delta.id)
        return out

    monkeypatch.setattr(state_module, "_with_theory", recording)

    def scores() -> tuple[list[tuple[str, str, str, int]], str, int, list[int]]:
        b, ref = _belief(seed, "first")
        actions = [Act(PointAnswer(pointing=tuple(b.objects[:2])), ref), *candidate_questions(ref, b.objects)]
        made.clear()
        got, h_now, updates = Policy((0.2, 1.5), settings).score(b, actions, symbols=scope)
        return ([(c.info_gain.hex(), c.expected_reward.hex(), c.q.hex(), c.answers) for c in got], h_now.hex(),
                updates, list(made))

    together = scores()
    monkeypatch.setattr(policy_module, "perturbation_active", lambda: True)
    one_by_one = scores()
    assert together == one_by_one
    assert together[2] > 1 and len(together[3]) == together[2]
