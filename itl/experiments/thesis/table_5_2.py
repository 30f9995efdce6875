"""Table 5.2 on the thesis's Fig. 5.3 scene: "Show me the two starry green cubes." as each agent plays it.

The chapter-5 protocol plays the thesis's Table 5.2 instruction once after each run's evaluation, on a seeded
scene with two starry green cubes.  Here the scene is the one of Fig. 5.3, as a scene file built from what
the thesis's text states about it (``itl_kb/fig_5_3_scene.json``: its ``stated`` list; the number of objects,
the other objects and the layout are guessed, its ``guessed`` list).  The agents are those of the `code`
reading with the thesis's θ (the θ of Table 5.2's agents), each playing the probe after its 60 evaluation
tasks, in the state they left it in.  ``itl reproduce table-5.2 --out DIR`` (and ``itl reproduce all``, into
``chapter5/table_5_2_fig_5_3``) writes ``table_5_2_results.csv``, ``table_5_2_turns.csv``, ``table_5_2.txt`` and
``scene.json`` (the scene file used); a folder that already holds every run's rows is kept.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from itl.experiments.protocols.dialogue import DialogueConfig, probe_text, run_once
from itl.experiments.protocols.thesis_example import fig_5_3_labels, fig_5_3_scene
from itl.experiments.report.io import atomic_write_csv, atomic_write_text
from itl.experiments.thesis import chapter5

FOLDER = "table_5_2_fig_5_3"  # under chapter5/


def config(runs: int = 5, seed: int = 0, scenes: str = "sim", tasks: int = 60) -> DialogueConfig:
    """The `code` reading with the thesis's θ (chapter 5's ``code/theta_thesis``)."""
    run = chapter5.PlannedRun("code/theta_thesis", chapter5.CODE, "thesis")
    return chapter5.to_config(run, chapter5.config(runs=runs, tasks=tasks, seed=seed, scenes=scenes))


def reproduce(out: str | Path, cfg: DialogueConfig | None = None, workers: int = 1) -> pd.DataFrame:
    """Play the Fig. 5.3 probe after each run's evaluation (or keep a folder that has it); returns its rows.
    ``workers`` > 1: the runs in that many spawned processes (each run is seeded on its own, so the rows are
    the same; they are kept in run order)."""
    cfg = cfg or config()
    out = Path(out)
    done = out / "table_5_2_results.csv"
    if done.is_file():
        kept = pd.read_csv(done, keep_default_na=False)
        if len(kept) == cfg.runs * len(cfg.agents):
            _write_text(out, kept, pd.read_csv(out / "table_5_2_turns.csv", keep_default_na=False), cfg)
            return kept
    labels = fig_5_3_labels()
    jobs = [(cfg, run, labels) for run in range(cfg.runs)]
    if workers > 1 and cfg.runs > 1:
        import multiprocessing
        import os
        from concurrent.futures import ProcessPoolExecutor

        from itl.experiments.run.shutdown import exit_with_parent, workers_stopped_on_error

        ctx = multiprocessing.get_context("spawn")  # (no forked MuJoCo / GL / torch state)
        with (ProcessPoolExecutor(max_workers=min(workers, cfg.runs), mp_context=ctx, initializer=exit_with_parent,
                                  initargs=(os.getpid(),)) as pool, workers_stopped_on_error(pool)):
            played = list(pool.map(_probe, jobs))
    else:
        played = [_probe(job) for job in jobs]
    rows = pd.concat([r for r, _ in played], ignore_index=True)
    turn_rows = pd.concat([t for _, t in played], ignore_index=True)
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / "scene.json", json.dumps(fig_5_3_scene(), indent=2) + "\n")
    atomic_write_csv(out / "table_5_2_turns.csv", turn_rows)
    _write_text(out, rows, turn_rows, cfg)
    atomic_write_csv(done, rows)  # last: a folder with it is whole
    return rows


def _probe(job: tuple[DialogueConfig, int, object]) -> tuple[pd.DataFrame, pd.DataFrame]:
    """One run's evaluation, then the probe: (its Table 5.2 rows, its turns)."""
    cfg, run, labels = job
    _, _, tables = run_once(cfg, run, None, None, probe_labels=labels)
    return tables["table_5_2_results"], tables["table_5_2_turns"]


def _write_text(out: Path, rows: pd.DataFrame, turn_rows: pd.DataFrame, cfg: DialogueConfig) -> None:
    atomic_write_text(out / "table_5_2.txt", "On the thesis's Fig. 5.3 scene (scene.json: what the text states, the "
                      "rest guessed).\n" + probe_text(turn_rows, rows, int(rows["run"].min()), cfg.tasks,
                                                       scene="the Fig. 5.3 scene, laid out by its run's seed"))
