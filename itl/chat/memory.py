"""The memory file of a chat: refused at the start if it cannot be written, loaded into the first
scene, saved by ``:save`` / ``:quit`` and on close, to the pictures' folder when its own place fails.

The memory is what the learner keeps across scenes (its vocabulary and support entries); a file
saved in the very scene on the table also brings back that scene's Δ.  A simulated scene the learner
rearranged (a move task) is saved with where its objects stand (the ``chat_table`` entry, which
:meth:`itl.belief.Belief.load` ignores), so that the next chat with the same seed draws the scene and puts
its objects back where they were left: the scene continues exactly, moved objects included.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from itl.belief.persistence import MemoryFileError, SavedBelief, belief_document, read_belief, read_document
from itl.belief.state import Belief
from itl.files import NotRegularFile, atomic_write_text, check_writable
from itl.interaction.agent import Agent
from itl.interaction.env import Percept
from itl.interaction.world import World


def fallback_path(folder: Path) -> Path:
    """Where else the memory can go: the pictures' folder, which the chat already writes to."""
    return folder / "memory.json"


TABLE = "chat_table"  # the memory document's entry of where a simulated scene's objects stand
Arrange = Callable[[World, "Mapping[str, Any] | None"], "World | None"]


def write_memory(belief: Belief, path: Path, table: Mapping[str, Any] | None = None) -> str | None:
    """Save the memory to ``path`` (with ``table``, where a rearranged scene's objects stand); None, or one
    line saying why it could not (the OS's reason)."""
    doc = belief_document(belief)
    if table is not None:
        doc[TABLE] = table
    try:
        atomic_write_text(path, json.dumps(doc, indent=1, allow_nan=False) + "\n")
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

    def text(self) -> bytes | None:
        """The memory file's bytes now (None: no file yet)."""
        return self.path.read_bytes() if self.path is not None and self.path.is_file() else None

    def start_belief(self, agent: Agent, world: World, arrange: Arrange | None = None,
                     source: Path | None = None) -> tuple[list[str], World]:
        """Start the learner's belief in the first scene, from the file (``source``, default the memory
        file) if it exists; what was loaded, and the scene: ``world``, or ``world`` with its objects put back
        where the file says the learner left them (``arrange`` does that in the simulator)."""
        path = self.path
        source = path if source is None else source
        if source is None or not source.exists():
            agent.start_scene(Percept.of(world))
            return ([f"memory: {path} (new file, written when you leave)"] if path is not None else []), world
        saved = read_belief(source)
        table = read_table(source)
        if not continues(saved, world) and table is not None and arrange is not None:
            moved = arrange(world, table)
            if moved is not None and continues(saved, moved):
                world = moved
            elif moved is not None:  # another scene after all: back to the one drawn
                world = arrange(moved, None) or world
        if continues(saved, world):
            agent.belief = Belief.load(source)  # the saved scene exactly, its Δ included
            how = f"this scene continues (|Δ| = {len(agent.belief.delta)})"
        else:
            relations = sorted(world.relation_atoms())
            agent.belief = Belief.load(source, world.objects, world.embeddings, relations=relations)
            how = "continued in a new scene (Δ is empty)"
        b = agent.belief
        return [f"memory: {path} — {len(b.vocabulary)} words ({', '.join(b.vocabulary) or 'none'}), "
                f"{len(b.memory)} support entries; {how}"], world

    def close(self, belief: Belief | None, folder: Path, table: Mapping[str, Any] | None = None) -> list[str]:
        """Save the memory on leaving (unless :quit just did); if its file cannot be written, to
        ``folder`` instead (:attr:`save_failed` says so), so that the lesson is not lost."""
        if self.path is None or belief is None or self.quit_saved:
            return []
        problem = write_memory(belief, self.path, table)
        if problem is None:
            return [f"saved the memory to {self.path}"]
        self.save_failed = True
        fallback = fallback_path(folder)
        second = write_memory(belief, fallback, table) if fallback != self.path else problem
        return [problem, f"saved it to {fallback} instead" if second is None else second]


def continues(saved: SavedBelief, world: World) -> bool:
    """Whether the saved scene is ``world``: the same objects, embeddings and observed relations."""
    return (saved.scene is not None and tuple(saved.memory.scene_objects) == world.objects
            and np.array_equal(saved.memory.scene_x, world.embeddings)
            and sorted(saved.scene.relations) == sorted(world.relation_atoms()))


def read_table(path: Path) -> dict[str, Any] | None:
    """The file's ``chat_table`` (where the scene's objects stood), checked; None when it has none."""
    table = read_document(path).get(TABLE)
    if table is None:
        return None
    poses = table.get("poses") if isinstance(table, dict) else None
    if (not isinstance(poses, dict) or not isinstance(table.get("seed"), int) or not isinstance(table.get("domain"), str)
            or not all(isinstance(p, list) and len(p) == 4 and all(isinstance(v, int | float) for v in p)
                       for p in poses.values())):
        raise MemoryFileError(path, f"malformed {TABLE!r}: expected domain, seed and poses (id -> [x, y, z, yaw])")
    return table
