"""`itl chat` and `Session` never lose a lesson and never drift silently: scripts out of step stop,
typos are asked about, memory files that cannot be written are refused, closed sessions refuse.

The scenes are small logical ones (no simulator), so these tests stay fast.
"""

from __future__ import annotations

import itertools
import random
from pathlib import Path

import pytest

from itl.belief import Belief
from itl.chat import Session, SessionClosed
from itl.chat.typos import one_edit_apart
from itl.cli import main
from itl.errors import ItlError
from itl.inputs import MAX_EXPRESSION_CHARS
from itl.language.messages import ExplorationQuestion, PointAnswer
from tests.chat_scene import SCENE, write_scene


@pytest.fixture
def scene(tmp_path: Path) -> Path:
    return write_scene(tmp_path)


def chat(scene: Path, tmp_path: Path, **kw) -> Session:
    kw.setdefault("questions", "never")
    return Session(scene=scene, out=tmp_path / "pictures", display=False, **kw)


def state(s: Session) -> tuple:
    b = s.belief
    return (b.vocabulary, list(b.delta), b.marginals("grounded"), s.pending, len(s._tasks), s.judged, s.reward)


# ---- 1. scripts out of step ------------------------------------------------------------------------

def test_a_script_line_answering_a_question_the_learner_did_not_ask_stops_the_script(scene, tmp_path, capsys):
    script = tmp_path / "lesson.txt"
    script.write_text("Show me the one red cube.\nHere it is. o2\nShow me the one blue cube.\nCorrect.\n")
    code = main(["chat", "--scene", str(scene), "--script", str(script), "--out", str(tmp_path / "p"),
                 "--question-policy", "never"])
    captured = capsys.readouterr()
    assert code == 1
    assert (f"script {script} line 2 answers a question ('Here it is.') but the learner acted: "
            "'I think you are asking for this. (points to") in captured.out
    assert "the script stops here" in captured.out and "you> Show me the one blue cube." not in captured.out
    assert f"{script} stopped at line 2" in captured.err


def test_with_questions_eig_a_script_of_fixed_replies_stops_where_the_learner_asks(scene, tmp_path, capsys):
    s = chat(scene, tmp_path, questions="eig")
    asked = s.say("Show me the one red cube.").said
    s.close()
    assert isinstance(asked, ExplorationQuestion)  # so the script's feedback below answers the wrong move
    script = tmp_path / "lesson.txt"
    script.write_text("Show me the one red cube.\nNo. Here it is. o2\nShow me the one blue cube.\nNo. Here it is. o5\n")
    code = main(["chat", "--scene", str(scene), "--script", str(script), "--out", str(tmp_path / "p")])
    out = capsys.readouterr().out
    assert code == 1
    assert (f"script {script} line 2 corrects an answer ('No. Here it is.') but the learner asked a question: "
            "'Before that, show me the one red cube.'") in out
    assert "--question-policy never" in out and "is dropped" not in out and "you> Show me the one blue cube." not in out
    # the same script written for --question-policy never plays through
    code = main(["chat", "--scene", str(scene), "--script", str(script), "--out", str(tmp_path / "p"),
                 "--question-policy", "never"])
    out = capsys.readouterr().out
    assert code == 0 and out.count("belief updated") + out.count("task over") >= 1 and "stops" not in out


def test_a_new_task_while_the_learner_waits_stops_a_script_instead_of_dropping(scene, tmp_path, capsys):
    script = tmp_path / "lesson.txt"
    script.write_text("Show me the one red cube.\nShow me the one blue cube.\n")
    code = main(["chat", "--scene", str(scene), "--script", str(script), "--out", str(tmp_path / "p"),
                 "--question-policy", "never"])
    out = capsys.readouterr().out
    assert code == 1 and "is dropped" not in out
    assert f"script {script} line 2 gives a new task but the learner acted: 'I think you are asking for this." in out


def test_the_end_of_a_script_says_what_is_left_unanswered(scene, tmp_path, capsys):
    script = tmp_path / "lesson.txt"
    script.write_text("Show me the one red cube.\n")
    assert main(["chat", "--scene", str(scene), "--script", str(script), "--out", str(tmp_path / "p"),
                 "--question-policy", "never"]) == 0
    assert "(the script ends while the chat waits for a reply to 'I think you are asking for this." in \
        capsys.readouterr().out


# ---- 2. typos ------------------------------------------------------------------------------------------

def osa_distance(a: str, b: str) -> int:
    """Optimal string alignment distance by dynamic programming (the reference for one_edit_apart)."""
    d = [[0] * (len(b) + 1) for _ in range(len(a) + 1)]
    for i in range(len(a) + 1):
        d[i][0] = i
    for j in range(len(b) + 1):
        d[0][j] = j
    for i, j in itertools.product(range(1, len(a) + 1), range(1, len(b) + 1)):
        cost = 0 if a[i - 1] == b[j - 1] else 1
        d[i][j] = min(d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost)
        if i > 1 and j > 1 and a[i - 1] == b[j - 2] and a[i - 2] == b[j - 1]:
            d[i][j] = min(d[i][j], d[i - 2][j - 2] + 1)
    return d[len(a)][len(b)]


def test_one_edit_apart_is_osa_distance_one():
    rng = random.Random(7)
    words = ["".join(rng.choice("abc") for _ in range(rng.randint(0, 4))) for _ in range(300)]
    for a, b in itertools.product(words[:60], words):
        assert one_edit_apart(a, b) == (osa_distance(a, b) == 1), (a, b)
    assert one_edit_apart("yelow", "yellow") and one_edit_apart("bleu", "blue") and one_edit_apart("cubs", "cube")
    assert not one_edit_apart("yellow", "yellow") and not one_edit_apart("ca", "abc")


def test_a_typo_is_asked_about_and_yes_uses_the_known_word(scene, tmp_path):
    s = chat(scene, tmp_path)
    before = state(s)
    r = s.say("Show me the one yelow cube.")
    assert r.accepted and r.said is None and r.text == "did you mean 'yellow'? (yes / no: 'yelow' is a new word)"
    assert state(s) == before  # nothing is used until the question is answered
    refused = s.say("Show me the one red cube.")
    assert not refused.accepted and "yes or no" in refused.text and state(s) == before
    assert s.say(":belief").accepted and s.typo is not None  # commands still work meanwhile
    r = s.say("yes")
    assert isinstance(r.said, PointAnswer) and s._tasks[-1].text == "Show me the one yellow cube."
    s.say("No. Here it is. o2")
    assert "yellow" in s.belief.vocabulary and "yelow" not in s.belief.vocabulary
    s.close()


def test_no_keeps_the_new_word_and_is_not_asked_again(scene, tmp_path):
    s = chat(scene, tmp_path)
    assert s.say("Show me the one bleu cube.").text.startswith("did you mean 'blue'?")
    r = s.say("No.")
    assert isinstance(r.said, PointAnswer) and s._tasks[-1].text == "Show me the one bleu cube."
    s.say("Correct.")
    assert "bleu" in s.belief.vocabulary
    assert isinstance(s.say("Show me the one bleu cube.").said, PointAnswer)  # a learned word: no question
    s.close()


def test_words_already_learned_and_plurals_are_known(scene, tmp_path):
    s = chat(scene, tmp_path)
    s.say("Show me the one fuzzy cube.")  # not one edit from any known word: a new word at once
    s.say("No. Here it is. o2")
    assert "fuzzy" in s.belief.vocabulary
    assert s.say("Show me the two fuzy cubes.").text.startswith("did you mean 'fuzzy'?")
    s.say("no")
    s.say("Correct.")
    assert s.say("Show me the two rd cubes.").text.startswith("did you mean 'red'?")
    s.close()


def test_a_script_answers_the_typo_question_on_the_next_line(scene, tmp_path, capsys):
    script = tmp_path / "lesson.txt"
    script.write_text("Show me the one yelow cube.\nyes\nNo. Here it is. o2\n")
    memory = tmp_path / "memory.json"
    assert main(["chat", "--scene", str(scene), "--script", str(script), "--out", str(tmp_path / "p"),
                 "--question-policy", "never", "--memory", str(memory)]) == 0
    assert "did you mean 'yellow'?" in capsys.readouterr().out
    assert "yellow" in Belief.load(memory).vocabulary and "yelow" not in Belief.load(memory).vocabulary
    script.write_text("Show me the one yelow cube.\nNo. Here it is. o2\n")
    assert main(["chat", "--scene", str(scene), "--script", str(script), "--out", str(tmp_path / "p"),
                 "--question-policy", "never"]) == 1
    assert f"script {script} line 2 does not answer the chat's question" in capsys.readouterr().out


# ---- 3. the Session object -------------------------------------------------------------------------

def test_session_repr_html_and_closed(scene, tmp_path):
    s = chat(scene, tmp_path)
    text = repr(s)
    assert "itl.chat.session.Session object" not in text and "5 objects (o1, o2, o3, o4, o5)" in text
    assert "words: none" in text and "waiting for: a task" in text
    s.say("Show me the one red cube.")
    s.say("No. Here it is. o2")
    text = repr(s)
    assert "words: red, cube" in text and "|Δ|: 2" in text and "1 given, 0 of 1 judged correct" in text
    page = s._repr_html_()
    assert "<table>" in page and "red, cube" in page and "data:image/png;base64," in page
    s.close()
    with pytest.raises(SessionClosed, match="this session is closed"):
        s.say("Show me the one red cube.")
    assert "closed" in repr(s)


def test_in_a_notebook_the_scene_comes_first_and_picture_paths_are_not_repeated(scene, tmp_path, monkeypatch,
                                                                                 capsys):
    shown: list[Path] = []
    monkeypatch.setattr(Session, "_show", lambda self, path: shown.append(path) or True)
    s = Session(scene=scene, out=tmp_path / "p", display=True, questions="never")
    out = capsys.readouterr().out
    assert out.startswith(f"scene: {scene}, 5 objects") and "picture:" not in out
    assert shown == [tmp_path / "p" / "scene-1.png"]
    r = s.say("Show me the one red cube.")
    assert shown[-1] == r.picture and "picture:" not in r.text and r.text.startswith("learner: ")
    s.close()


# ---- 4. memory files, :save, :scene, long lines -----------------------------------------------------

@pytest.mark.parametrize("memory, why", [
    ("/proc/itl_mem.json", "cannot write the memory file /proc/itl_mem.json: no file can be created in /proc"),
    ("/dev/full", "cannot write the memory file /dev/full: it is not a regular file"),
])
def test_an_unwritable_memory_file_is_refused_before_the_session_starts(scene, tmp_path, capsys, memory, why):
    with pytest.raises(ItlError, match=why):
        chat(scene, tmp_path, memory=memory)
    assert not (tmp_path / "pictures").exists()  # refused before the scene was drawn
    assert main(["chat", "--scene", str(scene), "--memory", memory, "--script", str(scene),
                 "--out", str(tmp_path / "p")]) != 0
    err = capsys.readouterr().err
    assert why in err and "larger than the input limit" not in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("target, why", [("/proc/x.json", "No such file or directory"),
                                         ("/dev/full", "it is not a regular file")])
def test_save_to_an_unwritable_path_is_one_line_and_the_session_goes_on(scene, tmp_path, target, why):
    s = chat(scene, tmp_path)
    s.say("Show me the one red cube.")
    before = state(s)
    r = s.say(f":save {target}")
    assert not r.accepted and len(r.lines) == 1 and "internal error" not in r.text
    assert r.text.startswith(f"cannot save the memory to {target}: {why}") and ":save FILE" in r.text
    assert state(s) == before
    assert s.say("No. Here it is. o2").accepted and s.judged == 1
    s.close()


def test_a_failed_save_at_quit_keeps_the_session_open(scene, tmp_path):
    memory, other = tmp_path / "memory.json", tmp_path / "other.json"
    s = chat(scene, tmp_path, memory=memory)
    s.say("Show me the one red cube.")
    s.say("No. Here it is. o2")
    memory.mkdir()  # the memory file can no longer be written
    r = s.say(":quit")
    assert not r.quit and not r.accepted and f"cannot save the memory to {memory}: it is a folder" in r.text
    assert "the session stays open" in r.text and not s.closed
    r = s.say(f":save {other}")
    assert r.accepted and f"the memory file is now {other}" in r.text
    assert s.say(":quit").quit
    assert s.close() == [] and Belief.load(other).vocabulary == ("red", "cube")


def test_a_failed_save_at_the_end_goes_to_the_pictures_folder(scene, tmp_path):
    memory = tmp_path / "memory.json"
    s = chat(scene, tmp_path, memory=memory)
    s.say("Show me the one red cube.")
    s.say("No. Here it is. o2")
    memory.mkdir()
    lines = s.close()
    fallback = tmp_path / "pictures" / "memory.json"
    assert s.save_failed and lines == [f"cannot save the memory to {memory}: it is a folder",
                                       f"saved it to {fallback} instead"]
    assert Belief.load(fallback).vocabulary == ("red", "cube")


def test_scene_command_in_a_logical_scene_chat_is_refused_and_the_chat_goes_on(scene, tmp_path):
    s = chat(scene, tmp_path)
    s.say("Show me the one red cube.")
    s.say("No. Here it is. o2")
    before = state(s)
    r = s.say(":scene 3")
    assert not r.accepted and "started from a logical scene file" in r.text and "internal error" not in r.text
    assert state(s) == before and s.world.objects == tuple(SCENE["objects"])
    r = s.say("Show me the one red cube.")
    assert r.accepted and r.said.pointing == ("o2",)  # forced by Δ, as before the refusal
    s.close()


def test_a_line_above_the_input_limit_is_one_short_line_and_the_session_goes_on(scene, tmp_path, capsys):
    s = chat(scene, tmp_path)
    before = state(s)
    huge = "Show me the one " + "red " * 100_000 + "cube."
    assert len(huge) > 4 * MAX_EXPRESSION_CHARS
    r = s.say(huge)
    assert not r.accepted and len(r.text) < 200 and f"{MAX_EXPRESSION_CHARS:,}" in r.text and state(s) == before
    assert isinstance(s.say("Show me the one red cube.").said, PointAnswer)
    s.close()
    script = tmp_path / "long.txt"
    script.write_text(huge + "\nShow me the one red cube.\n")
    assert main(["chat", "--scene", str(scene), "--script", str(script), "--out", str(tmp_path / "p"),
                 "--question-policy", "never"]) == 1
    out = capsys.readouterr().out
    assert max(len(line) for line in out.splitlines()) < 300  # the echo and the refusal, each one short line
    assert "! " in out and "learner: I think you are asking for this." in out
