"""A teaching session with a person: the core that the terminal chat and notebooks share.

    s = Session(seed=3)                       # a MuJoCo blocks scene; the learner knows no word
    s.say("Show me the two dotted cubes.")    # -> the learner's reply (and a picture of its pointing)
    s.say("No. Here it is. o1 o4")
    s.say(":belief")                          # what it now believes

The person's words go through the same parser and semantic analyses as the simulated teacher's,
and the conversation runs through the same :class:`~itl.interaction.env.ConversationEnv` and
:class:`~itl.interaction.agent.Agent` as the experiments, with a :class:`~itl.chat.teacher.HumanTeacher`
behind the Teacher protocol.  Scores come from the person: "Correct." is the judgement; there is no
F1, since no ground truth is consulted.

"Move r1 <rel> r2." is played by the learner's own
:class:`~itl.interaction.rearrangement.RearrangementSession` (the experiments' code): it plans from its MAP
model, each pick / place is carried out in the world and shown, and the person stays silent (an empty
line) or corrects ("No. This is a red cube. o4"); a correction undoes the move, the learner updates with
ζ and tries again, at most 5 times (DESIGN §9.3).

Input the session cannot use (unknown object, ungrammatical English, pointing missing or where none
belongs, an answer when the learner asked nothing, a reply that contradicts what was said before)
gets one line saying why and what is accepted, and changes nothing: the belief, the conversation
state and the files stay as they were.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from itl.analysis.task import task_theory
from itl.belief.persistence import read_belief
from itl.belief.state import Belief
from itl.chat.feedback import feedback_formula, move_correction_formula
from itl.chat.pictures import scene_picture, write_png
from itl.chat.policy import QuestionPolicy, answer_formula, default_policy
from itl.chat.reading import FORMS, ChatInputError, read_message
from itl.chat.scenes import SimScenes, check_same_scene, logical_world, read_scene_file
from itl.chat.teacher import HumanTask, HumanTeacher, ReplyError, check_reply, expected_replies
from itl.errors import InconsistentEvidence, ItlError
from itl.interaction.actions import Pick, Place
from itl.interaction.agent import Agent
from itl.interaction.env import ConversationEnv, Percept
from itl.interaction.tasks import Stream
from itl.interaction.world import World
from itl.language.generator import generate
from itl.language.lexicon import Lexicon
from itl.language.messages import (
    Answer,
    Correct,
    Execute,
    ExplorationQuestion,
    Finished,
    HereItIs,
    Message,
    Move,
    PointAnswer,
    Put,
    ShowMe,
    Shown,
    Sorry,
    TaskCorrect,
    ThisIs,
    render,
)
from itl.language.vocabulary import RELATION_PHRASES
from itl.logic.model import model_from_scene
from itl.logic.semantics import is_referent_set

DOMAINS = ("blocks", "fruit")
SILENCE = "(silence)"  # what an empty line means after a pick or a place (also accepted typed)
VIEWS = ("top", "bird")

HELP = """\
Teach the learner in English; point by writing object ids after the sentence.
  tasks      Show me the two dotted cubes. · Show me every cube to the left of the one red cylinder.
             Move the one red cube to the left of the one blue cylinder.
  answers    Yes. · No. · Here it is. o3 o5            (to the learner's questions)
  feedback   Correct. · No. Here it is. o2 · No. This is a red cube. o4
  moves      after each pick / place: an empty line (silence) if it is right, else No. This is a red cube. o4
             after 'I have finished the task.': You have executed the task correctly. · No. This is R. o4
  commands   :belief              marginals CON_w_g(p(o)) of every atom (* = true in the MAP model)
             :why o3 red          where the numbers of red(o3) come from (Belief.explain)
             :program             the belief as a ProbLog program
             :scene [SEED]        a new scene (the memory persists, Δ resets)
             :picture             draw the current scene again
             :save [FILE]         write the memory (atomic); also on :quit, Ctrl-D, Ctrl-C with --memory
             :quit                leave (also Ctrl-D, Ctrl-C)"""


@dataclass
class Reply:
    """What the session answers to one line: the text lines, the learner's message (if it spoke), the
    picture of its pointing (if any), whether the line was accepted, and whether the person left."""

    lines: list[str] = field(default_factory=list)
    said: Message | Pick | Place | None = None
    picture: Path | None = None
    accepted: bool = True
    quit: bool = False

    @property
    def text(self) -> str:
        return "\n".join(self.lines)

    def __str__(self) -> str:
        return self.text

    def __repr__(self) -> str:
        return self.text

    def _repr_pretty_(self, p: Any, cycle: bool) -> None:
        p.text(self.text)


def _refused(line: str) -> Reply:
    return Reply([line], accepted=False)


def _in_notebook() -> bool:
    try:
        from IPython import get_ipython
    except ImportError:
        return False
    shell = get_ipython()
    return shell is not None and hasattr(shell, "kernel")


class Session:
    """A person teaching one learner, scene after scene; see the module docstring.

    Parameters: ``domain`` blocks | fruit, ``objects`` per scene (default from the seed), ``seed`` of the
    first scene (``:scene`` draws seed+1, seed+2, …), ``scene`` a scene file instead (``itl scene``
    output or the logical form), ``memory`` a memory file to continue from and save to, ``agent`` a
    preset (sem, base, mix1, mix2, corr), ``questions`` eig (the dialogue policy, DESIGN §10) | never,
    ``theta`` {decision analysis: θ} for the policy (default the thesis's), ``view`` top | bird (bird also writes the bird's-eye view of
    each scene), ``out`` folder of the pictures (default: a temporary folder), ``policy`` the question
    policy (:mod:`itl.chat.policy`), ``a_referent`` the reading of "Show me a φ." (DESIGN §9.1),
    ``display`` show pictures inline (default: when running in a Jupyter kernel).
    """

    def __init__(self, *, domain: str = "blocks", objects: int | None = None, seed: int = 0,
                 scene: str | Path | None = None, memory: str | Path | None = None, agent: str = "sem",
                 view: str = "top", out: str | Path | None = None, policy: QuestionPolicy | None = None,
                 a_referent: str = "set", display: bool | None = None, questions: str = "eig",
                 theta: Mapping[str, Sequence[float]] | None = None):
        if domain not in DOMAINS:
            raise ItlError(f"unknown domain {domain!r}; expected one of {', '.join(DOMAINS)}")
        if view not in VIEWS:
            raise ItlError(f"unknown view {view!r}; expected one of {', '.join(VIEWS)}")
        if seed < 0:
            raise ItlError(f"the seed must be a non-negative integer, got {seed}")
        if objects is not None and not 1 <= objects <= 10:
            raise ItlError(f"objects must be between 1 and 10, got {objects}")
        self.domain, self.view, self.seed = domain, view, seed
        self.memory_path = Path(memory) if memory is not None else None
        self.out = Path(out) if out is not None else Path(tempfile.mkdtemp(prefix="itl-chat-"))
        self.lexicon = Lexicon.default(domain)
        self.agent = Agent.make(agent, a_referent=a_referent)
        self.policy: QuestionPolicy = policy if policy is not None else default_policy(questions, theta)
        move_policy = getattr(self.policy, "move_policy", None)  # move tasks decide by the same policy
        if move_policy is not None:
            self.agent.question_policy = move_policy(self.agent)
        self.teacher = HumanTeacher()
        self._worlds: dict[int, World] = {}
        self._tasks: list[HumanTask] = []
        # a rearranged scene stays as the learner left it: the person sees the result and goes on from there
        self.env = ConversationEnv(Stream(self._worlds, self._tasks), self.teacher, restore=False)
        self._sim = SimScenes(domain, objects)
        self.display = _in_notebook() if display is None else display
        self.world: World | None = None
        self.task: HumanTask | None = None
        self.pending: Message | Pick | Place | None = None  # the learner's last message, awaiting a reply
        self.asked: list[Message] = []  # this task's questions
        self.turn = 0
        self.judged = self.correct = 0
        self.reward = 0.0
        self.last_picture: Path | None = None
        self._hinted = False
        self.opening = self._first_scene(scene)

    # ---- the state ------------------------------------------------------------------------------
    @property
    def belief(self) -> Belief:
        assert self.agent.belief is not None
        return self.agent.belief

    @property
    def objects(self) -> tuple[str, ...]:
        return self.belief.objects

    # ---- one line from the person ---------------------------------------------------------------
    def say(self, text: str) -> Reply:
        """The person says ``text`` (English or a ``:command``; an empty line is silence after a pick or
        place); returns the session's reply."""
        line = text.strip()
        if not line and isinstance(self.pending, Finished):
            return _refused(f"the learner has finished the task; answer with {expected_replies(self.pending)}")
        if not line or line.lower() == SILENCE:
            if self.awaits_silence:
                line = ""
            else:
                return Reply() if not line else _refused("the learner is not waiting for silence; "
                                                         "silence answers a pick or a place")
        try:
            if not line:
                reply = self._move_reply(None)
            else:
                reply = self._command(line) if line.startswith(":") else self._message(line)
        except (ChatInputError, ReplyError) as exc:
            return _refused(str(exc))
        except InconsistentEvidence as exc:
            return _refused(f"that contradicts what you said before in this scene ({_first(exc)}); nothing was updated")
        if reply.picture is not None and self.display:
            self._show(reply.picture)
        return reply

    @property
    def awaits_silence(self) -> bool:
        """Whether the learner's last step was a pick or a place, which silence (an empty line) accepts."""
        return isinstance(self.pending, Pick | Place)

    def _message(self, line: str) -> Reply:
        hint = FORMS if self.pending is None else f"{expected_replies(self.pending)}, or a new task"
        message = read_message(line, self.objects, self.lexicon, hint)
        if isinstance(message, ShowMe | Move | Put):
            return self._task(message)
        if self.pending is None:
            raise ChatInputError("the learner has not asked or answered anything to reply to; give a task first, "
                                 "e.g. 'Show me the one red cube.'")
        said = self.pending
        if isinstance(message, HereItIs) and isinstance(said, ExplorationQuestion):
            message = Shown(pointing=message.pointing)  # the simulated teacher's answer to "show me r"
        if isinstance(message, Answer) and message.yes and not message.pointing:
            if isinstance(said, PointAnswer):
                message = Correct()  # "Yes." to "I think you are asking for this." means "Correct."
            elif isinstance(said, Finished):
                message = TaskCorrect()
        if isinstance(message, Correct) and isinstance(said, Finished) and not message.pointing:
            message = TaskCorrect()  # "Correct." to "I have finished the task."
        if isinstance(self.task.message, Move):  # type: ignore[union-attr]
            return self._move_reply(message)
        return self._reply(message)

    # ---- tasks ----------------------------------------------------------------------------------
    def _task(self, message: Message) -> Reply:
        if isinstance(message, Put):
            raise ChatInputError("'Put …' tasks are not supported in the chat yet (its scenes have no basket the "
                                 "learner can see); give a 'Show me …' or 'Move …' task")
        if message.pointing:
            raise ChatInputError("a task does not point; write it without object ids")
        b = self.belief
        if isinstance(message, Move):
            theory = task_theory(message.target, b.objects, message.landmark)
        else:
            assert isinstance(message, ShowMe)
            theory = task_theory(message.ref, b.objects)
        b.hypothetical(theory, source=render(message, self.lexicon))  # refuse early
        lines = self._drop_unfinished()
        task = HumanTask(len(self._tasks), self.world.scene_id, message, render(message, self.lexicon))  # type: ignore[union-attr]
        self._tasks.append(task)
        instruction, info = self.env.reset(options={"task": task.index})
        self.agent.begin(instruction, {**info, "new_scene": False}, source=task.text)  # the session starts scenes
        self.task, self.pending, self.asked = task, None, []
        reply = self._learner_turn()
        reply.lines[:0] = lines
        return reply

    def _drop_unfinished(self) -> list[str]:
        """Drop the task in progress (if any): an object the learner holds is put back where it was."""
        if self.pending is None:
            return []
        if self.world is not None and self.world.holding is not None:
            self.world.undo()
        self.pending = None
        return [f"(the unfinished task '{self.task.text}' is dropped)"]  # type: ignore[union-attr]

    def _learner_turn(self) -> Reply:
        """The learner asks (if its policy says so) or acts on the current task."""
        assert self.task is not None
        if isinstance(self.task.message, Move):
            return self._move_turn([])
        question = None
        if self.agent.spec.asks_questions:
            question = self.policy.question(self.agent, self.task.instruction, tuple(self.asked))
        if question is not None:
            said: Message = question
            self.asked.append(question)
        else:
            try:
                said = self.agent.act()
            except ValueError:  # no referent in its MAP model: nothing to point at
                self.pending = None
                return Reply([f"learner: I cannot find {generate(self.task.ref, self.lexicon)} here."])
        self.pending = said
        self.turn += 1
        lines = [f"learner: {render(said, self.lexicon)}"]
        picture = None
        if said.pointing:
            picture = self._picture(f"turn-{self.turn:03d}.png", said.pointing, f"learner: {render(said, self.lexicon)}")
            lines.append(f"         picture: {picture}")
        return Reply(lines, said=said, picture=picture)

    # ---- move tasks -----------------------------------------------------------------------------
    def _move_turn(self, lines: list[str]) -> Reply:
        """The learner's turns of a move task up to the next one the person judges: announcements
        ("Okay. Let's try to execute the task.", "Sorry. Let's try again.") need no reply; a pick or
        place is carried out in the world and shown; a question or "I have finished the task." waits."""
        lines = list(lines)
        while True:
            said = self.agent.act()
            self.turn += 1
            text = self._say_text(said)
            if isinstance(said, Execute | Sorry):
                lines.append(f"learner: {text}")
                self.teacher.hear(None)
                _reply, _r, _term, _trunc, info = self.env.step(said)
                self.agent.observe(said, None, info)
                continue
            pointed: tuple[str, ...] = ()
            if isinstance(said, Pick):
                pointed = (said.object,)
            elif isinstance(said, Place):
                pointed = (self.world.holding, said.landmark)  # type: ignore[union-attr,assignment]
            elif isinstance(said, Message):
                pointed = said.pointing
            if isinstance(said, Pick | Place):
                info = self.env.perform(said)
                if "placement_failed" in info:
                    text += " (no collision-free place: put back)"
            self.pending = said
            if isinstance(said, ExplorationQuestion):
                self.asked.append(said)
            picture = self._picture(f"turn-{self.turn:03d}.png", pointed, f"learner: {text}")
            lines += [f"learner: {text}", f"         picture: {picture}"]
            if isinstance(said, Pick | Place) and not self._hinted:
                self._hinted = True  # once a session: how to stay silent
                lines.append("         (an empty line if that is right, or 'No. This is R. oN')")
            return Reply(lines, said=said, picture=picture)

    def _say_text(self, said: Message | Pick | Place) -> str:
        if isinstance(said, Pick):
            return f"(picks up {said.object})"
        if isinstance(said, Place):
            return f"(puts it down {' '.join(RELATION_PHRASES[said.relation])} {said.landmark})"
        return render(said, self.lexicon)

    def _move_reply(self, message: Message | None) -> Reply:
        """The person's reply to a step of a move task: silence, a correction, an answer, the judgement."""
        said, task = self.pending, self.task
        assert said is not None and task is not None and isinstance(task.message, Move)
        try:
            check_reply(said, message)
        except ReplyError:
            raise ChatInputError(f"the learner said '{self._say_text(said)}'; answer with "
                                 f"{expected_replies(said)}") from None
        formula = None
        about = f"{self._say_text(said)} · {task.text}"
        source = f"{render(message, self.lexicon) if message is not None else '(silence)'} [{about}]"
        if isinstance(message, ThisIs):
            formula = self._check_move_correction(task.message, said, message)
        elif isinstance(message, Shown | HereItIs):
            self._check_pointing(said, message)
            formula = answer_formula(self.agent, said, message)
        elif isinstance(message, Correct | Answer | TaskCorrect) and message.pointing:
            raise ChatInputError(f"'{render(message, self.lexicon)}' does not point; write it without object ids")
        if formula is not None:
            self.belief.hypothetical(formula, source=source)  # a contradiction is refused before anything moves
        self.teacher.hear(message)
        reply, reward, terminated, truncated, info = self.env.step(said)
        self.reward += reward
        self.agent.observe(said, reply, info, source=source)  # RearrangementSession: ξ of answers, ζ of corrections
        self.pending = None
        if isinstance(reply, ThisIs | Shown | HereItIs):
            lines = [self._status(formula is not None)]
        else:
            lines = []
        if terminated or truncated:
            self.judged += 1
            self.correct += int(bool(info.get("correct")))
            if truncated:
                lines.append(f"(the learner stops after {info['attempts']} corrections; give another task)")
            lines.append(self._status(False, done=True))
            return Reply(lines)
        return self._move_turn(lines)

    def _check_move_correction(self, task: Move, said: Message | Pick | Place, reply: ThisIs):  # noqa: ANN202
        if len(reply.pointing) != 1:
            raise ChatInputError("a correction during a move points at one object: 'No. This is a red cube. o4'")
        (obj,) = reply.pointing
        if isinstance(said, Pick) and obj != said.object:
            raise ChatInputError(f"after a pick, point at the object it picked ({said.object}): "
                                 f"'No. This is R. {said.object}'")
        if isinstance(said, Place) and obj != said.landmark:
            raise ChatInputError(f"after a place, point at the object it used as landmark ({said.landmark}): "
                                 f"'No. This is R. {said.landmark}'")
        return move_correction_formula(self.agent, task, said, reply)

    # ---- the person's replies -------------------------------------------------------------------
    def _reply(self, message: Message) -> Reply:
        said, task = self.pending, self.task
        assert said is not None and task is not None
        try:
            check_reply(said, message)
        except ReplyError:
            if isinstance(said, PointAnswer) and isinstance(message, Answer):
                raise ChatInputError("say which objects it is: 'No. Here it is. o2 o5' (or 'No. This is R. o4')") from None
            raise ChatInputError(f"the learner said '{render(said, self.lexicon)}'; answer with "
                                 f"{expected_replies(said)}") from None
        self._check_pointing(said, message)
        about = task.text if isinstance(said, PointAnswer) else render(said, self.lexicon)
        source = f"{render(message, self.lexicon)} [{about}]"
        if isinstance(said, PointAnswer):
            formula = feedback_formula(self.agent, task.ref, said, message)
        else:
            formula = answer_formula(self.agent, said, message)
        if formula is not None:
            self.belief.hypothetical(formula, source=source)  # a contradiction is refused before anything moves
        self.teacher.hear(message)
        reply, reward, terminated, _truncated, info = self.env.step(said)
        self.reward += reward
        if isinstance(said, PointAnswer):
            if isinstance(reply, ThisIs):
                if formula is not None:
                    self.belief.update(formula, source=source)
                    self.agent.updates += 1
            else:
                self.agent.observe(said, reply, info, source=source)  # the experiments' code path
            self.judged += 1
            self.correct += int(bool(info.get("correct")))
            self.pending = None
            return Reply([self._status(formula is not None)])
        self.agent.observe(said, reply, info, source=source)  # Agent.observe_answer: the experiments' code path
        return self._learner_turn()

    def _check_pointing(self, said: Message, message: Message) -> None:
        if isinstance(message, Correct | Answer) and message.pointing:
            word = "Correct." if isinstance(message, Correct) else "Yes." if message.yes else "No."
            raise ChatInputError(f"'{word}' does not point; write it without object ids")
        if isinstance(message, HereItIs | Shown):
            ref = said.ref if isinstance(said, ExplorationQuestion) else self.task.ref  # type: ignore[union-attr]
            d = set(message.pointing)
            if isinstance(said, PointAnswer) and d == set(said.pointing):
                raise ChatInputError("that is what the learner pointed at; say 'Correct.' if it is right")
            q = ref.quantifier
            if not (q.kind == "a" and self.agent.a_referent == "set") and not is_referent_set(q, d, d):
                raise ChatInputError(f"{len(d)} object{'s' if len(d) != 1 else ''} cannot be "
                                     f"'{generate(ref, self.lexicon)}'; point at its referent")
        if isinstance(message, ThisIs) and isinstance(said, PointAnswer) and len(message.pointing) > 1:
            q = message.ref.quantifier
            if not is_referent_set(q, set(message.pointing), set(message.pointing)) and q.kind != "a":
                raise ChatInputError(f"{len(message.pointing)} objects cannot be '{generate(message.ref, self.lexicon)}'")

    def _status(self, learned: bool, *, done: bool = False) -> str:
        b = self.belief
        what = "task over" if done else "belief updated" if learned else "nothing stored: this learner does not analyse that"
        words = ", ".join(b.vocabulary) or "none"
        return (f"({what} · words: {words} · |Δ| = {len(b.delta)} · you judged {self.correct} of "
                f"{self.judged} tasks correct · reward {self.reward:+.1f})")

    # ---- commands -------------------------------------------------------------------------------
    def _command(self, line: str) -> Reply:
        name, _, rest = line[1:].partition(" ")
        name, rest = name.lower(), rest.strip()
        commands: dict[str, Callable[[str], Reply]] = {
            "help": lambda r: Reply(HELP.splitlines()), "belief": self._belief_table, "why": self._why,
            "program": lambda r: Reply(self.belief.program().rstrip("\n").splitlines()),
            "scene": self._scene_command, "picture": lambda r: self._scene_picture(),
            "save": self._save_command, "quit": self._quit, "exit": self._quit, "q": self._quit,
        }
        if name not in commands:
            raise ChatInputError(f"unknown command ':{name}'; commands: :belief, :why o3 red, :program, :scene, "
                                 ":picture, :save, :quit, :help")
        if rest and name in ("help", "belief", "program", "picture", "quit", "exit", "q"):
            raise ChatInputError(f":{name} takes no argument")
        return commands[name](rest)

    def _belief_table(self, rest: str) -> Reply:
        return Reply(belief_table(self.belief))

    def _why(self, rest: str) -> Reply:
        words = rest.replace("(", " ").replace(")", " ").replace(",", " ").split()
        if len(words) < 2:
            raise ChatInputError("say which atom: ':why o3 red' (or ':why red(o3)')")
        obj = next((w for w in words if w in self.objects), None)
        if obj is None:
            raise ChatInputError(f"no object among {' '.join(words)!r}: the scene has {', '.join(self.objects)}")
        symbol = "_".join(w.lower() for w in words if w != obj)
        if symbol not in self.belief.vocabulary:
            known = ", ".join(self.belief.vocabulary) or "none yet"
            raise ChatInputError(f"the learner does not know the word {symbol!r} (it knows: {known})")
        return Reply(str(self.belief.explain(f"{symbol}({obj})")).splitlines())

    def _scene_command(self, rest: str) -> Reply:
        if rest and not rest.isdigit():
            raise ChatInputError(f":scene takes a non-negative integer seed, not {rest!r}")
        seed = int(rest) if rest else self._next_seed
        world = self._sim.world(self.world.scene_id + 1, seed)  # type: ignore[union-attr]
        self._next_seed = seed + 1
        lines = [] if self.pending is None else [f"(the unfinished task '{self.task.text}' is dropped)"]  # type: ignore[union-attr]
        self._enter(world)
        self.agent.start_scene(Percept.of(world))  # Δ resets; vocabulary and support memory persist
        reply = self._scene_picture()
        reply.lines[:0] = lines + [f"new scene (seed {seed}): {len(world.objects)} objects "
                                   f"{', '.join(world.objects)}; Δ is empty, the memory is kept"]
        return reply

    def _save_command(self, rest: str) -> Reply:
        path = Path(rest) if rest else self.memory_path
        if path is None:
            raise ChatInputError("no memory file: start with --memory FILE or say ':save FILE'")
        self.belief.save(path)
        return Reply([f"saved the memory to {path}"])

    def _quit(self, rest: str) -> Reply:
        return Reply(quit=True)

    # ---- scenes and pictures --------------------------------------------------------------------
    def _first_scene(self, scene: str | Path | None) -> Reply:
        lines = []
        if scene is None:
            world = self._sim.world(0, self.seed)
            lines.append(f"scene: {self.domain}, seed {self.seed}, {len(world.objects)} objects {', '.join(world.objects)}")
        else:
            kind, data = read_scene_file(scene)
            if kind == "sim":
                if data["domain"] != self.domain:
                    self.domain = data["domain"]
                    self.lexicon = Lexicon.default(self.domain)
                    self._sim = SimScenes(self.domain)
                movable = [r for r in data["objects"] if isinstance(r, dict) and r.get("kind", "block") != "basket"]
                world = self._sim.world(0, data["seed"], len(movable))
                check_same_scene(scene, world, data["objects"])
                self.seed = data["seed"]
            else:
                world = logical_world(0, model_from_scene(data), self.seed)
            lines.append(f"scene: {scene}, {len(world.objects)} objects {', '.join(world.objects)}")
        self._next_seed = self.seed + 1
        self._enter(world)
        lines += self._start_belief(world)
        reply = self._scene_picture()
        reply.lines[:0] = lines
        return reply

    def _enter(self, world: World) -> None:
        self._worlds[world.scene_id] = world
        self.world, self.task, self.pending, self.asked = world, None, None, []

    def _start_belief(self, world: World) -> list[str]:
        path = self.memory_path
        if path is None or not path.exists():
            self.agent.start_scene(Percept.of(world))
            return [f"memory: {path} (new file, written when you leave)"] if path is not None else []
        saved = read_belief(path)
        relations = sorted(world.relation_atoms())
        same = (saved.scene is not None and tuple(saved.memory.scene_objects) == world.objects
                and np.array_equal(saved.memory.scene_x, world.embeddings)
                and sorted(saved.scene.relations) == relations)
        if same:
            self.agent.belief = Belief.load(path)  # the saved scene exactly, its Δ included
            how = f"this scene continues (|Δ| = {len(self.agent.belief.delta)})"
        else:
            self.agent.belief = Belief.load(path, world.objects, world.embeddings, relations=relations)
            how = "continued in a new scene (Δ is empty)"
        b = self.agent.belief
        return [f"memory: {path} — {len(b.vocabulary)} words ({', '.join(b.vocabulary) or 'none'}), "
                f"{len(b.memory)} support entries; {how}"]

    def _scene_picture(self) -> Reply:
        world = self.world
        assert world is not None
        path = self._picture(f"scene-{world.scene_id + 1}.png", (), "")
        lines = [f"picture: {path}"]
        if self.view == "bird" and world.image is not None:
            bird = write_png(self._sim.render("bird"), self.out / f"scene-{world.scene_id + 1}-bird.png")
            lines.append(f"bird's-eye view: {bird}")
        return Reply(lines, picture=path)

    def _picture(self, name: str, pointed: Sequence[str], caption: str) -> Path:
        assert self.world is not None
        path = write_png(scene_picture(self.world, pointed, caption), self.out / name)
        self.last_picture = path
        return path

    def _show(self, path: Path) -> None:
        try:
            from IPython.display import Image, display
        except ImportError:
            return
        display(Image(filename=str(path)))

    # ---- leaving ---------------------------------------------------------------------------------
    def close(self) -> list[str]:
        """Save the memory (when a memory file was given) and release the simulator; returns what it did."""
        lines = []
        if self.memory_path is not None and self.agent.belief is not None:
            self.belief.save(self.memory_path)
            lines.append(f"saved the memory to {self.memory_path}")
        self._sim.close()
        return lines


def belief_table(b: Belief) -> list[str]:
    """Objects × symbols of CON_w_g(p(o) | b), * marking the atoms true in MAP_w_g(b); then Δ."""
    if not b.vocabulary:
        return ["the learner knows no words yet"]
    marg, mp = b.marginals("grounded"), b.map_assignment("grounded")
    width = max(6, *(len(p) for p in b.vocabulary))
    ow = max(len(o) for o in b.objects)
    lines = ["CON_w_g(p(o) | b)   * = true in the MAP model", " " * ow + "".join(f"  {p:>{width}}" for p in b.vocabulary)]
    for o in b.objects:
        cells = "".join(f"  {marg[f'{p}({o})']:>{width - 1}.3f}{'*' if mp.get(f'{p}({o})') else ' '}"
                        for p in b.vocabulary)
        lines.append(f"{o:<{ow}}{cells}")
    if b.delta:
        lines.append("Δ (this scene):")
        lines += [f"  {i}. {src or f}" for i, (f, src) in enumerate(b.delta, start=1)]
    return lines


def _first(exc: Exception) -> str:
    return (str(exc).strip().splitlines() or [""])[0]
