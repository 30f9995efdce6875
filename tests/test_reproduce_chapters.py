"""``itl reproduce chapter-5|chapter-6|all``: the chapters' protocols at their defaults, one command each.

Small sizes on synthetic scenes: the point is that the command runs exactly the protocol the experiment
command runs (same config, hence the same rows) and writes the thesis-shaped tables."""

from __future__ import annotations

import dataclasses
import json

import pandas as pd
import pytest

from itl.cli import main
from itl.experiments.protocols.dialogue import DialogueConfig
from itl.experiments.protocols.fruit import FruitConfig
from itl.experiments.protocols.rearrangement import PRIOR_SETTINGS, RearrangementConfig
from itl.experiments.thesis import chapter5, chapter6


def test_chapter_5_is_the_dialogue_experiment_under_each_reading_and_both_thetas(tmp_path) -> None:
    assert chapter5.config() == DialogueConfig()  # the protocol's defaults, then each reading's options
    a = tmp_path / "reproduce"
    small = ["--runs", "1", "--tasks", "3", "--train-tasks", "4", "--scenes", "synthetic", "--no-progress"]
    assert main(["reproduce", "chapter-5", "--out", str(a), "--readings", "code", *small]) == 0
    for theta in ("train", "thesis"):
        b = tmp_path / f"experiment_{theta}"
        flags = chapter5.CODE.flags().split()
        assert main(["experiment", "dialogue", "--out", str(b), "--theta", theta, *flags, *small]) == 0
        got = a / "code" / f"theta_{theta}"
        assert json.loads((got / "config.json").read_text()) == json.loads((b / "config.json").read_text())
        for name in ("results.csv", "turns.csv", "theta.csv", "stats.csv", "table_5_2.txt"):
            assert (got / name).read_bytes() == (b / name).read_bytes(), (theta, name)  # exact: same machine, same arithmetic: the contract's byte-identity
    table = pd.read_csv(a / "table_5_1.csv", keep_default_na=False)
    assert sorted(table["theta"].unique()) == ["thesis", "train"] and set(table["reading"]) == {"code"}
    assert {"thesis_p", "p_value"} <= set(table.columns)


def test_chapter_6_writes_both_tables(tmp_path) -> None:
    tables = chapter6.reproduce(tmp_path, RearrangementConfig(runs=2, tasks=2, scenes="synthetic"),
                                FruitConfig(runs=2), progress=False)
    t62 = pd.read_csv(tmp_path / "rearrangement" / "table_6_2.csv", keep_default_na=False)
    assert sorted(t62["setting"].unique()) == sorted(f"priors={s}" for s in PRIOR_SETTINGS)
    assert len(t62) == len(tables["table_6_2"])
    for setting in PRIOR_SETTINGS:
        assert (tmp_path / "rearrangement" / f"priors_{setting}" / "results.csv").is_file()
    t64 = pd.read_csv(tmp_path / "fruit" / "table_6_4.csv", keep_default_na=False)
    assert len(t64) == len(tables["table_6_4"]) > 0
    fruit = pd.read_csv(tmp_path / "fruit" / "results.csv")
    assert sorted(fruit["run"].unique()) == [0, 1]


@pytest.mark.parametrize("argv, message", [
    (["reproduce", "chapter-5"], "chapter-5 needs --out DIR"),
    (["reproduce", "all"], "all needs --out DIR"),
    (["reproduce", "relational", "--plan"], "--plan lists a chapter's runs"),
])
def test_cli_errors_are_one_line(argv, message, capsys) -> None:
    assert main(argv) == 1
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err


def test_relational_is_chapter_4_with_pps_and_the_head_agent(tmp_path) -> None:
    from itl.experiments.protocols.resolution import ResolutionConfig
    from itl.experiments.thesis import relational

    cfg = relational.config()
    assert cfg == dataclasses.replace(ResolutionConfig(), relational=0.5, agents=("sem", "base", "head"))
    assert main(["reproduce", "relational", "--out", str(tmp_path), "--runs", "2", "--tasks", "4",
                 "--scenes", "synthetic", "--no-progress"]) == 0
    table = pd.read_csv(tmp_path / "table_relational.csv", keep_default_na=False)
    assert list(table["comparison"]) == ["sem-head", "sem-head", "sem-head", "sem-head", "sem-base", "sem-base"]
    beyond = table[table["setting"] == "objects=14-16"]
    assert len(beyond) == 4 and set(beyond["finding"]) == {relational.EXTENSION_FINDING}
    assert set(beyond["status"]) == {"ok"} and beyond["thesis_p"].eq("").all()
    ran = json.loads((relational.extension_folder(tmp_path, (14, 16)) / "config.json").read_text())
    assert ran["objects"] == [14, 16] and ran["relational"] == 0.5  # exact: the configured value read back
    stats = pd.read_csv(tmp_path / "stats.csv", keep_default_na=False)
    got = stats[(stats["comparison"] == "sem-head")] if "comparison" in stats.columns else stats
    assert len(got) > 0
