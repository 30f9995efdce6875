"""Small runs of every protocol and of scripted chats, whose outputs are kept as fixtures in tests/data/golden.

The fixtures were written by ``python -m tests.golden`` before the conversation layer was renovated; the test
``tests/test_conversation_golden.py`` reruns the same settings and compares them under the reproducibility contract
(every text line, decision and integer identical, floats within the tie rule's tolerance; docs/method.md,
"Reproducibility"), so a restructuring of the layers above the belief that changes any result, turn, trace or
chat line fails, on any CPU.  Rewrite the fixtures only for a change that is meant to alter the outputs, and say
so in its commit.
"""

from __future__ import annotations

import contextlib
import io
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).parent / "data" / "golden"

# the readings the fixtures were written under: the defaults then; the defaults became the authors' code's
# later (docs/method.md, Readings), so the fixtures name these, which the options must still reproduce exactly
BEFORE = dict(f1="final", entropy_scope="all")
MOVES_BEFORE = dict(BEFORE, act_eig="pairs", move_quantifiers="protocol")
# (protocol, settings): small, but each one asks, acts, is corrected and (dialogue) trains θ
EXPERIMENTS: dict[str, tuple[str, dict]] = {
    "resolution": ("resolution", dict(runs=2, tasks=6, tasks_per_scene=2, objects=(4, 6), scenes="synthetic", seed=3,
                                      relational=0.3)),
    "dialogue": ("dialogue", dict(runs=1, tasks=3, train_tasks=3, scenes="synthetic", objects=(4, 5), seed=4,
                                  trainer="plain", **BEFORE)),
    "rearrangement": ("rearrangement", dict(runs=1, tasks=3, objects=(5, 6), scenes="synthetic", seed=1,
                                            **MOVES_BEFORE)),
    "rearrangement-fixed": ("rearrangement", dict(runs=1, tasks=2, objects=(5, 6), scenes="synthetic", seed=2,
                                                  questions="fixed", **MOVES_BEFORE)),
    "fruit": ("fruit", dict(runs=2, orderings="6", seed=0, f1="final", entropy_scope="all", act_eig="pairs",
                            basket="grounded", confusion=0.0)),
}
# the files of an experiment's folder that depend on the seed alone (no pictures, no timing)
KEPT = ("results.csv", "stats.csv", "traces.txt", "turns.csv", "theta.csv", "theta_trajectory.csv", "table_5_2.txt")

SCENE = {"objects": ["o1", "o2", "o3", "o4", "o5"],
         "labels": {"o1": ["blue", "cylinder"], "o2": ["red", "cube"], "o3": ["green", "cube"],
                    "o4": ["red", "cylinder"], "o5": ["blue", "cube"]}}
# (script lines, chat options): one chat that asks (eig), one that is corrected and plays a move task
CHATS: dict[str, tuple[str, list[str]]] = {
    "chat-eig": ("\n".join(["Show me the one red cube.", "Here it is. o2", "Correct.", "Show me every cube.",
                            "Here it is. o2 o3 o5", "Correct.", "Show me a blue object.", "Here it is. o1 o5",
                            "Correct.", "Show me the two red objects.", "Correct.", "Show me the one red cube.",
                            "Correct.", ":belief"]) + "\n", ["--question-policy", "eig"]),
    "chat-move": ("\n".join(["Show me the one green cube.", "No. Here it is. o3", "Show me every red object.",
                             "No. This is a red cube. o2",
                             "Move the one red cube to the left of the one blue cylinder.", "", "", "",
                             "You have executed the task correctly.", "Show me the one blue cube.", "Correct.",
                             "Yes.", ":belief", ":why o1 cube"]) + "\n", ["--question-policy", "never"]),
    "chat-sim": ("\n".join(["Show me the one cyan cube.", "No. Here it is. o3", "Show me the one cyan cube.",
                            "Correct.", "Show me the two dotted cylinders.", "No. Here it is. o2 o4",
                            ":belief"]) + "\n", ["--seed", "3", "--objects", "6", "--question-policy", "never"]),
}


def experiment(name: str, out: Path) -> Path:
    """Run the experiment ``name`` into ``out``."""
    from itl.experiments.protocols.registry import get_protocol
    from itl.experiments.run.runner import run_experiment

    protocol, settings = EXPERIMENTS[name]
    run_experiment(get_protocol(protocol).config(**settings), out, progress=False)
    return out


def chat(name: str, out: Path) -> dict[str, str]:
    """Play the chat ``name`` in ``out``: its transcript (paths of ``out`` written as ``OUT``) and memory."""
    import json

    from itl.cli import main

    script, options = CHATS[name]
    out.mkdir(parents=True, exist_ok=True)
    (out / "lesson.txt").write_text(script)
    scene = [] if "--seed" in options else ["--scene", str(out / "scene.json")]
    (out / "scene.json").write_text(json.dumps(SCENE))
    printed, errors = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(printed), contextlib.redirect_stderr(errors):
        code = main(["chat", *scene, *options, "--script", str(out / "lesson.txt"), "--memory",
                     str(out / "memory.json"), "--out", str(out / "pictures")])
    text = f"exit {code}\n--- stdout\n{printed.getvalue()}--- stderr\n{errors.getvalue()}"
    return {"transcript.txt": text.replace(str(out), "OUT"), "memory.json": (out / "memory.json").read_text()}


def outputs(name: str, scratch: Path) -> dict[str, str]:
    """The kept files of ``name`` (an experiment or a chat), run in the folder ``scratch``."""
    if name in CHATS:
        return chat(name, scratch)
    folder = experiment(name, scratch)
    return {f: (folder / f).read_text() for f in KEPT if (folder / f).exists()}


def write_fixtures(scratch: Path) -> None:
    for name in [*EXPERIMENTS, *CHATS]:
        target = HERE / name
        shutil.rmtree(target, ignore_errors=True)
        target.mkdir(parents=True)
        for file, text in outputs(name, scratch / name).items():
            (target / file).write_text(text)
        print(name, sorted(p.name for p in target.iterdir()), file=sys.stderr)


if __name__ == "__main__":
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        write_fixtures(Path(tmp))
