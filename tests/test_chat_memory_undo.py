"""The chat's memory keeps a rearranged scene, ``:program`` is short unless asked for all, ``:undo`` takes back
the teacher's last line and its consequences, and a session in a notebook shows its picture once."""

from __future__ import annotations

from pathlib import Path

import pytest

from itl.chat import Session
from itl.chat.program_view import WIDTH

LESSON = Path(__file__).resolve().parents[1] / "docs" / "chat" / "lesson.txt"


def lesson_session(tmp_path: Path, **kw) -> Session:
    kw.setdefault("display", False)
    return Session(seed=3, objects=6, out=tmp_path / "pictures", **kw)


def teach_the_lesson(s: Session) -> None:
    """docs/teaching.md's lesson (docs/chat/lesson.txt): a show-me task, then a move task."""
    for line in LESSON.read_text().splitlines():
        reply = s.say(line)
        assert reply.accepted, (line, reply.text)


def test_memory_continues_the_moved_scene_exactly(tmp_path):
    memory = tmp_path / "memory.json"
    s = lesson_session(tmp_path, memory=memory)
    start = s.world.relation_atoms()
    teach_the_lesson(s)
    moved, delta, weights = s.world.relation_atoms(), s.belief.delta, s.belief.grounded_weights
    assert moved != start and "right(o3,o5)" in moved  # the move task put o3 to the right of o5
    s.close()
    again = lesson_session(tmp_path, memory=memory)
    assert "this scene continues (|Δ| = 5)" in again.opening.text
    assert again.world.relation_atoms() == moved  # o3 stays where the learner left it
    assert again.belief.delta == delta and again.belief.grounded_weights == weights
    again.close()
    fresh = lesson_session(tmp_path)  # the same seed without the memory: the scene as drawn
    assert fresh.world.relation_atoms() == start
    fresh.close()


@pytest.fixture(scope="module")
def taught(tmp_path_factory):
    s = lesson_session(tmp_path_factory.mktemp("taught"))
    teach_the_lesson(s)
    yield s
    s.close()


def test_program_is_short_by_default_and_whole_with_all(taught):
    short, whole = taught.say(":program").lines, taught.say(":program all").lines
    program = taught.belief.program().splitlines()
    relations = [ln for ln in program if ln.startswith(("above(", "behind(", "left(", "right(", "front(", "below("))]
    assert len(relations) > 50 and len(program) > 200
    assert not any(ln in short for ln in relations) and len(short) < 40
    assert not any(ln.startswith("count_ge(") for ln in short)  # no kb counting code
    assert any(ln.startswith(f"% observed relations: {len(relations)} facts (above, behind, below, front, left,")
               for ln in short)
    assert sum(ln.startswith("% Δ") for ln in short) == 1 + len(taught.belief.delta)  # exact: a count of lines
    assert [ln for ln in whole if not ln.startswith("%")] == [ln for ln in program if not ln.startswith("%")]
    assert max(map(len, short)) <= WIDTH and max(len(ln) for ln in whole if ln.startswith("%")) <= WIDTH
    assert not taught.say(":program some").accepted


def state(s: Session) -> tuple:
    b = s.belief
    return (b.vocabulary, b.delta, b.grounded_weights, b.marginals(), len(b.memory), s.pending, s.judged, s.reward,
            s.world.relation_atoms(), len(s._tasks))


def test_undo_takes_back_a_false_task_and_what_followed(tmp_path):
    """"Show me the one yellow cube." where there is none: stored, yellow becomes a word and MAP-true for some
    object; :undo (twice: the task, then the reply to it) gives the lesson as it was, to the bit."""
    s = lesson_session(tmp_path, questions="never")
    s.say("Show me the one cyan cube.")
    s.say("Correct.") if s.pending.pointing == ("o3",) else s.say("No. Here it is. o3")
    before = state(s)
    s.say("Show me the one yellow cube.")
    after_task = state(s)
    assert "yellow" in s.belief.vocabulary and len(s.belief.delta) > len(before[1])
    s.say("Correct.")
    took = s.say(":undo")
    assert took.accepted and "took back 'Correct.'" in took.text
    assert state(s) == after_task  # exact: the same lines replayed give the same bits
    took = s.say(":undo")
    assert "took back 'Show me the one yellow cube.'" in took.text
    assert state(s) == before and "yellow" not in s.belief.vocabulary
    s.close()


def test_undo_with_nothing_said_is_refused(tmp_path):
    s = lesson_session(tmp_path)
    reply = s.say(":undo")
    assert not reply.accepted and "nothing to take back" in reply.text
    s.close()


def test_a_session_shows_its_picture_once_in_a_notebook(tmp_path, monkeypatch):
    """In a notebook the opening shows the scene; ``s`` as a cell's last line (its HTML view) adds no second copy
    of that picture.  Without inline pictures the view carries the picture itself."""
    import IPython.display

    shown: list = []
    monkeypatch.setattr(IPython.display, "display", lambda *objs, **kw: shown.extend(objs))
    s = lesson_session(tmp_path, display=True)
    images = [o for o in shown if isinstance(o, IPython.display.Image)]
    assert len(images) == 1 and "<img" not in s._repr_html_() and "scene" in s._repr_html_()
    s.close()
    quiet = lesson_session(tmp_path / "quiet", display=False)
    assert quiet._repr_html_().count("<img") == 1
    quiet.close()
