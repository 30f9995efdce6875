"""The memory file of a chat: refused at the start if it cannot be written, loaded into the first
scene, saved by ``:save`` / ``:quit`` and on close, to the pictures' folder when its own place fails.

The memory is what the learner keeps across scenes (its vocabulary and support entries); a file
saved in the very scene on the table also brings back that scene's Δ.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from itl.belief.persistence import read_belief
from itl.belief.state import Belief
from itl.files import NotRegularFile, check_writable
from itl.interaction.agent import Agent
from itl.interaction.env import Percept
from itl.interaction.world import World


def fallback_path(folder: Path) -> Path:
    """Where else the memory can go: the pictures' folder, which the chat already writes to."""
    return folder / "memory.json"


def write_memory(belief: Belief, path: Path) -> str | None:
    """Save the memory to ``path``; None, or one line saying why it could not (the OS's reason)."""
    try:
        belief.save(path)
    except NotRegularFile as exc:
        return f"cannot save the memory to {path}: {str(exc).split(': ', 1)[-1]}"
    except OSError as exc:
        return f"cannot save the memory to {path}: {exc.strerror or exc}"
    return None


class Memory:
    """The memory file a session continues from and saves to (``path`` None: none), and how saving went."""

    def __init__(self, path: str | Path | None):
        self.path = Path(path) if path is not None else None
        if self.path is not None:
            check_writable(self.path, "memory file")  # refused now, not after the lesson when it is saved
        self.failed = False  # the last save to path failed
        self.quit_saved = False  # :quit saved the memory already
        self.save_failed = False  # close() could not write the memory file

    def start_belief(self, agent: Agent, world: World) -> list[str]:
        """Start the learner's belief in the first scene, from the file if it exists; what was loaded."""
        path = self.path
        if path is None or not path.exists():
            agent.start_scene(Percept.of(world))
            return [f"memory: {path} (new file, written when you leave)"] if path is not None else []
        saved = read_belief(path)
        relations = sorted(world.relation_atoms())
        same = (saved.scene is not None and tuple(saved.memory.scene_objects) == world.objects
                and np.array_equal(saved.memory.scene_x, world.embeddings)
                and sorted(saved.scene.relations) == relations)
        if same:
            agent.belief = Belief.load(path)  # the saved scene exactly, its Δ included
            how = f"this scene continues (|Δ| = {len(agent.belief.delta)})"
        else:
            agent.belief = Belief.load(path, world.objects, world.embeddings, relations=relations)
            how = "continued in a new scene (Δ is empty)"
        b = agent.belief
        return [f"memory: {path} — {len(b.vocabulary)} words ({', '.join(b.vocabulary) or 'none'}), "
                f"{len(b.memory)} support entries; {how}"]

    def close(self, belief: Belief | None, folder: Path) -> list[str]:
        """Save the memory on leaving (unless :quit just did); if its file cannot be written, to
        ``folder`` instead (:attr:`save_failed` says so), so that the lesson is not lost."""
        if self.path is None or belief is None or self.quit_saved:
            return []
        problem = write_memory(belief, self.path)
        if problem is None:
            return [f"saved the memory to {self.path}"]
        self.save_failed = True
        fallback = fallback_path(folder)
        second = write_memory(belief, fallback) if fallback != self.path else problem
        return [problem, f"saved it to {fallback} instead" if second is None else second]
