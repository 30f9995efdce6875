"""`itl chat` with the dialogue policy (the learner asks) and with move tasks (issue 15, points 1-2).

Every check compares the chat against the simulated protocol on the same world: the agent with the
itl.dialogue policy (or its MoveSession) taught by the oracle, whose replies the "person" types.
The scenes are small logical ones (no simulator), so these tests stay fast.
"""

from __future__ import annotations

import json
import re
from contextlib import nullcontext
from pathlib import Path

import pytest

from itl.belief import Belief
from itl.chat import Session
from itl.chat.policy import chat_policy
from itl.chat.scenes import logical_world
from itl.cli import main
from itl.dialogue.answers import stored_answer
from itl.dialogue.policy import THESIS_THETA, DecisionSettings, Policy
from itl.dialogue.questions import candidate_questions
from itl.interaction.actions import Pick, Place
from itl.interaction.agent import Agent, agent_spec
from itl.interaction.env import ConversationEnv, make_env
from itl.interaction.ground_truth import GroundTruth
from itl.interaction.question_policy import EigQuestions
from itl.interaction.tasks import RearrangementTask, ReferenceTask, Stream
from itl.interaction.teacher import SimulatedTeacher
from itl.language.messages import (
    ClarificationQuestion,
    Execute,
    ExplorationQuestion,
    Finished,
    Message,
    PointAnswer,
    Sorry,
    ThisIs,
    parse_message,
    render,
)
from itl.logic.model import model_from_scene
from tests.chat_scene import SCENE, write_scene

MOVE = "Move the one red cube to the left of the one blue cylinder."


@pytest.fixture
def scene(tmp_path: Path) -> Path:
    return write_scene(tmp_path)


def chat(scene: Path, tmp_path: Path, **kw) -> Session:
    return Session(scene=scene, out=tmp_path / "pictures", display=False, **kw)


def world():
    """The chat's world of SCENE, built again (the same seeded embeddings and boxes)."""
    return logical_world(0, model_from_scene(SCENE), 0)


def typed(reply: Message | None) -> str:
    """What a person types for the oracle's reply: the sentence, then the ids; silence is an empty line."""
    if reply is None:
        return ""
    return re.sub(r" \(points to ([^)]*)\)$", lambda m: " " + m.group(1).replace(",", ""), render(reply))


def formulas(b: Belief) -> list:
    return [f for f, _ in b.delta]


def dialogue_agent() -> Agent:
    """The simulated dialogue's π_sem: itl.dialogue's policy with the thesis's θ_sem."""
    agent = Agent.make("sem")
    agent.questions = EigQuestions(Policy(THESIS_THETA["sem"], DecisionSettings("sem")))
    return agent


def oracle_env(w, tasks) -> ConversationEnv:
    return make_env(Stream({0: w}, tasks), SimulatedTeacher(), restore=False)


def show_me(index: int, w, text: str) -> ReferenceTask:
    ref = parse_message(text).ref
    return ReferenceTask(index, 0, ref, text, GroundTruth(w.model).satisfiers(ref))


# ---- 1. the learner asks: the EIG policy of itl.dialogue ------------------------------------------------

@pytest.mark.parametrize("text", ["Show me the one red cube.", "Show me a red object.", "Show me every cube."])
def test_the_chat_learner_asks_and_learns_exactly_as_the_simulated_dialogue(scene, tmp_path, text):
    """Turn by turn: the same question (never one asked before in the task), the same act, and after each
    of the person's answers the same Δ and grounded weights as the simulated dialogue's update."""
    w = world()
    reference, env = dialogue_agent(), oracle_env(w, [show_me(0, w, text)])
    instruction, info = env.reset(seed=0)
    reference.begin(instruction, info)
    s = chat(scene, tmp_path)
    r = s.say(text)
    asked, total = [], 0.0
    while True:
        said = reference.act()
        assert r.accepted and r.said == said and r.lines[0] == f"learner: {render(said)}"
        if isinstance(said, ExplorationQuestion | ClarificationQuestion):
            assert said in candidate_questions(parse_message(text).ref, w.objects) and said not in asked
            asked.append(said)
        reply, reward, terminated, _truncated, step = env.step(said)
        total += reward
        reference.observe(said, reply, step)
        r = s.say(typed(reply))
        assert formulas(s.belief) == formulas(reference.belief)
        assert s.belief.grounded_weights == reference.belief.grounded_weights
        if isinstance(said, ExplorationQuestion | ClarificationQuestion):  # the stored analysis of the answer
            assert formulas(s.belief)[-1] == stored_answer(said, reply, w.objects, semantic=True)
        if terminated:
            break
    assert asked, "the unaware learner asks before acting"
    assert s.asked == asked and s.reward == pytest.approx(total, abs=1e-12)  # C(q) of each question, ±1
    s.close()


def test_no_question_when_the_belief_already_decides_or_with_questions_never(scene, tmp_path):
    s = chat(scene, tmp_path)
    s.say("Show me the one red cube.")
    s.say("Here it is. o2") if isinstance(s.pending, ExplorationQuestion) else None
    assert isinstance(s.pending, PointAnswer) and s.pending.pointing == ("o2",)
    s.say("Correct.")
    r = s.say("Show me the one red cube.")  # Δ forces the referent: E[R] of acting is 1, no question pays
    assert isinstance(r.said, PointAnswer) and r.said.pointing == ("o2",)
    decision = s.policy.last
    assert decision.action.message == r.said and decision.chosen.expected_reward == pytest.approx(1.0, abs=1e-12)
    s.close()
    never = chat(scene, tmp_path, questions="never")
    r = never.say("Show me the one red cube.")
    assert isinstance(r.said, PointAnswer) and never.asked == []
    never.close()


def test_theta_and_the_policy_of_each_agent(scene, tmp_path):
    for name, theta in (("sem", (0.2, 1.5)), ("base", (0.2, 1.0)), ("mix1", (0.2, 1.5)), ("mix2", (0.2, 1.0))):
        assert tuple(chat_policy("eig", agent_spec(name)).policy.theta) == theta  # the thesis's, by decision analysis
    zero = chat(scene, tmp_path, theta={"sem": (0.0, 0.0)})  # every Q is 0: the act, first, wins
    assert isinstance(zero.say("Show me the one red cube.").said, PointAnswer)
    zero.close()
    corr = chat(scene, tmp_path, agent="corr")  # π_corr takes no decisions: it never asks
    assert isinstance(corr.say("Show me the one red cube.").said, PointAnswer)
    corr.close()


SCRIPT_ASKS = "Show me the one red cube.\n{answer}\nCorrect.\n"


def test_script_where_the_learner_asks_and_where_it_does_not(scene, tmp_path, capsys):
    w = world()
    reference, env = dialogue_agent(), oracle_env(w, [show_me(0, w, "Show me the one red cube.")])
    instruction, info = env.reset(seed=0)
    reference.begin(instruction, info)
    question = reference.act()
    assert isinstance(question, ExplorationQuestion | ClarificationQuestion)
    answer, *_ = env.step(question)
    reference.observe(question, answer, {})
    script, memory = tmp_path / "lesson.txt", tmp_path / "memory.json"
    script.write_text(SCRIPT_ASKS.format(answer=typed(answer)))
    assert main(["chat", "--scene", str(scene), "--script", str(script), "--memory", str(memory),
                 "--out", str(tmp_path / "pics")]) == 0
    out = capsys.readouterr().out
    learner = [line for line in out.splitlines() if line.startswith("learner: ")]
    assert learner[0] == f"learner: {render(question)}"
    assert learner[1] == f"learner: {render(reference.act())}"
    saved = Belief.load(memory)
    assert formulas(saved)[:2] == formulas(reference.belief)  # Φ(t) and the stored answer
    # --question-policy never: the same first line is answered at once
    (tmp_path / "act.txt").write_text("Show me the one red cube.\n")
    assert main(["chat", "--scene", str(scene), "--script", str(tmp_path / "act.txt"), "--question-policy", "never",
                 "--out", str(tmp_path / "pics")]) == 0
    out = capsys.readouterr().out
    assert "learner: I think you are asking for this." in out and "Before that" not in out
    # a θ file of `itl train dialogue` replaces the thesis's θ
    (tmp_path / "theta.json").write_text(json.dumps({"theta": {"sem": [0.0, 0.0]}}))
    assert main(["chat", "--scene", str(scene), "--script", str(tmp_path / "act.txt"), "--theta",
                 str(tmp_path / "theta.json"), "--out", str(tmp_path / "pics")]) == 0
    assert "Before that" not in capsys.readouterr().out


@pytest.mark.parametrize("args, why", [
    (["--theta", "missing.json"], "no such file"),
    (["--theta", "{theta}", "--agent", "base"], "no θ for agent base"),
    (["--theta", "{theta}", "--question-policy", "never"], "does nothing with --question-policy never"),
    (["--question-policy", "sometimes"], "invalid choice"),
])
def test_bad_policy_options_are_one_line(scene, tmp_path, capsys, args, why):
    (tmp_path / "theta.json").write_text(json.dumps({"theta": {"sem": [0.2, 1.5]}}))
    args = [a.replace("{theta}", str(tmp_path / "theta.json")) for a in args]
    with pytest.raises(SystemExit) if why == "invalid choice" else nullcontext():
        code = main(["chat", "--scene", str(scene), "--script", "/dev/null", "--out", str(tmp_path), *args])
        assert code == 1
    err = capsys.readouterr().err
    assert why in err and "Traceback" not in err



# ---- 2. move tasks: the learner's MoveSession, the person monitoring ------------------------------

def step_text(said) -> str:
    if isinstance(said, Pick):
        return f"(picks up {said.object})"
    if isinstance(said, Place):
        return f"(puts it down to the left of {said.landmark})"
    return render(said)


def simulated(w, lines: list[str], move_questions=None):
    """The simulated protocol on ``w``: "Show me" lines, then MOVE, each taught by the oracle.  Returns
    the agent and what a person types for the oracle's replies (one list per task; silence = "").
    ``move_questions``: the agent's rearrangement question policy (default: never ask)."""
    tasks = [show_me(i, w, t) for i, t in enumerate(lines)]
    move = parse_message(MOVE)
    tasks.append(RearrangementTask(len(tasks), 0, move.target, move.relation, move.landmark, MOVE))
    agent, env = Agent.make("sem"), oracle_env(w, tasks)
    if move_questions is not None:
        agent.questions = move_questions
    typed_replies, steps = [], []
    for _ in tasks:
        instruction, info = env.reset(seed=0)
        agent.begin(instruction, info)
        replies = []
        while True:
            said = agent.act()
            reply, _reward, terminated, truncated, step = env.step(said)
            agent.observe(said, reply, step, source="oracle")
            if not isinstance(said, Execute | Sorry):
                replies.append((said, reply))
            steps.append(said)
            if terminated or truncated:
                break
        typed_replies.append(replies)
    return agent, typed_replies, steps


def play_chat(s: Session, lines: list[str], replies: list[list], final: bool = True) -> list[str]:
    """Play the same tasks in the chat, typing the oracle's replies; returns the person's lines
    (``final=False``: the last task's replies are not all given, it stays open)."""
    typed_lines = []
    for text, task_replies in zip([*lines, MOVE], replies, strict=True):
        r = s.say(text)
        typed_lines.append(text)
        for said, reply in task_replies:
            assert r.accepted and s.pending == said, r.text
            if isinstance(said, Pick | Place):
                assert r.picture is not None and r.picture.exists() and f"learner: {step_text(said)}" in r.lines
            r = s.say(typed(reply))
            typed_lines.append(typed(reply))
        assert r.accepted and (s.pending is None or not final and text == MOVE), r.text
    return typed_lines


def assert_same(s: Session, reference: Agent, w) -> None:
    assert formulas(s.belief) == formulas(reference.belief)
    assert s.belief.grounded_weights == reference.belief.grounded_weights
    assert s.belief.relations == reference.belief.relations and s.world.model.binary == w.model.binary


def test_move_with_corrections_undone_and_retried_as_the_simulated_protocol(scene, tmp_path):
    w = world()
    reference, replies, steps = simulated(w, [])
    corrections = [r for _, r in replies[-1] if isinstance(r, ThisIs)]
    assert corrections and Sorry() in steps  # the unaware learner is corrected at least once
    s = chat(scene, tmp_path, questions="never")
    play_chat(s, [], replies)
    assert_same(s, reference, w)
    assert s.env.attempts == len(corrections) and s.reward == pytest.approx(1.0 - len(corrections), abs=1e-12)
    s.close()


@pytest.mark.parametrize("last", ["You have executed the task correctly.", "Correct."])
def test_move_with_silence_then_task_correct(scene, tmp_path, last):
    taught = ["Show me the one red cube.", "Show me the one blue cylinder."]
    w = world()
    reference, replies, _ = simulated(w, taught)
    move = replies[-1]  # the taught learner's plan is right: silence, silence, the judgement
    assert [type(x) for x, _ in move] == [Pick, Place, Finished] and [r for _, r in move][:2] == [None, None]
    s = chat(scene, tmp_path, questions="never")
    play_chat(s, taught, replies[:-1] + [move[:2]], final=False)
    assert isinstance(s.pending, Finished) and s.last_picture.exists()
    judged, correct = s.judged, s.correct
    r = s.say(last)
    assert r.accepted and s.pending is None and "task over" in r.text
    assert (s.judged, s.correct) == (judged + 1, correct + 1)
    assert_same(s, reference, w)
    assert ("o2", "o1") in w.model.binary["left"]
    s.close()


def test_script_of_a_move_task_with_silence_and_corrections(scene, tmp_path, capsys):
    """The person's lines of the corrected move (empty lines for silence) as an `itl chat --script`."""
    w = world()
    reference, replies, steps = simulated(w, [])
    person = [MOVE, *(typed(r) for _, r in replies[-1])]
    assert "" in person and any(line.startswith("No. This is") for line in person)
    script, memory = tmp_path / "move.txt", tmp_path / "memory.json"
    script.write_text("# a move task\n" + "\n".join(person) + "\n")
    assert main(["chat", "--scene", str(scene), "--script", str(script), "--memory", str(memory),
                 "--out", str(tmp_path / "pics"), "--question-policy", "never"]) == 0
    out = capsys.readouterr().out
    said = [line[len("learner: "):] for line in out.splitlines() if line.startswith("learner: ")]
    assert said == [step_text(x) for x in steps]
    saved = Belief.load(memory)
    assert formulas(saved) == formulas(reference.belief) and saved.relations == reference.belief.relations


def test_move_task_asks_by_the_eig_policy_as_the_simulated_protocol(scene, tmp_path):
    """With the default policy the chat learner decides "Before that, show me r." or act in a move task
    by the same EIG policy the rearrangement protocol uses (thesis θ), and ends in the same belief."""
    w = world()
    s = chat(scene, tmp_path)
    reference, replies, steps = simulated(w, [], move_questions=chat_policy("eig", s.agent.spec))
    asked = [x for x in steps if isinstance(x, ExplorationQuestion)]
    assert asked, "the unaware learner asks before moving"
    play_chat(s, [], replies)
    assert_same(s, reference, w)
    s.close()


def world_state(s: Session) -> tuple:
    b = s.belief
    return (formulas(b), b.grounded_weights, b.relations, s.pending, s.reward, s.env.attempts,
            s.world.holding, s.world.bboxes, s.world.moves)


@pytest.fixture
def picked(scene, tmp_path):
    """A chat whose learner knows the red cube is o2 and has just picked it up for MOVE."""
    s = chat(scene, tmp_path, questions="never")
    r = s.say("Show me the one red cube.")
    s.say("Correct." if r.said.pointing == ("o2",) else "No. Here it is. o2")
    r = s.say(MOVE)
    assert r.said == Pick("o2") and s.world.holding == "o2" and s.awaits_silence
    yield s
    s.close()


BAD_MOVE = {
    "feedback on an answer": ("Correct.", "answer with silence"),
    "yes": ("Yes.", "answer with silence"),
    "here it is": ("No. Here it is. o2", "answer with silence"),
    "unknown object": ("No. This is a red cube. o9", "unknown object 'o9'"),
    "two objects": ("No. This is a blue cube. o2 o5", "points at one object"),
    "not the picked object": ("No. This is a green cube. o3", "point at the object it picked (o2)"),
    "contradiction": ("No. This is a blue cube. o2", "contradicts"),
    "pointing at nothing": ("No. This is a blue cube.", "needs pointing"),
}


@pytest.mark.parametrize("case", sorted(BAD_MOVE))
def test_malformed_reply_to_a_pick_changes_nothing(picked, case):
    before = world_state(picked)
    line, why = BAD_MOVE[case]
    r = picked.say(line)
    assert not r.accepted and why in r.text and "\n" not in r.text
    assert world_state(picked) == before
    assert picked.say("").accepted and isinstance(picked.pending, Place)  # the task goes on


def test_an_empty_line_after_finishing_is_not_a_judgement(picked):
    picked.say("")
    r = picked.say("")
    assert isinstance(r.said, Finished)
    before = world_state(picked)
    r = picked.say("")
    assert not r.accepted and "has finished the task" in r.text and world_state(picked) == before


def test_at_most_five_attempts(scene, tmp_path):
    """A person who always corrects "I have finished the task." (truthfully: o2 is a red cube)."""
    s = chat(scene, tmp_path, questions="never")
    r = s.say(MOVE)
    corrections = 0
    for _ in range(60):
        if isinstance(s.pending, Finished):
            r = s.say("No. This is a red cube. o2")
            corrections += 1
        elif s.pending is not None:
            r = s.say("")
        else:
            break
        assert r.accepted, r.text
    assert corrections == 5 and s.pending is None and "stops after 5 corrections" in r.text
    assert s.judged == 1 and s.correct == 0
    s.close()


def test_a_new_task_drops_the_move_and_puts_the_held_object_back(picked):
    boxes = picked.world.bboxes
    r = picked.say("Show me the one red cube.")
    assert r.accepted and "is dropped" in r.lines[0] and picked.world.holding is None
    assert picked.world.bboxes == boxes



def test_silence_at_the_keyboard(scene, tmp_path):
    """Under a pseudo-terminal an empty line (Enter) is silence after a pick: the learner places."""
    from tests.test_chat import Child

    child = Child("--scene", str(scene), "--out", str(tmp_path), "--question-policy", "never")
    child.expect("you> ")
    child.expect("learner: I have finished the task.", since=child.type(MOVE))  # the unaware learner's plan
    child.expect("! the learner has finished the task", since=child.type(""))  # Enter is no judgement
    child.expect("learner: (picks up o2)", since=child.type("No. This is a red cube. o2"))
    child.expect("learner: (puts it down", since=child.type(""))
    child.type(":quit")
    assert child.wait() == 0
