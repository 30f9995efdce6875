"""The empty-support-set fallback (docs/method.md, Update step 3; Readings ``support-fallback``): seeded random among the
exact ties vs the first in memory order, against a brute-force scan of the memory."""

from __future__ import annotations

import json
import zlib
from collections import Counter

import numpy as np
import pytest

from itl.belief import Belief
from itl.belief.config import BeliefConfig
from itl.errors import ItlError
from itl.experiments.thesis import worked_example as we
from itl.grounding.fallback import SupportFallback, derive_seed
from itl.grounding.prototypes import compute_prototypes
from itl.grounding.support import SupportMemory
from itl.logic.formula import Atom, Const


def memory_from(scenes, symbols):
    mem = SupportMemory.empty(scenes[0][0].shape[1], symbols)
    for k, (x, y) in enumerate(scenes):
        mem = mem.start_scene([f"o{k}_{i}" for i in range(len(x))], x, {s: 0.5 for s in symbols})
        mem = mem.with_scene_labels(y)
    return mem


def brute_force_ties(y: np.ndarray, j: int, positive: bool) -> list[int]:
    """Entries whose label equals the extreme one, by a plain scan (labels here are exact binary fractions)."""
    col = [float(v) for v in y[:, j]]
    best = max(col) if positive else min(col)
    return [i for i, v in enumerate(col) if v == best]


def expected_draw(seed: int, symbol: str, positive: bool, scene: int, draw: int, n: int) -> int:
    """The documented draw: uniform index from default_rng([seed, crc32(symbol), polarity, scene, draw])."""
    return int(np.random.default_rng([seed, zlib.crc32(symbol.encode()), int(positive), scene, draw]).integers(n))


@pytest.mark.parametrize("case", range(30))
def test_random_fallback_is_a_seeded_choice_among_the_brute_force_ties(case: int) -> None:
    rng = np.random.default_rng(case)
    d, v = int(rng.integers(2, 5)), int(rng.integers(1, 4))
    symbols = tuple(f"p{j}" for j in range(v))
    # labels from {0.25, 0.5, 0.75} only: no entry passes tau = 0.3, so every support set falls back, with ties
    scenes = [(rng.normal(size=(n, d)), rng.choice([0.25, 0.5, 0.75], size=(n, v)))
              for n in rng.integers(1, 5, size=int(rng.integers(1, 4)))]
    mem = memory_from(scenes, symbols)
    x, y = mem.all_x(), mem.all_y()
    seed, draw = int(rng.integers(1000)), int(rng.integers(5))
    rule = SupportFallback("random", seed)
    protos = compute_prototypes(mem, 0.3, rule, draw=draw)
    first = compute_prototypes(mem, 0.3)
    for j, p in enumerate(symbols):
        for positive, chosen, z, z_first, fb_first in (
                (True, protos.pos_fallback[j], protos.positive[j], first.positive[j], first.pos_fallback[j]),
                (False, protos.neg_fallback[j], protos.negative[j], first.negative[j], first.neg_fallback[j])):
            ties = brute_force_ties(y, j, positive)
            assert chosen == ties[expected_draw(seed, p, positive, mem.scene, draw, len(ties))]
            w = y[chosen, j] if positive else 1.0 - y[chosen, j]
            np.testing.assert_array_equal(z, w * x[chosen])
            assert fb_first == ties[0]
            np.testing.assert_array_equal(z_first, (y[ties[0], j] if positive else 1 - y[ties[0], j]) * x[ties[0]])
    # reproducible: the same arguments give the same prototypes
    again = compute_prototypes(mem, 0.3, SupportFallback("random", seed), draw=draw)
    assert again.pos_fallback == protos.pos_fallback and again.neg_fallback == protos.neg_fallback


def test_random_fallback_reaches_every_tie_about_uniformly() -> None:
    x = np.array([[0.7, 0.2], [0.1, 0.7], [0.6, 0.1], [0.9, 0.8]])
    mem = memory_from([(x, np.array([[0.5], [1.0], [0.5], [0.5]]))], ("red",))
    counts = Counter(compute_prototypes(mem, 0.7, SupportFallback("random", s)).neg_fallback[0] for s in range(600))
    assert set(counts) == {0, 2, 3}  # o2 (label 1) is never a negative stand-in
    assert all(150 <= c <= 250 for c in counts.values()), counts
    assert compute_prototypes(mem, 0.7, SupportFallback("first", 5)).neg_fallback == (0,)


def test_bad_rule_or_seed_is_refused() -> None:
    with pytest.raises(ItlError, match="support fallback"):
        SupportFallback("last")
    with pytest.raises(ItlError, match="seed"):
        BeliefConfig(support_fallback="random", fallback_seed=-1)
    with pytest.raises(ItlError, match="support fallback"):
        Belief(we.OBJECTS, we.EMBEDDINGS, support_fallback="middle")


def test_derived_seed_depends_on_its_parts_only() -> None:
    assert derive_seed(0, 1) == derive_seed(0, 1) != derive_seed(0, 2)
    assert 0 <= derive_seed(3, 4) < 2**63


def red(o: str) -> Atom:
    return Atom("red", (Const(o),))


def test_hypothetical_updates_do_not_move_the_real_draws() -> None:
    """Dozens of hypothetical updates, then the real ones: identical to a belief that never pondered, and
    each hypothetical equals the real update at the same point."""
    x = np.random.default_rng(1).random((6, 3)) + 0.1
    objects = [f"o{i}" for i in range(6)]
    kw = dict(tau=0.7, support_fallback="random", fallback_seed=123)
    pondering, plain = Belief(objects, x, **kw), Belief(objects, x, **kw)
    for step, f in enumerate([red("o1"), ~red("o2"), red("o3")]):
        probes = [Atom("cube", (Const(o),)) for o in objects]
        hyps = [pondering.hypothetical(g) for g in probes + [~g for g in probes]] * 2
        same_point = pondering.hypothetical(f)
        pondering.update(f)
        plain.update(f)
        for b in (pondering, same_point):
            assert b.prototypes.neg_fallback == plain.prototypes.neg_fallback
            np.testing.assert_array_equal(b.prototypes.negative, plain.prototypes.negative)
            assert b.grounded_weights == plain.grounded_weights
        assert len(hyps) == 24 and step == len(pondering.delta) - 1


def test_random_fallback_draws_anew_per_update_and_scene() -> None:
    """With labels left at 1/2 the negative stand-in is a fresh draw at every update point."""
    x = np.random.default_rng(2).random((8, 3)) + 0.1
    objects = [f"o{i}" for i in range(8)]
    seen = set()
    b = Belief(objects, x, tau=0.7, support_fallback="random", fallback_seed=7)
    for _ in range(6):
        b.update(red("o0"))  # S⁻_red stays empty: o1..o7 tie at 1/2
        seen.add(b.prototypes.neg_fallback[0])
    assert len(seen) > 1 and 0 not in seen


def test_persistence_keeps_the_rule_and_old_files_load_as_first(tmp_path) -> None:
    b = Belief(we.OBJECTS, we.EMBEDDINGS, tau=0.7, support_fallback="random", fallback_seed=99)
    b.update(red("o2"))
    path = tmp_path / "m.json"
    b.save(path)
    back = Belief.load(path)
    assert (back.config.support_fallback, back.config.fallback_seed) == ("random", 99)
    np.testing.assert_array_equal(back.prototypes.negative, b.prototypes.negative)
    doc = json.loads(path.read_text())
    del doc["config"]["support_fallback"], doc["config"]["fallback_seed"]
    path.write_text(json.dumps(doc))
    old = Belief.load(path)
    assert (old.config.support_fallback, old.config.fallback_seed) == ("first", 0)
    assert old.prototypes.neg_fallback == Belief(we.OBJECTS, we.EMBEDDINGS, tau=0.7).update(red("o2")).prototypes.neg_fallback


def test_worked_example_b1_depends_on_the_fallback() -> None:
    """In b1 ("a red cube" -> {o2}, tau = 0.7) S⁻_red and S⁻_cube are empty and o1, o3, o4 tie at 1/2:
    `first` takes o1 (today's Table 4.2), `random` any of the three."""
    x = dict(zip(we.OBJECTS, we.EMBEDDINGS, strict=True))
    picks = set()
    for seed in range(30):
        b = Belief(we.OBJECTS, we.EMBEDDINGS, tau=we.TAU, support_fallback="random", fallback_seed=seed)
        for step in we.steps("b1"):
            b.update(step.formula)
        j = b.vocabulary.index("red")
        o = b.memory.ids[b.prototypes.neg_fallback[j]][1]
        np.testing.assert_allclose(b.prototypes.negative[j], 0.5 * x[o], rtol=0, atol=1e-12)
        picks.add(o)
    assert picks == {"o1", "o3", "o4"}
    assert we.build_belief("b1").memory.ids[we.build_belief("b1").prototypes.neg_fallback[0]][1] == "o1"
