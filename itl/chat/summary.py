"""How a chat session shows itself: ``repr(session)`` and the notebook's HTML view, both from the same
rows (the scene, the words, |Δ|, the tasks, the reward, the memory file, what the session waits for)."""

from __future__ import annotations

import base64
import html

from itl.chat.role import ChatSession


def summary(session: ChatSession) -> list[tuple[str, str]]:
    """(what, value) rows: the scene, the vocabulary, Δ, the tasks, the memory, what is awaited."""
    b = session.agent.belief
    stage, world = session.stage, session.world
    scene = "none"
    if world is not None:
        ids = ", ".join(world.objects)
        where = f"{stage.domain} seed {stage.scene_seed}" if not stage.logical else "logical scene"
        scene = f"{where}, scene {world.scene_id + 1}: {len(world.objects)} objects ({ids})"
    waiting = "a task"
    if session.typo is not None:
        waiting = f"yes or no: did you mean '{session.typo.suggestion}'?"
    elif session.pending is not None:
        waiting = f"a reply to '{session.say_text(session.pending)}'"
    memory = session.memory_path
    return [("scene", scene),
            ("words", ", ".join(b.vocabulary) if b is not None and b.vocabulary else "none"),
            ("|Δ|", str(len(b.delta)) if b is not None else "0"),
            ("tasks", f"{len(session._tasks)} given, {session.correct} of {session.judged} judged correct"),
            ("reward", f"{session.reward:+.1f}"),
            ("memory", str(memory) if memory is not None else "none"),
            ("waiting for", "nothing (closed)" if session.closed else waiting)]


def summary_text(session: ChatSession) -> str:
    """One line: ``<Session scene: … · words: … · …>``."""
    return "<Session " + " · ".join(f"{k}: {v}" for k, v in summary(session)) + ">"


def summary_html(session: ChatSession) -> str:
    """The rows as a table, and the last picture inline unless the notebook shows it already (a session
    in a notebook shows its scene when it starts and each reply's picture: ``s`` then shows the rows only)."""
    rows = "".join(f"<tr><th style='text-align:left'>{html.escape(k)}</th><td style='text-align:left'>"
                   f"{html.escape(v)}</td></tr>" for k, v in summary(session))
    picture = ""
    last = session.last_picture
    if last is not None and last.exists() and last != session.stage.shown:
        data = base64.b64encode(last.read_bytes()).decode("ascii")
        picture = f"<img src='data:image/png;base64,{data}' style='max-width:480px'/>"
    return f"<div><b>itl.chat.Session</b><table>{rows}</table>{picture}</div>"
