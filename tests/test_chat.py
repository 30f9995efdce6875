"""`itl chat` and `itl.chat.Session`: a person teaches the learner (issue 15).

Learner behaviour is checked against what its belief predicts (the MAP referent, the enumerator's
marginals over Δ), not against copied transcripts.
"""

from __future__ import annotations

import os
import pty
import re
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from itl.belief import Belief
from itl.chat import HumanTeacher, Session
from itl.chat.reading import read_message
from itl.cli import main
from itl.interaction.teacher import SimulatedTeacher
from itl.language.messages import ClarificationQuestion, ExplorationQuestion, PointAnswer, render
from itl.language.parser import parse_refexpr
from itl.logic.enumeration import marginals_by_enumeration

SEED, N = 3, 6  # the fixed scene: o3 is the one cyan cube; o2 and o4 are the two dotted cylinders
ENV = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"), "PYTHONUNBUFFERED": "1"}


@pytest.fixture(scope="module")
def truth() -> dict[str, frozenset[str]]:
    """The simulator's labels of the fixed scene (for writing the teacher's lines, never for asserting
    the learner's answers)."""
    s = Session(seed=SEED, objects=N, display=False)
    model = s.world.model
    s.close()
    return dict(model.unary)


def session(tmp_path: Path, **kw) -> Session:
    """The fixed scene; the learner acts without asking unless ``questions="eig"`` (tests of the act path)."""
    kw.setdefault("questions", "never")
    return Session(seed=SEED, objects=N, out=tmp_path / "pictures", display=False, **kw)


def snapshot(s: Session) -> tuple:
    b = s.belief
    return (b.vocabulary, len(b.delta), b.marginals("grounded"), b.marginals("base"), len(b.memory),
            s.pending, len(s.asked), s.judged, s.reward)


def referent_in_map(b: Belief, text: str) -> frozenset[str]:
    """What the belief predicts the learner points at for "Show me r." (Φ(t) already in Δ)."""
    return b.predict_referent(parse_refexpr(text))


def exact_base_marginals(b: Belief) -> dict[str, float]:
    """CON_w_b(A | b) by brute-force enumeration, one independent group of Δ's conjuncts at a time (the
    priors are independent, so conjuncts that share no atom factorise)."""
    from itl.logic.formula import And
    from itl.logic.simplify import mk_and

    f = b.delta_formula()
    parts = list(f.args) if isinstance(f, And) else [f]
    groups: list[tuple[set[str], list]] = []
    for part in parts:
        keys = {a.key for a in part.atoms()}
        joined = [g for g in groups if g[0] & keys]
        merged = (keys.union(*(g[0] for g in joined)), [part, *(p for g in joined for p in g[1])])
        groups = [g for g in groups if g not in joined] + [merged]
    out = dict(b.base_weights)
    for keys, members in groups:
        atoms = sorted(keys & set(b.atoms()))
        out.update(marginals_by_enumeration(mk_and(*members), atoms, b.base_weights))
    return out


def test_truth_of_the_fixed_scene(truth):
    assert truth["cyan"] & truth["cube"] == {"o3"}
    assert truth["dotted"] & truth["cylinder"] == {"o2", "o4"}


# ---- the conversation ----------------------------------------------------------------------------

def test_learner_points_at_its_map_referent_and_learns_from_corrections(tmp_path):
    s = session(tmp_path)
    assert s.belief.vocabulary == ()
    r = s.say("Show me the one cyan cube.")
    assert r.accepted and isinstance(r.said, PointAnswer)
    assert frozenset(r.said.pointing) == referent_in_map(s.belief, "the one cyan cube")
    assert r.picture is not None and r.picture.exists() and str(r.picture) in r.text
    if set(r.said.pointing) != {"o3"}:
        r = s.say("No. Here it is. o3")
        assert r.accepted and s.reward == -1.0  # exact: rewards are ±1
    else:
        assert s.say("Correct.").accepted and s.reward == 1.0  # exact: rewards are ±1
    b = s.belief
    # ξ_sem of "the one cyan cube" at o3: exact, against the enumerator over Δ
    exact = exact_base_marginals(b)
    assert all(abs(b.marginals("base")[a] - exact[a]) < 1e-9 for a in b.atoms())
    assert b.con("cyan(o3), cube(o3)", "base") == pytest.approx(1.0, abs=1e-12)
    assert all(b.con(f"cyan({o}), cube({o})", "base") == pytest.approx(0.0, abs=1e-12) for o in b.objects if o != "o3")
    # asked again in the same scene, the answer is forced by Δ
    r = s.say("Show me the one cyan cube.")
    assert r.said.pointing == ("o3",)
    correct = s.correct
    assert s.say("Yes.").accepted and s.correct == correct + 1  # "Yes." to an answer reads as "Correct."
    s.close()


def test_this_is_correction_adds_the_coherence_entailment(tmp_path):
    s = session(tmp_path)
    r = s.say("Show me the two dotted cylinders.")
    wrong = next(o for o in r.said.pointing if o not in ("o2", "o4")) if set(r.said.pointing) != {"o2", "o4"} else None
    if wrong is None:
        pytest.skip("the learner guessed right; no correction to make")
    assert s.say(f"No. This is a red cylinder. {wrong}").accepted
    b = s.belief
    assert b.con(f"red({wrong}), cylinder({wrong})", "base") == pytest.approx(1.0, abs=1e-12)
    assert b.con(f"dotted({wrong})", "base") == pytest.approx(0.0, abs=1e-12)  # ¬(dotted ∧ cylinder) ∧ cylinder
    s.close()


class AskFirst:
    """A stand-in question policy (itl.interaction.question_policy's interface): one clarification question,
    then one exploration question, then act."""

    name, last, decisions, asks = "ask-first", None, 0, True

    def choose(self, situation):
        self.decisions += 1
        if self.decisions == 1:
            return ClarificationQuestion(situation.act.ref, pointing=("o3",))
        if self.decisions == 2:
            return ExplorationQuestion(parse_refexpr("a cube"))
        return situation.act


def test_questions_from_a_plugged_policy_are_answered_and_stored(tmp_path, truth):
    s = session(tmp_path, policy=AskFirst())
    r = s.say("Show me the one cyan cube.")
    assert isinstance(r.said, ClarificationQuestion) and r.picture is not None
    assert "Before that, is this the one cyan cube? (points to o3)" in r.text
    r = s.say("Yes.")
    assert isinstance(r.said, ExplorationQuestion)
    assert s.belief.con("cyan(o3), cube(o3)", "base") == pytest.approx(1.0, abs=1e-12)
    cube = sorted(truth["cube"])[0]
    r = s.say(f"Here it is. {cube}")
    assert isinstance(r.said, PointAnswer) and r.said.pointing == ("o3",)  # forced: the one cyan cube is o3
    assert s.belief.con(f"cube({cube})", "base") == pytest.approx(1.0, abs=1e-12)
    assert s.reward == pytest.approx(-(0.1 + 0.2) - (0.1 + 0.1))  # C(q) of both questions (Eq. 5.1)
    s.close()


# ---- input that cannot be used: one line, nothing changes ------------------------------------------

BAD_IDLE = {
    "unknown object": ("Show me the one cyan cube. o9", "unknown object 'o9'"),
    "ungrammatical": ("Show me the of red.", "cannot read"),
    "no pending question": ("Yes.", "has not asked or answered anything"),
    "no pending question, pointing": ("Here it is. o2", "has not asked or answered anything"),
    "put task": ("Put the one red cylinder inside the basket.", "not supported in the chat yet"),
    "silence with nothing to judge": ("(silence)", "not waiting for silence"),
    "unknown command": (":frobnicate", "unknown command"),
    "why unknown word": (":why o3 blorp", "does not know the word"),
    "why no object": (":why red", "say which atom"),
    "learner's line": ("I think you are asking for this. o1", "learner's line"),
}
BAD_PENDING = {
    "unknown object": ("No. Here it is. o9", "unknown object 'o9'"),
    "pointing at nothing": ("No. Here it is.", "needs pointing"),
    "pointing at nothing, this is": ("No. This is a red cube.", "needs pointing"),
    "wrong count": ("No. Here it is. o1 o3", "cannot be 'the one cyan cube'"),
    "feedback that points": ("Correct. o3", "does not point"),
    "plain no": ("No.", "say which objects"),
    "clarification answer to an answer": ("Here it is", "needs pointing"),
    "ungrammatical": ("No. This is a the cube. o1", "cannot read"),
}


@pytest.fixture(scope="module")
def pending(tmp_path_factory):
    s = Session(seed=SEED, objects=N, out=tmp_path_factory.mktemp("p"), display=False, questions="never")
    s.say("Show me the one cyan cube.")
    yield s
    s.close()


@pytest.mark.parametrize("case", sorted(BAD_IDLE))
def test_malformed_input_when_idle(tmp_path, case):
    s = session(tmp_path)
    before = snapshot(s)
    line, why = BAD_IDLE[case]
    r = s.say(line)
    assert not r.accepted and why in r.text and "\n" not in r.text
    assert snapshot(s) == before


@pytest.mark.parametrize("case", sorted(BAD_PENDING))
def test_malformed_reply_to_an_answer(pending, case):
    before = snapshot(pending)
    line, why = BAD_PENDING[case]
    r = pending.say(line)
    assert not r.accepted and why in r.text and "\n" not in r.text
    assert snapshot(pending) == before


def test_contradiction_is_refused_and_nothing_changes(tmp_path):
    s = session(tmp_path)
    r = s.say("Show me the one cyan cube.")
    s.say("Correct." if r.said.pointing == ("o3",) else "No. Here it is. o3")
    s.say("Show me the one cyan cube.")
    before = snapshot(s)
    r = s.say("No. Here it is. o5")  # o3 is the one cyan cube: o5 cannot be
    assert not r.accepted and "contradicts" in r.text and "\n" not in r.text
    assert snapshot(s) == before
    assert s.say("Correct.").accepted  # the conversation goes on
    s.close()


# ---- scenes, memory ---------------------------------------------------------------------------------

def test_new_scene_resets_delta_and_keeps_the_memory(tmp_path):
    s = session(tmp_path)
    s.say("Show me the one cyan cube.")
    s.say("Correct.") if s.pending.pointing == ("o3",) else s.say("No. Here it is. o3")
    entries, vocab = len(s.belief.memory), s.belief.vocabulary
    r = s.say(":scene")
    assert r.accepted and "seed 4" in r.text and r.picture.exists()
    assert s.belief.delta == () and s.belief.vocabulary == vocab
    assert len(s.belief.memory) == entries + len(s.objects)
    assert not s.say(":scene x").accepted
    s.close()


def test_memory_reloads_the_same_scene_exactly_and_continues_in_a_new_one(tmp_path):
    memory = tmp_path / "memory.json"
    s = session(tmp_path, memory=memory)
    s.say("Show me the two dotted cylinders.")
    s.say("No. Here it is. o2 o4") if set(s.pending.pointing) != {"o2", "o4"} else s.say("Correct.")
    weights, delta = s.belief.grounded_weights, s.belief.delta
    assert s.close() == [f"saved the memory to {memory}"]
    again = session(tmp_path, memory=memory)
    assert again.belief.grounded_weights == weights and again.belief.delta == delta
    assert "this scene continues" in again.opening.text
    again.close()
    elsewhere = Session(seed=SEED + 1, memory=memory, out=tmp_path, display=False)
    assert elsewhere.belief.vocabulary == ("dotted", "cylinder") and elsewhere.belief.delta == ()
    assert "new scene" in elsewhere.opening.text
    elsewhere.close()


def test_scene_files(tmp_path, capsys):
    assert main(["scene", "--seed", str(SEED), "--objects", str(N), "--out", str(tmp_path / "sc")]) == 0
    s = Session(scene=tmp_path / "sc" / "scene.json", out=tmp_path, display=False)
    assert s.objects == tuple(f"o{i}" for i in range(1, N + 1)) and s.world.image is not None
    s.close()
    edited = (tmp_path / "sc" / "scene.json").read_text().replace('"cyan"', '"green"')
    (tmp_path / "edited.json").write_text(edited)
    assert main(["chat", "--scene", str(tmp_path / "edited.json"), "--script", os.devnull, "--out", str(tmp_path)]) == 1
    assert "do not match the scene" in capsys.readouterr().err
    logical = tmp_path / "logical.json"
    logical.write_text('{"objects": ["a1", "a2", "a3"], "labels": {"a1": ["red"], "a2": ["blue"], "a3": ["red"]}}')
    s = Session(scene=logical, out=tmp_path, display=False, questions="never")
    r = s.say("Show me every red object.")
    assert r.accepted and frozenset(r.said.pointing) == referent_in_map(s.belief, "every red object")
    assert r.picture.exists()
    s.close()


def test_fruit_domain_multiword_nouns(tmp_path):
    s = Session(domain="fruit", seed=1, out=tmp_path, display=False, questions="never")
    r = s.say("Show me the two granny smiths.")
    assert r.accepted and len(r.said.pointing) == 2 and s.belief.vocabulary == ("granny_smith",)
    assert "basket" not in s.objects
    s.close()


# ---- the person and the oracle are interchangeable ------------------------------------------------

class Relay(HumanTeacher):
    """A person who types exactly what the oracle would say (rendered, then read back)."""

    def __init__(self):
        super().__init__()
        self.oracle = SimulatedTeacher()

    def begin(self, world, task, *, seed=None):
        self.oracle.begin(world, task, seed=seed)
        return super().begin(world, task, seed=seed)

    def respond(self, message):
        said = self.oracle.respond(message)
        self.hear(None if said is None else read_message(render(said), self.world.objects))
        return super().respond(message)


def test_human_teacher_replaces_the_oracle_in_the_experiment_loop():
    from itl.experiments.protocols.resolution import ResolutionConfig, make_stream, run_agent

    config = ResolutionConfig(runs=1, tasks=6, scenes="synthetic", seed=5)
    stream = make_stream(config, 0)
    rows_oracle, trace_oracle = run_agent(config, 0, "sem", stream)
    rows_person, trace_person = run_agent(config, 0, "sem", stream, teacher=Relay())
    assert rows_person == rows_oracle and trace_person == trace_oracle


# ---- the command line: --script, a pseudo-terminal, Ctrl-C -----------------------------------------

SCRIPT = """\
# the fixed scene of seed 3
Show me the one cyan cube.
No. Here it is. o3
Show me the one cyan cube.
Correct.
Yes.
Show me the two dotted cylinders.
No. Here it is. o2 o4
:belief
"""


def learner_pointing(out: str) -> list[tuple[str, ...]]:
    return [tuple(m.split(", ")) for m in re.findall(r"learner: I think you are asking for this\. \(points to ([^)]*)\)", out)]


def test_script_conversation_and_memory_file(tmp_path, capsys):
    script, memory = tmp_path / "lesson.txt", tmp_path / "memory.json"
    script.write_text(SCRIPT)
    code = main(["chat", "--seed", str(SEED), "--objects", str(N), "--script", str(script), "--memory", str(memory),
                 "--out", str(tmp_path / "pics"), "--question-policy", "never"])
    captured = capsys.readouterr()
    assert code == 1 and "1 line of" in captured.err and "(line 6)" in captured.err  # "Yes." with nothing pending
    assert f"{script}:6: the learner has not asked" in captured.out
    pointed = learner_pointing(captured.out)
    assert len(pointed) == 3 and pointed[1] == ("o3",)  # the repeated task: forced by Δ
    b = Belief.load(memory)
    assert set(b.vocabulary) == {"cyan", "cube", "dotted", "cylinder"}
    assert len(b.delta) == 6  # three tasks, three pieces of feedback
    exact = exact_base_marginals(b)
    assert all(abs(b.marginals("base")[a] - exact[a]) < 1e-9 for a in b.atoms())
    assert b.con("dotted(o2), cylinder(o2), dotted(o4), cylinder(o4)", "base") == pytest.approx(1.0, abs=1e-12)
    # the memory's learner answers the next task as its belief predicts
    assert referent_in_map(b, "the one cyan cube") == {"o3"}


class Child:
    """``itl chat`` on a pseudo-terminal, read and typed like a person would."""

    def __init__(self, *args: str):
        self.master, slave = pty.openpty()
        self.proc = subprocess.Popen([sys.executable, "-m", "itl", "chat", *args], stdin=slave, stdout=slave,
                                     stderr=slave, env=ENV, close_fds=True, start_new_session=True)
        os.close(slave)
        self.out = ""

    def expect(self, text: str, since: int = 0, timeout: float = 60.0) -> str:
        """Read until ``text`` appears after position ``since`` of the output so far."""
        end = time.monotonic() + timeout
        while text not in self.out[since:]:
            left = end - time.monotonic()
            if left <= 0:
                raise AssertionError(f"timed out waiting for {text!r}; got:\n{self.out}")
            ready, _, _ = select.select([self.master], [], [], left)
            if ready:
                try:
                    chunk = os.read(self.master, 4096).decode("utf-8", "replace")
                except OSError:  # the child closed the terminal
                    raise AssertionError(f"the child ended before {text!r}; got:\n{self.out}") from None
                self.out += chunk.replace("\r\n", "\n")
        return self.out

    def type(self, line: str) -> int:
        """Type a line; returns the output position to expect the answer after."""
        mark = len(self.out)
        os.write(self.master, (line + "\n").encode())
        return mark

    def wait(self, timeout: float = 60.0) -> int:
        try:
            code = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            raise AssertionError(f"the child did not end; its output:\n{self.out}") from None
        try:
            while select.select([self.master], [], [], 0.2)[0]:
                self.out += os.read(self.master, 4096).decode("utf-8", "replace").replace("\r\n", "\n")
        except OSError:
            pass
        os.close(self.master)
        return code


def test_interactive_under_a_pseudo_terminal(tmp_path):
    child = Child("--seed", str(SEED), "--objects", str(N), "--out", str(tmp_path), "--question-policy", "never")
    child.expect("you> ")
    assert "scene-1.png" in child.out
    mark = child.type("Show me the one cyan cube.")
    child.expect("you> ", since=child.expect("learner: I think you are asking for this.", since=mark).rindex("learner:"))
    child.expect("! cannot read", since=child.type("Show me the of red"))
    child.type(":quit")
    assert child.wait() == 0


def test_ctrl_c_saves_the_memory_and_the_next_session_has_the_same_grounded_weights(tmp_path):
    memory = tmp_path / "memory.json"
    lines = ["Show me the one cyan cube.", "No. Here it is. o3"]
    child = Child("--seed", str(SEED), "--objects", str(N), "--out", str(tmp_path), "--memory", str(memory),
                  "--question-policy", "never")
    child.expect("you> ")
    for line in lines:
        child.expect("you> ", since=child.type(line))
    time.sleep(0.5)  # as a person would: readline prints the prompt a moment before it waits for keys
    os.kill(child.proc.pid, signal.SIGINT)
    assert child.wait() == 0
    assert f"saved the memory to {memory}" in child.out and memory.exists()
    # the same lines in-process give the weights the child had when it was interrupted
    same = session(tmp_path)
    for line in lines:
        same.say(line)
    expected = same.belief.grounded_weights
    same.close()
    again = session(tmp_path, memory=memory)
    assert again.belief.grounded_weights == expected
    again.close()
