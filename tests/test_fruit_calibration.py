"""The fruit protocol's confusion knob: seeded, recorded, off by default, bad values refused."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from itl.errors import ItlError
from itl.experiments.protocols.base import reading_text
from itl.experiments.protocols.fruit import ENVIRONMENTS, FruitConfig, make_stream
from itl.grounding.confusion import SCORE_RANGE, confuse, confuse_scores


def _embeddings(config: FruitConfig, run: int = 0) -> list[np.ndarray]:
    stream = make_stream(config, run)
    return [stream.worlds[i].embeddings for i in sorted(stream.worlds)]


def _detectors(config: FruitConfig, run: int = 0) -> list[dict[str, float]]:
    stream = make_stream(config, run)
    return [stream.worlds[i].detector for i in sorted(stream.worlds)]


def test_zero_leaves_the_worlds_exactly_as_rendered():
    from itl_sims.env import TabletopEnv

    from itl.interaction.scenes import fruit_world

    env = TabletopEnv("fruit")
    stream = make_stream(FruitConfig(runs=1, confusion=0.0), 0)
    for i, (seed, varieties) in enumerate(ENVIRONMENTS):  # run 0 plays E1..E4 in order
        plain = fruit_world(i, seed, varieties, env=env)
        assert stream.worlds[i].embeddings.tobytes() == plain.embeddings.tobytes()
        assert stream.worlds[i].detector == plain.detector
    assert "confusion" not in reading_text(FruitConfig(runs=1, confusion=0.0))
    assert FruitConfig().confusion == 0.95 and reading_text(FruitConfig()).endswith("confusion=0.95")  # exact: the configured default


def test_seeded_same_seed_same_perception_other_seed_or_run_other():
    config = FruitConfig(runs=2, confusion=0.5)
    a, b = _embeddings(config), _embeddings(config)
    assert all(x.tobytes() == y.tobytes() for x, y in zip(a, b, strict=True))
    assert _detectors(config) == _detectors(config)
    plain = _embeddings(FruitConfig(runs=1))
    other_seed = _embeddings(FruitConfig(runs=2, confusion=0.5, seed=1))
    for x, p, o in zip(a, plain, other_seed, strict=True):
        apples = slice(1, None)  # row 0 is the basket
        assert x[0].tobytes() == p[0].tobytes() == o[0].tobytes()
        assert not np.allclose(x[apples], p[apples]) and not np.allclose(x[apples], o[apples])
        np.testing.assert_allclose(np.linalg.norm(x, axis=1), 1.0, atol=1e-12)
    assert _detectors(FruitConfig(runs=2, confusion=0.5, seed=1)) != _detectors(config)
    assert _embeddings(config, run=1)[1].tobytes() != a[1].tobytes()  # run 1 also starts E1 E2, other draws


def test_confuse_by_hand():
    rng = np.random.default_rng(3)
    x = rng.normal(size=(4, 5))
    apples = [False, True, True, True]
    assert confuse(x, apples, 0.0, (0,)) is not None and confuse(x, apples, 0.0, (0,)).tobytes() == x.tobytes()
    out = confuse(x, apples, 0.4, (7, 1))
    assert out[0].tobytes() == x[0].tobytes()
    u = x[1:] / np.linalg.norm(x[1:], axis=1, keepdims=True)
    mu = u.mean(axis=0)
    s = math.sqrt(np.mean(np.sum((u - mu) ** 2, axis=1)) / 5)
    eps = np.stack([np.random.default_rng([0x636F6E66, 0, 7, 1, i]).standard_normal(5) for i in (1, 2, 3)])
    v = mu + 0.6 * (u - mu) + 0.4 * s * eps
    np.testing.assert_allclose(out[1:], v / np.linalg.norm(v, axis=1, keepdims=True), rtol=0, atol=1e-12)
    # at 1 an apple keeps nothing of its own: swapping two apples' embeddings changes no output row
    swapped = x[[0, 2, 1, 3]]
    np.testing.assert_allclose(confuse(swapped, apples, 1.0, (7, 1)), confuse(x, apples, 1.0, (7, 1)), atol=1e-12)


def test_confuse_scores_by_hand():
    scores = [0.62, 0.5, 0.45, 0.58]
    assert confuse_scores(scores, 0.0, (1,)) == scores
    out = confuse_scores(scores, 0.5, (2, 3))
    m, sd = np.mean(scores), np.std(scores)
    eps = [np.random.default_rng([0x636F6E66, 1, 2, 3, i]).standard_normal() for i in range(4)]
    assert out == [round(float(np.clip(m + 0.5 * (s - m) + 0.5 * sd * e, *SCORE_RANGE)), 4)
                   for s, e in zip(scores, eps, strict=True)]
    assert confuse_scores(scores[::-1], 1.0, (2, 3)) == confuse_scores(scores, 1.0, (2, 3))  # no information left


def test_recorded_in_config_json_and_the_reading(tmp_path):
    from itl.experiments.run.runner import run_experiment

    config = FruitConfig(runs=1, agents=("corr",), confusion=0.5)
    run_experiment(config, tmp_path / "x", workers=1, progress=False)
    assert json.loads((tmp_path / "x" / "config.json").read_text())["confusion"] == 0.5  # exact: the configured value read back
    assert "confusion=0.5" in reading_text(config)
    assert FruitConfig.from_dict(config.to_dict()) == config


@pytest.mark.parametrize("bad", [-0.1, float("nan"), float("inf"), 1.5, True, "0.5"])
def test_bad_confusion_is_refused_in_one_line(bad):
    with pytest.raises(ItlError, match="confusion") as err:
        FruitConfig(runs=1, confusion=bad)
    assert "\n" not in str(err.value)
    with pytest.raises(ItlError, match="confusion"):
        confuse(np.ones((2, 3)), [True, True], bad, (0,))


def test_cli_confusion_is_fruit_only_and_checked(tmp_path, capsys):
    from itl.cli import main

    assert main(["experiment", "rearrangement", "--confusion", "0.5", "--out", str(tmp_path / "r")]) == 1
    assert capsys.readouterr().err.strip() == ("itl experiment: error: --confusion is an option of the fruit "
                                                "protocol, not of rearrangement")
    assert main(["experiment", "fruit", "--confusion", "-1", "--out", str(tmp_path / "f")]) == 1
    err = capsys.readouterr().err.strip()
    assert "confusion -1.0 must be a number in [0, 1]" in err and "\n" not in err
    assert not (tmp_path / "r").exists() and not (tmp_path / "f").exists()
