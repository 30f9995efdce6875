"""Update(b, φ) (docs/method.md, Update: Algorithm 1) against a brute-force implementation of its text.

The reference below enumerates every model over the scene's atoms for CON, applies the support
rules and prototype / weight formulas entry by entry with numpy, and breaks MAP ties by the stated
rule (false first, object-major).  It shares no code with the library.
"""

from __future__ import annotations

import itertools
import math
import random

import numpy as np
import pytest

from itl.belief import Belief
from itl.errors import InconsistentEvidence, ItlError, SceneDescriptionError
from itl.grounding.support import EmbeddingError
from itl.logic.formula import And, Atom, Const, Count, Formula, Iff, Implies, Not, Or

TOL = 1e-9
# "iff" joins once the engine compiles Iff (PySDD has no SddManager.equiv; reported to the lead)
KINDS = ["and", "or", "not", "implies", "count"]


# ---- a tiny, independent evaluator and enumerator ----------------------------------------------------

def holds(f: Formula, world: dict[str, bool]) -> bool:
    if isinstance(f, Atom):
        return world[f.key]
    if isinstance(f, Not):
        return not holds(f.arg, world)
    if isinstance(f, And):
        return all(holds(a, world) for a in f.args)
    if isinstance(f, Or):
        return any(holds(a, world) for a in f.args)
    if isinstance(f, Implies):
        return not holds(f.left, world) or holds(f.right, world)
    if isinstance(f, Iff):
        return holds(f.left, world) == holds(f.right, world)
    if isinstance(f, Count):
        n = sum(holds(a, world) for a in f.args)
        return {"==": n == f.k, ">=": n >= f.k, "<=": n <= f.k}[f.op]
    raise TypeError(type(f))


def models(delta: list[Formula], atoms: list[str], w: dict[str, float]) -> list[tuple[tuple[bool, ...], float]]:
    out = []
    for bits in itertools.product((False, True), repeat=len(atoms)):
        world = dict(zip(atoms, bits, strict=True))
        if all(holds(f, world) for f in delta):
            out.append((bits, math.prod(w[a] if b else 1 - w[a] for a, b in zip(atoms, bits, strict=True))))
    return out


def con(delta: list[Formula], atoms: list[str], w: dict[str, float]) -> dict[str, float]:
    ms = models(delta, atoms, w)
    z = sum(p for _, p in ms)
    assert z > 0
    return {a: sum(p for bits, p in ms if bits[i]) / z for i, a in enumerate(atoms)}


def map_model(delta: list[Formula], atoms: list[str], w: dict[str, float]) -> dict[str, bool]:
    ms = models(delta, atoms, w)
    best = max(p for _, p in ms)
    ties = [bits for bits, p in ms if p >= best * (1 - 1e-9)]
    return dict(zip(atoms, min(ties), strict=True))  # False < True, lexicographic in atom order


def entropy(ps: list[float]) -> float:
    return sum(-p * math.log(p) - (1 - p) * math.log(1 - p) for p in ps if 0 < p < 1)


class Reference:
    """Algorithm 1 step by step, on plain lists."""

    def __init__(self, objects, x, tau, priors, default=0.5):
        self.tau, self.priors, self.default = tau, priors, default
        self.vocab: list[str] = []
        self.past: list[tuple[np.ndarray, dict[str, float]]] = []
        self.start(objects, x)

    def prior(self, p):
        return self.priors.get(p, self.default)

    def start(self, objects, x):
        if hasattr(self, "scene"):
            self.past += self.scene
        self.objects, self.x, self.delta = list(objects), np.asarray(x, float), []
        self.scene = [(self.x[i], {p: self.prior(p) for p in self.vocab}) for i in range(len(objects))]
        self.relabel()

    def atoms(self):
        return [f"{p}({o})" for o in self.objects for p in self.vocab]

    def update(self, f: Formula):
        for a in f.atoms():
            if a.pred not in self.vocab:
                self.vocab.append(a.pred)
                for _, y in self.past + self.scene:
                    y[a.pred] = self.prior(a.pred)
        self.delta.append(f)
        self.relabel()

    def relabel(self):
        self.wb = {f"{p}({o})": self.prior(p) for o in self.objects for p in self.vocab}
        if not self.vocab:
            self.wg = {}
            return
        c = con(self.delta, self.atoms(), self.wb)
        self.scene = [(self.x[i], {p: c[f"{p}({o})"] for p in self.vocab}) for i, o in enumerate(self.objects)]
        entries = self.past + self.scene
        self.z = {}
        for p in self.vocab:
            ys = [y[p] for _, y in entries]
            h = [entropy([v]) for v in ys]
            pos = [i for i, v in enumerate(ys) if v > 0.5 + 1e-9 and h[i] <= self.tau + 1e-9]
            neg = [i for i, v in enumerate(ys) if v < 0.5 - 1e-9 and h[i] <= self.tau + 1e-9]
            if pos:
                zp = sum(ys[i] * entries[i][0] for i in pos) / len(pos)
            else:
                i = next(i for i, v in enumerate(ys) if v >= max(ys) - 1e-9)
                zp = ys[i] * entries[i][0]
            if neg:
                zn = sum((1 - ys[i]) * entries[i][0] for i in neg) / len(neg)
            else:
                i = next(i for i, v in enumerate(ys) if v <= min(ys) + 1e-9)
                zn = (1 - ys[i]) * entries[i][0]
            self.z[p] = (zp, zn)

        def cos(a, b):
            return 0.0 if not np.any(b) else float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))

        self.wg = {f"{p}({o})": 1 / (1 + math.exp(-(cos(self.x[i], self.z[p][0]) - cos(self.x[i], self.z[p][1]))))
                   for i, o in enumerate(self.objects) for p in self.vocab}


# ---- random scenes and formulas -----------------------------------------------------------------------

def random_formula(rng: random.Random, objects: list[str], symbols: list[str], depth: int = 2) -> Formula:
    if depth == 0 or rng.random() < 0.3:
        a = Atom(rng.choice(symbols), (Const(rng.choice(objects)),))
        return Not(a) if rng.random() < 0.3 else a
    kind = rng.choice(KINDS)
    sub = lambda: random_formula(rng, objects, symbols, depth - 1)  # noqa: E731
    if kind == "and":
        return And((sub(), sub()))
    if kind == "or":
        return Or((sub(), sub()))
    if kind == "not":
        return Not(sub())
    if kind == "implies":
        return Implies(sub(), sub())
    if kind == "iff":
        return Iff(sub(), sub())
    args = tuple(sub() for _ in range(rng.randint(1, 3)))
    return Count(args, rng.choice(["==", ">=", "<="]), rng.randint(0, len(args)))


def check_against(b: Belief, ref: Reference) -> None:
    assert list(b.vocabulary) == ref.vocab
    atoms = ref.atoms()
    assert b.atoms() == atoms
    labels = b.labels()
    for i, o in enumerate(ref.objects):
        for p in ref.vocab:
            assert labels[f"{p}({o})"] == pytest.approx(ref.scene[i][1][p], abs=TOL)
    for a in atoms:
        assert b.base_weights[a] == ref.wb[a]
        assert b.grounded_weights[a] == pytest.approx(ref.wg[a], abs=TOL)
    if not atoms:
        return
    for j, p in enumerate(ref.vocab):
        np.testing.assert_allclose(b.prototypes.positive[j], ref.z[p][0], atol=TOL)
        np.testing.assert_allclose(b.prototypes.negative[j], ref.z[p][1], atol=TOL)
    cg = con(ref.delta, atoms, ref.wg)
    mg = b.marginals("grounded")
    for a in atoms:
        assert mg[a] == pytest.approx(cg[a], abs=TOL)
    assert b.entropy() == pytest.approx(entropy([cg[a] for a in atoms]), abs=1e-8)
    assert b.map_assignment("base") == map_model(ref.delta, atoms, ref.wb)
    assert b.map_assignment("grounded") == map_model(ref.delta, atoms, ref.wg)


@pytest.mark.parametrize("seed", range(25))
def test_update_equals_brute_force(seed: int) -> None:
    rng = random.Random(seed)
    nrng = np.random.default_rng(seed)
    d = rng.randint(2, 3)
    symbols = ["red", "cube", "blue"][: rng.randint(1, 3)]
    priors = {"cube": rng.choice([0.3, 0.7])} if rng.random() < 0.4 else {}
    tau = rng.choice([0.65, 0.7])
    objects = [f"o{i}" for i in range(1, rng.randint(2, 3) + 1)]
    x = nrng.normal(size=(len(objects), d))
    b = Belief(objects, x, tau=tau, priors=priors)
    ref = Reference(objects, x, tau, priors)
    for scene in range(2):
        if scene:
            objects = [f"q{i}" for i in range(1, rng.randint(2, 3) + 1)]
            x = nrng.normal(size=(len(objects), d))
            b.new_scene(objects, x)
            ref.start(objects, x)
            assert b.delta == ()
            check_against(b, ref)
        for _ in range(rng.randint(1, 3)):
            f = random_formula(rng, objects, symbols)
            trial_vocab = ref.vocab + [a.pred for a in f.atoms() if a.pred not in ref.vocab]
            trial_vocab = list(dict.fromkeys(trial_vocab))
            atoms = [f"{p}({o})" for o in objects for p in trial_vocab]
            w = {f"{p}({o})": priors.get(p, 0.5) for o in objects for p in trial_vocab}
            if not models(ref.delta + [f], atoms, w):
                with pytest.raises(InconsistentEvidence):
                    b.update(f, source="random")
                continue
            b.update(f, source="random")
            ref.update(f)
            check_against(b, ref)


def small_belief() -> Belief:
    return Belief(["o1", "o2", "o3"], [[1.0, 0.1], [0.2, 1.0], [0.9, 0.3]], tau=0.7)


def red(o: str) -> Atom:
    return Atom("red", (Const(o),))


def cube(o: str) -> Atom:
    return Atom("cube", (Const(o),))


def snapshot(b: Belief) -> tuple:
    return (b.vocabulary, b.delta, b.labels(), b.grounded_weights, b.marginals(), b.memory.all_y().tolist(),
            b.program(resolved=True))


def test_contradiction_raises_and_leaves_the_belief_unchanged() -> None:
    b = small_belief()
    b.update(And((red("o1"), cube("o2"))), source="first")
    before = snapshot(b)
    with pytest.raises(InconsistentEvidence, match="No. This is not red"):
        b.update(Not(red("o1")), source="No. This is not red")
    assert snapshot(b) == before
    # a contradiction that also brings a new symbol: V must not grow either
    with pytest.raises(InconsistentEvidence):
        b.update(And((Atom("sphere", (Const("o3"),)), Not(cube("o2")))), source="bad")
    assert snapshot(b) == before and "sphere" not in b.vocabulary


def test_hypothetical_update_is_side_effect_free_and_equals_update() -> None:
    b = small_belief()
    b.update(Count((red("o1"), red("o2"), red("o3")), "==", 1), source="the one red")
    before = snapshot(b)
    h = b.hypothetical(red("o2"))
    assert snapshot(b) == before
    assert h.memory.past_x is b.memory.past_x  # the frozen memory is shared, not copied
    b2 = small_belief()
    b2.update(Count((red("o1"), red("o2"), red("o3")), "==", 1), source="the one red")
    b2.update(red("o2"))
    assert h.marginals() == pytest.approx(b2.marginals(), abs=1e-12)
    assert h.entropy() == pytest.approx(b2.entropy(), abs=1e-12)


def test_new_symbol_leaves_grounded_weights_of_existing_symbols_unchanged() -> None:
    b = small_belief()
    b.update(And((red("o1"), Not(red("o2")))), source="red")
    before = b.grounded_weights
    labels = b.labels()
    b.update(Atom("sphere", (Const("o3"),)), source="is this a sphere? yes")
    assert b.vocabulary == ("red", "sphere")
    after = b.grounded_weights
    for a, w in before.items():
        assert after[a] == pytest.approx(w, abs=1e-12)
        assert b.labels()[a] == pytest.approx(labels[a], abs=1e-12)
    # the new symbol starts at its base weight in every memory entry of earlier scenes too
    b.new_scene(["o1", "o2"], [[1.0, 0.0], [0.0, 1.0]])
    b.update(cube("o1"))
    assert b.memory.past_y[:, b.vocabulary.index("cube")].tolist() == [0.5, 0.5, 0.5]  # exact: the new symbol's base weight, copied in


def test_scene_change_resets_delta_and_keeps_memory() -> None:
    b = small_belief()
    b.update(red("o1"))
    b.new_scene(["o7", "o8"], [[1.0, 0.2], [0.1, 1.0]])
    assert b.delta == () and b.vocabulary == ("red",) and len(b.memory) == 5
    assert b.labels() == pytest.approx({"red(o7)": 0.5, "red(o8)": 0.5}, rel=1e-9, abs=1e-12)
    # the remembered positive example grounds the new scene
    assert b.grounded_weights["red(o7)"] > 0.5 > b.grounded_weights["red(o8)"]


def test_prior_overrides() -> None:
    b = Belief(["o1", "o2"], [[1.0, 0.0], [0.0, 1.0]], priors={"plain": 0.7, "dotted": 0.3})
    b.update(Or((Atom("plain", (Const("o1"),)), Atom("dotted", (Const("o2"),)))))
    assert b.base_weights == {"plain(o1)": 0.7, "dotted(o1)": 0.3, "plain(o2)": 0.7, "dotted(o2)": 0.3}  # exact: configured priors read back
    b.set_prior("dotted", 0.5)
    assert b.base_weights["dotted(o2)"] == 0.5  # exact: the prior set just above, read back
    # CON of the disjunction's atoms under the new base weights
    assert b.labels()["plain(o1)"] == pytest.approx(0.7 / (1 - 0.3 * 0.5), abs=1e-12)


def test_map_model_and_referent() -> None:
    from itl.language.parser import parse_refexpr

    b = small_belief()
    b.update(And((red("o1"), cube("o1"), Not(And((red("o2"), cube("o2")))), Not(And((red("o3"), cube("o3")))))))
    m = b.map_model()
    assert "o1" in m.unary["red"]
    assert b.predict_referent(parse_refexpr("the one red cube")) == frozenset({"o1"})
    assert b.predict_referent(parse_refexpr("a red cube")) == frozenset({"o1"})


def test_bad_input_is_rejected() -> None:
    with pytest.raises(EmbeddingError, match="o2"):
        Belief(["o1", "o2"], [[1.0, 0.0], [0.0, 0.0]])
    with pytest.raises(EmbeddingError, match="NaN"):
        Belief(["o1"], [[float("nan"), 1.0]])
    with pytest.raises(SceneDescriptionError, match="empty"):
        Belief([], np.zeros((0, 2)))
    b = small_belief()
    with pytest.raises(SceneDescriptionError, match="o9"):
        b.update(red("o9"))
    with pytest.raises(ItlError, match="ground formula"):
        from itl.language.parser import parse_refexpr

        b.update(parse_refexpr("a red cube"))
    with pytest.raises(ItlError, match="object"):
        b.update(Atom("object", (Const("o1"), Const("o2"))))


def test_relations_are_observed_closed_world() -> None:
    b = Belief(["o1", "o2"], [[1.0, 0.0], [0.0, 1.0]], relations=["left(o1,o2)"])
    left = Atom("left", (Const("o2"), Const("o1")))
    b.update(Or((left, red("o1"))))  # left(o2,o1) is false, so red(o1) must hold
    assert b.labels()["red(o1)"] == pytest.approx(1.0, rel=1e-9, abs=1e-12)
    with pytest.raises(InconsistentEvidence):
        b.update(left, source="o2 is left of o1")


@pytest.mark.parametrize("seed", range(15))
def test_refinement_equals_con_and_brute_force(seed: int) -> None:
    """belief.refinement().conjoin(φ1)…conjoin(φk).probability = CON_w(φ1 ∧ … ∧ φk | b), for every prefix,
    under both weight kinds; exactly equal to Belief.con and to enumeration within TOL."""
    rng = random.Random(seed)
    nrng = np.random.default_rng(seed)
    objects = [f"o{i}" for i in range(1, rng.randint(2, 3) + 1)]
    x = nrng.normal(size=(len(objects), 2))
    b = Belief(objects, x, tau=0.7)
    ref = Reference(objects, x, 0.7, {})
    for _ in range(2):
        f = random_formula(rng, objects, ["red", "cube"])
        try:
            b.update(f, source="random")
        except InconsistentEvidence:
            continue
        ref.update(f)
    if not b.vocabulary:
        b.update(red(objects[0]) | ~red(objects[0]))
        ref.update(red(objects[0]) | ~red(objects[0]))
    atoms = [f"{p}({o})" for o in objects for p in ref.vocab]
    for kind, w in (("grounded", ref.wg), ("base", ref.wb)):
        chain = b.refinement(kind)
        assert chain.probability == 1.0  # exact: the empty conjunction's probability is the literal 1.0
        conjuncts: list[Formula] = []
        for _ in range(rng.randint(1, 4)):
            g = random_formula(rng, objects, list(ref.vocab), depth=1)
            conjuncts.append(g)
            chain = chain.conjoin(g)
            whole = conjuncts[0]
            for h in conjuncts[1:]:
                whole = whole & h
            assert chain.probability == b.con(whole, kind)  # exact: the same WMC of the same canonical circuit, by the same operations
            ms = models(ref.delta, atoms, w)
            z = sum(p for _, p in ms)
            expected = sum(p for bits, p in ms if holds(whole, dict(zip(atoms, bits, strict=True)))) / z
            assert chain.probability == pytest.approx(expected, abs=TOL)
