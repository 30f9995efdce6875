"""Support sets, weighted prototypes and grounded weights against direct numpy formulas (docs/method.md, Update)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from itl.grounding.network import PrototypeGrounder
from itl.grounding.prototypes import compute_prototypes
from itl.grounding.support import EmbeddingError, SupportMemory, check_embeddings
from itl.reasoning.entropy import binary_entropy


def reference_prototypes(x: np.ndarray, y: np.ndarray, tau: float) -> tuple[np.ndarray, np.ndarray]:
    """Straight from docs/method.md, Update step 3, one symbol and one entry at a time."""
    n, v = y.shape
    zp, zn = np.zeros((v, x.shape[1])), np.zeros((v, x.shape[1]))
    for j in range(v):
        h = [(-a * math.log(a) if a > 0 else 0.0) + (-(1 - a) * math.log(1 - a) if a < 1 else 0.0) for a in y[:, j]]
        pos = [i for i in range(n) if y[i, j] > 0.5 and h[i] <= tau]
        neg = [i for i in range(n) if y[i, j] < 0.5 and h[i] <= tau]
        if pos:
            zp[j] = sum(y[i, j] * x[i] for i in pos) / len(pos)
        else:
            i = max(range(n), key=lambda i: (y[i, j], -i))
            zp[j] = y[i, j] * x[i]
        if neg:
            zn[j] = sum((1 - y[i, j]) * x[i] for i in neg) / len(neg)
        else:
            i = min(range(n), key=lambda i: (y[i, j], i))
            zn[j] = (1 - y[i, j]) * x[i]
    return zp, zn


def reference_weights(x: np.ndarray, zp: np.ndarray, zn: np.ndarray) -> np.ndarray:
    def cos(a: np.ndarray, b: np.ndarray) -> float:
        nb = np.linalg.norm(b)
        return 0.0 if nb == 0 else float(a @ b / (np.linalg.norm(a) * nb))

    return np.array([[1 / (1 + math.exp(-(cos(xi, zp[j]) - cos(xi, zn[j])))) for j in range(len(zp))] for xi in x])


def memory_from(scenes: list[tuple[np.ndarray, np.ndarray]], symbols: tuple[str, ...]) -> SupportMemory:
    mem = SupportMemory.empty(scenes[0][0].shape[1], symbols)
    for k, (x, y) in enumerate(scenes):
        mem = mem.start_scene([f"o{k}_{i}" for i in range(len(x))], x, {s: 0.5 for s in symbols})
        mem = mem.with_scene_labels(y)
    return mem


@pytest.mark.parametrize("seed", range(40))
def test_prototypes_and_weights_match_direct_formulas(seed: int) -> None:
    rng = np.random.default_rng(seed)
    d, v = int(rng.integers(2, 6)), int(rng.integers(1, 4))
    symbols = tuple(f"p{j}" for j in range(v))
    choices = np.array([0.0, 1.0, 0.5, 1 / 3, 2 / 3, 0.2, 0.8, 0.1, 0.9])
    scenes = []
    for _ in range(int(rng.integers(1, 4))):
        n = int(rng.integers(1, 5))
        x = rng.normal(size=(n, d))
        y = choices[rng.integers(0, len(choices), size=(n, v))] if rng.random() < 0.5 else rng.random((n, v))
        scenes.append((x, y))
    tau = float(rng.choice([0.65, 0.7, 0.3]))
    mem = memory_from(scenes, symbols)
    protos = compute_prototypes(mem, tau)
    zp, zn = reference_prototypes(mem.all_x(), mem.all_y(), tau)
    np.testing.assert_allclose(protos.positive, zp, rtol=0, atol=1e-12)
    np.testing.assert_allclose(protos.negative, zn, rtol=0, atol=1e-12)
    xs = scenes[-1][0]
    got = PrototypeGrounder.from_prototypes(protos).predict(xs)
    np.testing.assert_allclose(got, reference_weights(xs, zp, zn), rtol=0, atol=1e-12)


def test_past_sums_are_cached_and_scene_relabel_shares_the_past() -> None:
    x = np.array([[1.0, 0.0], [0.0, 1.0]])
    mem = memory_from([(x, np.array([[1.0], [0.0]])), (x, np.array([[0.5], [0.5]]))], ("red",))
    compute_prototypes(mem, 0.7)
    relabelled = mem.with_scene_labels(np.array([[0.9], [0.1]]))
    assert relabelled.past_x is mem.past_x and relabelled._cache is mem._cache
    zp, zn = reference_prototypes(relabelled.all_x(), relabelled.all_y(), 0.7)
    np.testing.assert_allclose(compute_prototypes(relabelled, 0.7).positive, zp, atol=1e-15)
    assert not mem.past_x.flags.writeable


def test_fallback_ties_go_to_the_first_entry() -> None:
    x = np.array([[0.7, 0.2], [0.1, 0.7], [0.6, 0.1], [0.9, 0.8]])
    y = np.array([[0.5], [1.0], [0.5], [0.5]])
    mem = memory_from([(x, y)], ("red",))
    protos = compute_prototypes(mem, 0.7)
    assert protos.neg_fallback == (0,) and protos.pos_fallback == (-1,)
    np.testing.assert_array_equal(protos.negative[0], 0.5 * x[0])
    # a label that is 0.5 up to rounding still ties (and is not positive support)
    y2 = np.array([[0.5 + 1e-16], [1.0], [0.5 - 1e-16], [0.5]])
    p2 = compute_prototypes(memory_from([(x, y2)], ("red",)), 0.7)
    assert p2.neg_fallback == (0,)
    np.testing.assert_array_equal(p2.positive[0], x[1])


def test_zero_prototype_has_cosine_zero() -> None:
    x = np.array([[1.0, 0.0], [0.0, 2.0]])
    mem = memory_from([(x, np.array([[1.0], [1.0]]))], ("red",))  # no negative evidence at all
    protos = compute_prototypes(mem, 0.7)
    assert not protos.negative.any()
    w = PrototypeGrounder.from_prototypes(protos).predict(x)
    zp = (x[0] + x[1]) / 2
    expected = [1 / (1 + math.exp(-(xi @ zp / (np.linalg.norm(xi) * np.linalg.norm(zp))))) for xi in x]
    np.testing.assert_allclose(w[:, 0], expected, atol=1e-15)


@pytest.mark.parametrize("seed", range(60))
def test_the_beliefs_grounding_is_the_torch_module_bit_for_bit(seed: int) -> None:
    """ground_scene (numpy for the exact element-wise steps) returns the module's very bytes: zero
    prototypes, huge and tiny scales, one symbol (a matrix-vector product inside torch) included."""
    from itl.grounding.network import cosine_rows, ground_scene
    from itl.grounding.prototypes import Prototypes

    rng = np.random.default_rng(seed)
    n, v, d = int(rng.integers(1, 17)), int(rng.integers(1, 20)), int(rng.choice([2, 4, 16, 68, 384]))
    x = rng.normal(size=(n, d)) * rng.choice([1e-150, 1e-3, 1.0, 1e200])
    zp, zn = rng.normal(size=(v, d)), rng.normal(size=(v, d)) * rng.choice([1e-3, 1.0, 1e100])
    zp[rng.random(v) < 0.3] = 0.0
    if seed % 4 == 0:
        zn[:] = 0.0
    protos = Prototypes(tuple(f"p{j}" for j in range(v)), zp, zn, (-1,) * v, (-1,) * v)
    rows, norms = cosine_rows(torch.from_numpy(x))
    got = ground_scene(protos, rows, norms.numpy())
    want = PrototypeGrounder.from_prototypes(protos).predict(x)
    assert got.dtype == want.dtype and got.shape == want.shape
    assert got.tobytes() == want.tobytes()


def test_grounder_is_a_torch_module_in_float64() -> None:
    g = PrototypeGrounder(("red",), np.array([[1.0, 0.0]]), np.array([[0.0, 1.0]]))
    assert isinstance(g, torch.nn.Module)
    out = g(torch.tensor([[1.0, 1.0]], dtype=torch.float32))
    assert out.dtype == torch.float64 and out.shape == (1, 1)
    assert float(out[0, 0]) == pytest.approx(0.5, abs=1e-15)
    assert set(dict(g.named_buffers())) == {"positive", "negative"}


@pytest.mark.parametrize("bad, message", [
    ([[0.0, 0.0]], "zero vector"),
    ([[float("nan"), 1.0]], "NaN"),
    ([[float("inf"), 1.0]], "NaN or infinite"),
    ([1.0, 2.0, 3.0], "2-D"),
])
def test_bad_embeddings_are_rejected(bad: list, message: str) -> None:
    with pytest.raises(EmbeddingError, match=message):
        check_embeddings(bad)


def test_bad_embedding_names_the_object() -> None:
    with pytest.raises(EmbeddingError, match="'o2'"):
        check_embeddings([[1.0, 0.0], [0.0, 0.0]], names=["o1", "o2"])


def test_binary_entropy_in_nats() -> None:
    np.testing.assert_allclose(binary_entropy(np.array([0.0, 0.5, 1.0, 1 / 3])),
                               [0.0, math.log(2), 0.0, math.log(3) - (2 / 3) * math.log(2)], atol=1e-15)


def test_new_symbol_gets_its_base_weight_everywhere() -> None:
    x = np.array([[1.0, 0.0], [0.0, 1.0]])
    mem = memory_from([(x, np.array([[1.0], [0.0]])), (x, np.array([[0.2], [0.9]]))], ("red",))
    grown = mem.with_symbol("cube", 0.7)
    assert grown.symbols == ("red", "cube")
    np.testing.assert_array_equal(grown.all_y()[:, 0], mem.all_y()[:, 0])
    np.testing.assert_array_equal(grown.all_y()[:, 1], [0.7] * 4)
    assert grown.past_x is mem.past_x


def _one_column_at_a_time(mem: SupportMemory, rule, draw: int) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """The fallback entries by the rule applied column by column (memory order, the one tie rule)."""
    from itl.grounding.prototypes import fallback_ties
    from itl.grounding.support import support_masks

    y = mem.all_y()
    pos, neg = support_masks(y, 0.7)
    out = []
    for positive, support in ((True, pos), (False, neg)):
        out.append(tuple(-1 if support[:, j].any() else
                         rule.choose(fallback_ties(y[:, j], positive), mem.symbols[j], positive, mem.scene, draw)
                         for j in range(y.shape[1])))
    return out[0], out[1]


@pytest.mark.parametrize("seed", range(30))
@pytest.mark.parametrize("rule", ["first", "random"])
def test_fallbacks_of_all_columns_at_once_are_those_of_one_column_at_a_time(seed: int, rule: str) -> None:
    """Labels at the base weight 0.5 and a few ulps off it tie: the vectorised pass picks the same entries,
    also inside perturbed() (which draws noise per column) and with earlier scenes in memory."""
    from itl.grounding.fallback import SupportFallback
    from itl.ties import perturbed

    rng = np.random.default_rng(seed)
    d, v = int(rng.integers(2, 5)), int(rng.integers(1, 5))
    symbols = tuple(f"p{j}" for j in range(v))
    scenes = []
    for _ in range(int(rng.integers(1, 4))):
        n = int(rng.integers(1, 5))
        y = rng.choice([0.5, 0.5 + 1e-16, 0.5 - 1e-16, 0.45, 0.55, 0.9, 0.1], size=(n, v))
        scenes.append((rng.normal(size=(n, d)), y))
    mem = memory_from(scenes, symbols)
    fb = SupportFallback(rule, seed)
    protos = compute_prototypes(mem, 0.7, fb, draw=seed % 3)
    assert (protos.pos_fallback, protos.neg_fallback) == _one_column_at_a_time(mem, fb, seed % 3)
    x, y = mem.all_x(), mem.all_y()
    for j, (i, k) in enumerate(zip(protos.pos_fallback, protos.neg_fallback, strict=True)):
        if i >= 0:
            np.testing.assert_array_equal(protos.positive[j], y[i, j] * x[i])
        if k >= 0:
            np.testing.assert_array_equal(protos.negative[j], (1.0 - y[k, j]) * x[k])
    with perturbed(seed, 1e-13):
        shaken = compute_prototypes(mem, 0.7, fb, draw=seed % 3)
    assert (shaken.pos_fallback, shaken.neg_fallback) == (protos.pos_fallback, protos.neg_fallback)
