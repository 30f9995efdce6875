"""The dialogue protocol end to end on synthetic scenes: byte-identical CSVs for a seed, resume, CLI."""

from __future__ import annotations

import pandas as pd
import pytest

from itl.cli import main
from itl.experiments.protocols.dialogue import THESIS_5_2_INSTRUCTION, V_TRAIN, DialogueConfig, make_agent, train_agent
from itl.experiments.protocols.resolution import make_stream
from itl.experiments.run.runner import run_experiment
from itl.logic.formula import content_symbols

FILES = ("results.csv", "turns.csv", "theta.csv", "theta_trajectory.csv", "stats.csv", "traces.txt", "table_5_2.txt")


def config(**kw) -> DialogueConfig:
    base = dict(runs=2, tasks=2, train_tasks=2, scenes="synthetic", agents=("sem", "base"), objects=(4, 5))
    return DialogueConfig(**{**base, **kw})


def test_same_seed_same_bytes_and_resume(tmp_path) -> None:
    cfg = config()
    a = run_experiment(cfg, tmp_path / "a", progress=False)
    run_experiment(cfg, tmp_path / "b", progress=False)
    for name in FILES:
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes(), name  # exact: same machine, same arithmetic: the contract's byte-identity
    # interrupted: run 1's turns table and result CSV never written -> only run 1 is redone, same bytes
    runs = tmp_path / "a" / "runs"
    kept = (runs / "run_000.csv").stat().st_mtime_ns
    (runs / "run_001.turns.csv").unlink()
    (runs / "run_001.csv").unlink()
    (tmp_path / "a" / "turns.csv").unlink()
    again = run_experiment(cfg, tmp_path / "a", progress=False)
    assert (runs / "run_000.csv").stat().st_mtime_ns == kept
    pd.testing.assert_frame_equal(a, again)
    for name in FILES:
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes(), name  # exact: same machine, same arithmetic: the contract's byte-identity
    results = pd.read_csv(tmp_path / "a" / "results.csv")
    turns = pd.read_csv(tmp_path / "a" / "turns.csv")
    assert len(results) == 2 * 2 * 2
    # the task reward is the act's ±1 minus the realised question costs, and turns add up to it
    per_task = turns.groupby(["run", "agent", "task"])["reward"].sum()
    for _, r in results.iterrows():
        assert per_task[(r["run"], r["agent"], r["task"])] == pytest.approx(r["reward"], abs=1e-12)
        assert r["reward"] == pytest.approx(r["act_reward"] - r["question_cost"], abs=1e-12)
    stats = pd.read_csv(tmp_path / "a" / "stats.csv")
    assert set(stats["comparison"]) == {"sem-base", "sem"} and stats["thesis_p"].notna().any()


def test_training_uses_v_train_and_matches_itl_train(tmp_path) -> None:
    cfg = config(train_tasks=3)
    stream = make_stream(cfg, 0, symbols=V_TRAIN, salt=(1,), tasks=3)
    assert all(set(content_symbols(t.ref)) <= set(V_TRAIN) for t in stream.tasks)
    theta, trajectory = train_agent(cfg, 0, "sem")
    assert len(trajectory) == 3 and list(trajectory[["theta_info", "theta_reward"]].iloc[-1]) == theta
    out = tmp_path / "train"
    assert main(["train", "dialogue", "--agent", "sem", "--tasks", "3", "--scenes", "synthetic", "--objects", "4-5",
                 "--no-progress", "--out", str(out)]) == 0
    import json

    assert json.loads((out / "theta.json").read_text())["theta"]["sem"] == pytest.approx(theta, abs=0)
    assert (out / "trajectory.png").is_file()
    agent = make_agent(cfg, 0, "mix1", theta)
    assert agent.spec.decision == "sem" and agent.questions.policy.settings.analysis == "sem"


def test_cli_bad_theta_file_is_one_line(tmp_path, capsys) -> None:
    code = main(["experiment", "dialogue", "--theta", str(tmp_path / "missing.json"), "--scenes", "synthetic",
                 "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert code == 1 and err.count("\n") == 1 and "missing.json" in err


def _table_5_2_frames(thesis_at: tuple[int, int] | None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Two runs × two tasks × two agents: run 0 task 1 is a `the 2` task the agents play differently, and
    the thesis's instruction (if placed) stands at ``thesis_at`` with both agents alike."""
    rows, turns = [], []
    for run in (0, 1):
        for task in (0, 1):
            text = "Show me the two starry objects." if task == 1 else "Show me every cube."
            if (run, task) == thesis_at:
                text = THESIS_5_2_INSTRUCTION
            for agent, asked in (("sem", 1), ("base", 1 + int((run, task) == (0, 1)))):
                rows.append({"run": run, "agent": agent, "task": task, "scene": task, "instruction": text,
                             "quantifier": "_the_2_q" if " two " in text else "_every_q", "truth": "o1 o2",
                             "correct": 1, "questions": int(asked), "reward": 1.0 - 0.3 * asked, "f1": 1.0})
                turns.append({"run": run, "agent": agent, "task": task, "action": f"{agent} acts on {run}/{task}",
                              "reply": "Correct."})
    return pd.DataFrame(turns), pd.DataFrame(rows)


def test_table_5_2_takes_the_thesis_instruction_when_the_stream_has_it() -> None:
    from itl.experiments.protocols.dialogue import conversation_task, conversations_text

    turns, results = _table_5_2_frames(None)
    assert conversation_task(turns, results) == (0, 1)  # the first `the n` task the agents play differently
    text = conversations_text(turns, results, 0, 1)
    assert text.splitlines()[0] == ('Table 5.2 (ours): run 0, task 1, scene 1: "Show me the two starry objects." '
                                    "(true referent: o1 o2)")
    turns, results = _table_5_2_frames((1, 0))
    assert conversation_task(turns, results) == (1, 0)  # in a later run, on a task the agents play alike
    lines = conversations_text(turns, results, 1, 0).splitlines()
    assert lines[:2] == [f"The thesis's Table 5.2 instruction, \"{THESIS_5_2_INSTRUCTION}\", as our agents played it.",
                         f'Table 5.2 (ours): run 1, task 0, scene 0: "{THESIS_5_2_INSTRUCTION}" (true referent: o1 o2)']
    assert lines[2:6] == ["", "π_sem  (reward +0.70, F1 1.00, 1 questions)", f"  T: {THESIS_5_2_INSTRUCTION}",
                          "  L: sem acts on 1/0"]
