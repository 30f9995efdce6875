"""``itl reproduce chapter-5|chapter-6``: the plans of readings as data, the readings reaching the configs,
the f1=final rescoring equal to a run under it, and a tiny execution writing the tables with a reading column."""

from __future__ import annotations

import dataclasses
import json

import pandas as pd
import pytest

from itl.cli import main
from itl.experiments.protocols.dialogue import DialogueConfig
from itl.experiments.protocols.fruit import FruitConfig
from itl.experiments.protocols.rearrangement import PRIOR_SETTINGS, RearrangementConfig
from itl.experiments.run.runner import run_experiment
from itl.experiments.thesis import chapter5 as c5
from itl.experiments.thesis import chapter6 as c6
from itl.experiments.thesis.rescoring import rescore_final

CODE5 = {"f1": "first", "trainer": "code", "entropy_scope": "task", "new_symbol_label": "half", "questions": "code",
         "entropy": "marginals", "act_value": "referent"}
TEXT5 = {"f1": "first", "trainer": "algorithm2", "entropy_scope": "all", "new_symbol_label": "prior",
         "questions": "subsets", "entropy": "weights", "act_value": "model"}


def test_chapter_5_plan_lists_every_folder_once_with_the_named_readings() -> None:
    assert dict(c5.CODE.options) == CODE5 and dict(c5.THESIS_TEXT.options) == TEXT5
    runs = c5.plan()
    folders = [r.folder for r in runs]
    assert len(folders) == len(set(folders))
    names = [r.reading.name for r in runs]
    assert names[:4] == ["code", "code", "thesis-text", "thesis-text"]
    assert {r.reading.name for r in runs} == {r.name for r in c5.READINGS}
    for r in runs:
        if r.reading.name.startswith("code+"):  # the featurizer is a protocol setting the code reading leaves
            base = {**CODE5, "featurizer": "default"}
            diff = {k for k in r.reading.options if r.reading.options[k] != base[k]}
            assert len(diff) == 1
            k = diff.pop()
            assert r.reading.name == f"code+{k.replace('_', '-')}={r.reading.options[k]}"
    trainer = [r for r in runs if r.reading.name.startswith("code+trainer=")]
    assert sorted(r.folder for r in trainer) == ["code+trainer=algorithm2/theta_train", "code+trainer=plain/theta_train"]
    rescored = {r.folder: r.rescored_from for r in runs if r.rescored_from}
    assert rescored == {"code+f1=final/theta_train": "code/theta_train",
                        "code+f1=final/theta_thesis": "code/theta_thesis"}
    learned = [r.folder for r in runs if r.reading.name == "code+featurizer=learned"]
    assert learned == ["code+featurizer=learned/theta_thesis"]  # under the thesis's θ only
    assert len(runs) == 21
    alone = c5.plan([c5.READINGS[2]])  # code+f1=final alone still plans its source first
    assert [r.folder for r in alone] == ["code/theta_train", "code+f1=final/theta_train", "code/theta_thesis",
                                         "code+f1=final/theta_thesis"]


def test_chapter_5_configs_carry_the_reading_and_the_trainers_own_parameters() -> None:
    base = c5.config(runs=2, tasks=3, seed=7)
    for run in c5.plan():
        cfg = c5.to_config(run, base)
        assert all(getattr(cfg, k) == v for k, v in run.reading.options.items())
        assert (cfg.theta, cfg.runs, cfg.tasks, cfg.seed) == (run.theta, 2, 3, 7)
        own = DialogueConfig(trainer=cfg.trainer)
        assert (cfg.alpha, cfg.gamma, cfg.epsilon) == (own.alpha, own.gamma, own.epsilon)
    code = c5.to_config(c5.plan()[0], base)
    assert code.epsilon == 0.0 and code.trainer == "code"  # exact: the configured value
    mine = c5.to_config(c5.plan()[0], dataclasses.replace(base, alpha=0.05))  # set by hand: kept
    assert mine.alpha == 0.05  # exact: the configured value read back


def test_chapter_6_plan_and_configs() -> None:
    assert c6.CODE.options["act_eig"] == "mean" and c6.CODE.options["move_quantifiers"] == "code"
    assert (c6.CODE.options["basket"], c6.CODE.options["confusion"]) == ("fixed", 0.95)  # exact: configured options
    assert (c6.THESIS_TEXT.options["act_eig"], c6.THESIS_TEXT.options["entropy"]) == ("mean", "weights")
    runs = c6.plan()
    folders = [r.folder for r in runs]
    assert len(folders) == len(set(folders)) == 21
    parts = {r.folder: r.part for r in runs}
    assert parts["rearrangement/code+featurizer=learned"] == "rearrangement" and "fruit/code+featurizer=learned" not in parts
    assert parts["fruit/code+act-eig=pairs"] == "fruit" and "rearrangement/code+act-eig=pairs" not in parts
    assert "rearrangement/code+basket=grounded" not in parts and "fruit/code+move-quantifiers=protocol" not in parts
    for r in runs:
        base = RearrangementConfig() if r.part == "rearrangement" else FruitConfig()
        cfg = c6.to_config(r, base)
        own = {f.name for f in dataclasses.fields(base)}
        assert all(getattr(cfg, k) == v for k, v in r.reading.options.items() if k in own)
    assert RearrangementConfig().eig_samples == 0


def test_default_plans_are_the_trimmed_selection() -> None:
    c5_runs = c5.default_plan()
    assert [r.folder for r in c5_runs] == ["code/theta_train", "code/theta_thesis", "code+f1=final/theta_train",
                                           "code+f1=final/theta_thesis", "thesis-text/theta_thesis"]
    assert [r.rescored_from for r in c5_runs][2:4] == ["code/theta_train", "code/theta_thesis"]
    assert [r.runs for r in c5_runs] == [None, None, None, None, 2]
    assert [c5.to_config(r, DialogueConfig()).runs for r in c5_runs] == [5, 5, 5, 5, 2]
    assert c5.to_config(c5_runs[4], DialogueConfig(runs=1)).runs == 1  # never more than asked for
    assert c5.plan_text(c5_runs).splitlines()[4].endswith("--runs 2")
    # the reading run on its own has the same folder with the same runs (a rerun into docs/results resumes it)
    alone = c5.plan([c5.THESIS_TEXT])
    assert [(r.folder, c5.to_config(r, DialogueConfig()).runs) for r in alone] == [
        ("thesis-text/theta_train", 5), ("thesis-text/theta_thesis", 2)]
    c6_runs = c6.default_plan()
    assert [r.folder for r in c6_runs] == [
        "rearrangement/code", "rearrangement/code+f1=final", "fruit/code", "fruit/code+f1=final",
        "fruit/thesis-text", "fruit/code+act-eig=pairs", "fruit/code+basket=grounded", "fruit/code+confusion=0.0"]
    assert set(c5.DEFAULT_PLAN) <= {r.name for r in c5.READINGS} and set(c6.DEFAULT_PLAN) <= {r.name for r in c6.READINGS}


def test_f1_final_rescored_from_first_equals_a_run_under_final(tmp_path) -> None:
    base = RearrangementConfig(runs=1, tasks=3, scenes="synthetic", agents=("sem", "corr"), act_eig="mean",
                               f1="first")
    first = run_experiment(base, tmp_path / "first", progress=False)
    final = run_experiment(dataclasses.replace(base, f1="final"), tmp_path / "final", progress=False)
    pd.testing.assert_frame_equal(rescore_final(first), final, check_exact=True)


def test_chapter_5_tiny_plan_writes_table_5_1_with_reading_and_theta(tmp_path) -> None:
    base = c5.config(runs=1, tasks=2, scenes="synthetic", train_tasks=2)
    runs = c5.plan([c5.CODE, c5.READINGS[2]])  # code and code+f1=final (rescored)
    assert c5.execute(runs, base, tmp_path, progress=False) == [r.folder for r in runs]
    table = c5.assemble(runs, base, tmp_path)
    saved = pd.read_csv(tmp_path / "table_5_1.csv", keep_default_na=False)
    assert len(saved) == len(table) > 0
    assert set(zip(saved.reading, saved.theta, strict=True)) == {("code", "train"), ("code", "thesis"),
                                                    ("code+f1=final", "train"), ("code+f1=final", "thesis")}
    assert (saved.status == "ok").all() and "finding_matched" in saved.columns
    assert saved[saved.reading == "code"].options.str.contains("f1=first").all()
    assert not saved[saved.reading == "code+f1=final"].options.str.contains("f1=").any()  # final: the default
    cfg = json.loads((tmp_path / "code/theta_train/config.json").read_text())
    assert {k: cfg[k] for k in CODE5} == CODE5 and cfg["theta"] == "train"
    run_experiment(dataclasses.replace(c5.to_config(runs[0], base), f1="final"), tmp_path / "real", progress=False)
    rescored = pd.read_csv(tmp_path / "code+f1=final/theta_train/results.csv", keep_default_na=False)
    pd.testing.assert_frame_equal(rescored, pd.read_csv(tmp_path / "real/results.csv", keep_default_na=False))


def test_chapter_6_tiny_plan_writes_both_tables_with_reading(tmp_path) -> None:
    runs = c6.plan([c6.CODE, c6.READINGS[2]])
    c6.execute(runs, RearrangementConfig(runs=1, tasks=2, scenes="synthetic"), FruitConfig(runs=1), tmp_path,
               progress=False)
    tables = c6.assemble(runs, tmp_path)
    t62 = pd.read_csv(tmp_path / "rearrangement/table_6_2.csv", keep_default_na=False)
    assert list(dict.fromkeys(t62.reading)) == ["code", "code+f1=final"] and len(t62) == len(tables["table_6_2"])
    assert sorted(t62.setting.unique()) == sorted(f"priors={s}" for s in PRIOR_SETTINGS)
    assert "finding_matched" in t62.columns and not t62.options.str.contains("priors=").any()
    assert t62[t62.reading == "code"].options.str.contains("f1=first, entropy-scope=task").all()
    by_tasks = pd.read_csv(tmp_path / "rearrangement/table_6_2_by_tasks.csv", keep_default_na=False)
    assert list(dict.fromkeys(by_tasks.reading)) == ["code", "code+f1=final"] and len(by_tasks) == 8
    assert set(by_tasks.comparison) == {"sem-base"} and set(by_tasks.metric) == {"cR"}
    t64 = pd.read_csv(tmp_path / "fruit/table_6_4.csv", keep_default_na=False)
    assert list(dict.fromkeys(t64.reading)) == ["code", "code+f1=final"]
    assert set(t64.metric) == {"cR", "mF1", "attempts"} and "finding_matched" in t64.columns
    cfg = json.loads((tmp_path / "fruit/code/config.json").read_text())
    assert (cfg["basket"], cfg["confusion"], cfg["act_eig"], cfg["f1"]) == ("fixed", 0.95, "mean", "first")  # exact: configured options read back from config.json
    plan = json.loads((tmp_path / "plan.json").read_text())
    assert [p["status"] for p in plan] == ["ok"] * 4


@pytest.mark.parametrize("chapter, folder, trimmed", [("chapter-5", "code+trainer=plain/theta_train", True),
                                                      ("chapter-6", "fruit/code+confusion=0.0", False)])
def test_cli_prints_the_plan(chapter, folder, trimmed, capsys) -> None:
    assert main(["reproduce", chapter, "--plan", "--readings", "all"]) == 0
    assert folder in capsys.readouterr().out
    assert main(["reproduce", chapter, "--plan"]) == 0
    assert (folder not in capsys.readouterr().out) is trimmed
    assert main(["reproduce", chapter, "--plan", "--readings", "code,mine"]) == 1
    assert "unknown reading mine" in capsys.readouterr().err
