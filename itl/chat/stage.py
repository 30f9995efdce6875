"""The scenes on a chat's table and their pictures: the first scene (drawn from a seed or read from a
scene file), entering a new one, the pictures written for each, and showing them in a notebook.

A chat that starts from a logical scene file stays in it (its objects are label codes, not the
simulator's features); one of simulated scenes draws seed+1, seed+2, … on ``:scene``.
"""

from __future__ import annotations

import sys
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from itl.chat.pictures import scene_picture, write_png
from itl.chat.reply import Reply
from itl.chat.scenes import SimScenes, check_same_scene, logical_world, read_scene_file
from itl.errors import ItlError
from itl.interaction.world import World
from itl.logic.model import model_from_scene

DOMAINS = ("blocks", "fruit")
VIEWS = ("top", "bird")


def check_options(domain: str, view: str, seed: int, objects: int | None) -> None:
    """Refuse a scene option the chat cannot draw, before anything is started."""
    if domain not in DOMAINS:
        raise ItlError(f"unknown domain {domain!r}; expected one of {', '.join(DOMAINS)}")
    if view not in VIEWS:
        raise ItlError(f"unknown view {view!r}; expected one of {', '.join(VIEWS)}")
    if seed < 0:
        raise ItlError(f"the seed must be a non-negative integer, got {seed}")
    from itl_sims.blocks import LARGEST_SCENE, MAX_OBJECTS, MIN_OBJECTS

    hi = LARGEST_SCENE if domain == "blocks" else MAX_OBJECTS  # fruit scenes hold up to 10 apples
    if objects is not None and not MIN_OBJECTS <= objects <= hi:
        raise ItlError(f"--objects: a {domain} scene holds {MIN_OBJECTS} to {hi} objects, got {objects}")


def can_display() -> bool:
    try:
        import IPython.display  # noqa: F401
    except Exception:  # not installed, or unusable here (its import reads stdin's encoding: fails with no stdin)
        return False
    return True


def in_notebook() -> bool:
    """True inside a Jupyter kernel.  A kernel has always imported IPython, so IPython is never imported
    here just to ask (that import fails in a process started without standard input)."""
    ipython = sys.modules.get("IPython")
    if ipython is None:
        return False
    shell = ipython.get_ipython()
    return shell is not None and hasattr(shell, "kernel")


class Stage:
    """The chat's scenes (``worlds``, shared with the conversation's task stream), the one on the table
    (``world``), the simulator that draws them, and the folder ``out`` of their pictures."""

    def __init__(self, domain: str, objects: int | None, seed: int, view: str, out: str | Path | None,
                 display: bool | None):
        self.domain, self.view, self.seed = domain, view, seed
        self.out = Path(out) if out is not None else Path(tempfile.mkdtemp(prefix="itl-chat-"))
        self.sim = SimScenes(domain, objects)
        self.display = in_notebook() if display is None else display
        self.worlds: dict[int, World] = {}
        self.world: World | None = None
        self.last_picture: Path | None = None
        self.shown: Path | None = None  # the last picture shown inline (the session's HTML view does not repeat it)
        self.logical = False  # started from a logical-form scene: no simulated scenes follow
        self.scene_seed = self.next_seed = seed  # set by first_scene

    def first_scene(self, scene: str | Path | None) -> tuple[World, list[str]]:
        """Draw (``scene`` None) or read the first scene and put it on the table; the lines saying which."""
        lines = []
        if scene is None:
            world = self.sim.world(0, self.seed)
            lines.append(f"scene: {self.domain}, seed {self.seed}, {len(world.objects)} objects {', '.join(world.objects)}")
        else:
            kind, data = read_scene_file(scene)
            if kind == "sim":
                if data["domain"] != self.domain:
                    self.domain = data["domain"]
                    self.sim = SimScenes(self.domain)
                movable = [r for r in data["objects"] if isinstance(r, dict) and r.get("kind", "block") != "basket"]
                world = self.sim.world(0, data["seed"], len(movable))
                check_same_scene(scene, world, data["objects"])
                self.seed = data["seed"]
            else:
                world = logical_world(0, model_from_scene(data), self.seed)
                self.logical = True
            lines.append(f"scene: {scene}, {len(world.objects)} objects {', '.join(world.objects)}")
        self.next_seed = self.seed + 1
        self.scene_seed = self.seed  # the seed of the scene on the table (for how the session shows itself)
        self.enter(world)
        return world, lines

    def enter(self, world: World) -> None:
        """Put ``world`` on the table."""
        self.worlds[world.scene_id] = world
        self.world = world

    def scene_picture(self, before: Sequence[str] = ()) -> Reply:
        """The picture of the scene on the table (and its bird's-eye view with view bird), after ``before``."""
        world = self.world
        assert world is not None
        path = self.picture(f"scene-{world.scene_id + 1}.png", (), "")
        lines = [*before, f"picture: {path}"]
        if self.view == "bird" and world.image is not None:
            bird = write_png(self.sim.render("bird"), self.out / f"scene-{world.scene_id + 1}-bird.png")
            lines.append(f"bird's-eye view: {bird}")
        return Reply(lines, picture=path)

    def picture(self, name: str, pointed: Sequence[str], caption: str) -> Path:
        """Write the scene with ``pointed`` framed and ``caption`` under it as ``out/name``."""
        assert self.world is not None
        path = write_png(scene_picture(self.world, pointed, caption), self.out / name)
        self.last_picture = path
        return path

    def show(self, path: Path) -> bool:
        """Show the picture inline (in a notebook); whether it was shown."""
        try:
            from IPython.display import Image, display
        except ImportError:
            return False
        display(Image(filename=str(path)))
        self.shown = path
        return True

    def table(self) -> dict[str, Any] | None:
        """Where the objects stand in a simulated scene the learner rearranged, for the memory file (None: as drawn)."""
        return None if self.logical or self.world is None else self.sim.table(self.world)

    def close(self) -> None:
        """Release the simulator."""
        self.sim.close()


def present_opening(opening: Reply, show: Callable[[Path], bool]) -> None:
    """In a notebook the session's first output is its scene: the description, then the picture."""
    picture, lines = opening.picture, opening.lines
    inline = picture is not None and can_display()
    if inline:
        lines = [ln for ln in lines if ln.strip() != f"picture: {picture}"]
    print("\n".join(lines))
    if inline:
        show(picture)  # type: ignore[arg-type]
