"""``:undo``: the person takes back their last line and everything it caused.

A line's consequences reach far: what the learner stored in Δ and its support memory, the words it
learned, what it said and did next, the objects it moved.  Rather than undo each, the session replays
the lesson without that line from where it started (the first scene drawn again from its seed, the
memory file as it was then): the learner's decisions are deterministic, so the replay reaches exactly
the state before the line, bit for bit.  A line held by "did you mean …?" changed nothing yet and is
simply dropped.
"""

from __future__ import annotations

from itl.chat.reading import ChatInputError
from itl.chat.reply import Reply
from itl.chat.role import ChatSession
from itl.chat.summary import summary

SILENCE = "(silence)"


def take_back(session: ChatSession) -> Reply:
    """Replay the session's lines but the last (a task, a reply, silence, ``:scene``); the scene's picture after."""
    if session.typo is not None:
        typo, session.typo = session.typo, None
        return Reply([f"took back {typo.line!r} (the question about {typo.word!r} is dropped)"])
    if not session._said:
        raise ChatInputError("nothing to take back: you have said nothing in this session yet")
    *kept, last = session._said
    stage = session.stage
    display, stage.display = stage.display, False  # the replay shows nothing
    start = None
    try:
        if session._memory_at_start is not None:
            start = stage.out / ".memory-at-start.json"
            start.write_bytes(session._memory_at_start)
        session._said = []
        session._begin(start)
        for line in kept:
            again = session.say(line)
            if not again.accepted:  # cannot happen: the same lines, the same decisions
                raise ChatInputError(f"could not replay {line!r}: {again.text}")
    finally:
        stage.display = display
        if start is not None:
            start.unlink(missing_ok=True)
    rows = dict(summary(session))
    return stage.scene_picture([f"took back {last or SILENCE!r} and what followed from it; |Δ| = {rows['|Δ|']}, "
                                f"waiting for {rows['waiting for']}"])
