"""Teacher answers against a direct set-theoretic reading; the task stream is shared and reproducible."""

from dataclasses import replace

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from itl_sims.concepts import COLOURS, SHAPES

from itl.experiments.protocols.resolution import ResolutionConfig, make_stream
from itl.interaction.ground_truth import GroundTruth
from itl.interaction.scenes import synthetic_world
from itl.interaction.tasks import sample_task
from itl.language.messages import Correct, NoHereItIs
from itl.language.parser import parse_refexpr

LABELS = ["red", "blue", "cube", "dotted"]


def _truth(kind, n, pointed, sat, reading):
    """Whether `pointed` is a correct answer, straight from the referent column of the quantifier table
    (docs/method.md, Semantics); for `a` under the "set" reading the referent {{o} : o ∈ sat} must equal {{o} : o ∈ pointed}."""
    if kind == "a" and reading == "set":
        return pointed == sat and len(sat) >= 1
    if kind == "a":
        return len(pointed) == 1 and pointed <= sat
    if kind == "every":
        return pointed == sat and len(sat) >= 1
    return pointed == sat and len(sat) == n


@settings(max_examples=150, deadline=None)
@given(st.integers(2, 6).flatmap(lambda n: st.tuples(
    st.just(n),
    st.lists(st.sets(st.sampled_from(LABELS)), min_size=n, max_size=n),
    st.sets(st.sampled_from(LABELS), min_size=1, max_size=2),
    st.sampled_from(["a", "every", "the"]), st.integers(1, 3),
    st.sets(st.integers(0, n - 1)), st.sampled_from(["set", "member"]))))
def test_teacher_agrees_with_set_theoretic_referents(case):
    from itl.logic.model import Model

    n, labels, symbols, kind, count, pointed_idx, reading = case
    objects = tuple(f"o{i + 1}" for i in range(n))
    unary = {p: frozenset(o for o, ls in zip(objects, labels, strict=True) if p in ls) for p in LABELS}
    model = Model(objects, unary)
    words = " ".join(s for s in sorted(symbols) if s != "cube") + (" cube" if "cube" in symbols else " object")
    number = ["one", "two", "three"][count - 1]
    det = {"a": "a", "every": "every", "the": f"the {number}"}[kind]
    plural = kind == "the" and count > 1
    ref = parse_refexpr(f"{det} {words.strip()}{'s' if plural else ''}")
    sat = frozenset(o for o in objects if all(o in unary[s] for s in symbols))
    pointed = frozenset(objects[i] for i in pointed_idx)
    teacher = GroundTruth(model)
    truth = _truth(kind, count, pointed, sat, reading)
    assert teacher.is_correct(ref, pointed, reading) == truth
    if not teacher.referent(ref):  # referential failure: nothing to point at
        assert not truth
        return
    feedback = teacher.feedback(ref, pointed, reading)
    if truth:
        assert isinstance(feedback, Correct)
    else:
        assert isinstance(feedback, NoHereItIs)
        assert _truth(kind, count, frozenset(feedback.pointing), sat, reading)
        if kind == "a" and reading == "member":  # the first true satisfier in object order
            assert feedback.pointing == (min(sat, key=objects.index),)
        if kind == "a" and reading == "set":  # every true satisfier, in object order
            assert feedback.pointing == tuple(o for o in objects if o in sat)


def test_sampled_tasks_refer_and_follow_quantifier_probability():
    rng = np.random.default_rng(0)
    kinds = []
    for i in range(300):
        world = synthetic_world(i, i, 7)
        task = sample_task(world, i, rng, 0.7)
        teacher = GroundTruth(world.model)
        assert teacher.referent(task.ref), task.text
        assert task.satisfiers == teacher.satisfiers(task.ref)
        assert parse_refexpr(task.text.removeprefix("Show me ").rstrip(".")) == task.ref
        kinds.append(task.ref.quantifier.kind)
    share = np.mean([k != "a" for k in kinds])
    assert 0.6 < share < 0.8  # binomial(300, 0.7): ±4 sd ≈ ±0.1
    assert {"a", "every", "the"} <= set(kinds)


def test_stream_reproducible_and_independent_of_agents():
    cfg = ResolutionConfig(runs=1, tasks=8, scenes="synthetic", seed=5)
    a = make_stream(cfg, 0)
    b = make_stream(replace(cfg, agents=("base",)), 0)
    assert [t.text for t in a.tasks] == [t.text for t in b.tasks]
    for sid in a.worlds:
        assert a.worlds[sid].model == b.worlds[sid].model
        assert np.array_equal(a.worlds[sid].embeddings, b.worlds[sid].embeddings)
    c = make_stream(replace(cfg, seed=6), 0)
    assert [t.text for t in a.tasks] != [t.text for t in c.tasks]
    assert len(a.tasks) == 8 and {t.scene_id for t in a.tasks} == {0, 1, 2, 3}


def test_synthetic_world_has_one_label_per_group():
    w = synthetic_world(0, 1, 8)
    for o in w.objects:
        labels = {p for p, ext in w.model.unary.items() if o in ext}
        assert len(labels & set(COLOURS)) == 1 and len(labels & set(SHAPES)) == 1 and len(labels) == 3
