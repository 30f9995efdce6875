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
ζ and tries again, at most 5 times.

Input the session cannot use (unknown object, ungrammatical English, pointing missing or where none
belongs, an answer when the learner asked nothing, a reply that contradicts what was said before)
gets one line saying why and what is accepted, and changes nothing: the belief, the conversation
state and the files stay as they were.

The session owns its helpers: the scenes and pictures (:mod:`~itl.chat.stage`), the memory file
(:mod:`~itl.chat.memory`), the ``:commands`` (:mod:`~itl.chat.commands`) and how it shows itself
(:mod:`~itl.chat.summary`); here are the turns of the conversation.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from itl.analysis.task import task_theory
from itl.belief.state import Belief
from itl.chat.commands import run_command
from itl.chat.feedback import feedback_formula, move_correction_formula
from itl.chat.memory import Memory
from itl.chat.policy import QuestionPolicy, answer_formula, default_policy
from itl.chat.reading import FORMS, ChatInputError, read_message, split_pointing
from itl.chat.reply import Reply, SessionClosed, first_line, refused
from itl.chat.stage import Stage, check_options, present_opening
from itl.chat.summary import summary, summary_html, summary_text
from itl.chat.teacher import HumanTask, HumanTeacher, ReplyError, check_reply, expected_replies
from itl.chat.typos import Typo, find_typo, known_words, message_symbols, yes_or_no
from itl.errors import InconsistentEvidence
from itl.inputs import MAX_EXPRESSION_CHARS
from itl.interaction.actions import Pick, Place
from itl.interaction.agent import Agent
from itl.interaction.env import make_env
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
from itl.logic.semantics import is_referent_set

__all__ = ["Reply", "Session", "SessionClosed"]

SILENCE = "(silence)"  # what an empty line means after a pick or a place (also accepted typed)


class Session:
    """A person teaching one learner, scene after scene; see the module docstring.

    Parameters: ``domain`` blocks | fruit, ``objects`` per scene (default from the seed), ``seed`` of the
    first scene (``:scene`` draws seed+1, seed+2, …), ``scene`` a scene file instead (``itl scene``
    output or the logical form), ``memory`` a memory file to continue from and save to, ``agent`` a
    preset (sem, base, mix1, mix2, corr), ``questions`` eig (the dialogue policy) | never,
    ``theta`` {decision analysis: θ} for the policy (default the thesis's), ``view`` top | bird (bird also writes the bird's-eye view of
    each scene), ``out`` folder of the pictures (default: a temporary folder), ``policy`` the question
    policy (:mod:`itl.chat.policy`), ``a_referent`` the reading of "Show me a φ." (set | member),
    ``display`` show pictures inline (default: when running in a Jupyter kernel).

    A memory file that cannot be written is refused here, before the scene is drawn.  With ``display``
    the session shows its scene when it starts (the description, then the picture), and a reply's
    picture is shown inline instead of its path.  ``repr(session)`` (and the notebook's HTML view)
    says the scene, the words, |Δ|, the tasks, the memory file and what the session waits for.
    A line with a new word one edit from a known one is answered "did you mean …?" (see :meth:`say`).
    """

    def __init__(self, *, domain: str = "blocks", objects: int | None = None, seed: int = 0,
                 scene: str | Path | None = None, memory: str | Path | None = None, agent: str = "sem",
                 view: str = "top", out: str | Path | None = None, policy: QuestionPolicy | None = None,
                 a_referent: str = "set", display: bool | None = None, questions: str = "eig",
                 theta: Mapping[str, Sequence[float]] | None = None):
        check_options(domain, view, seed, objects)
        self.memory = Memory(memory)  # a file that cannot be written is refused before anything starts
        self.agent = Agent.make(agent, a_referent=a_referent)
        self.policy: QuestionPolicy = policy if policy is not None else default_policy(questions, theta)
        move_policy = getattr(self.policy, "move_policy", None)  # move tasks decide by the same policy
        if move_policy is not None:
            self.agent.question_policy = move_policy(self.agent)
        self.teacher = HumanTeacher()
        self.stage = Stage(domain, objects, seed, view, out, display)
        self._tasks: list[HumanTask] = []
        # a rearranged scene stays as the learner left it: the person sees the result and goes on from there
        self.env = make_env(Stream(self.stage.worlds, self._tasks), self.teacher, restore=False)
        self.task: HumanTask | None = None
        self.pending: Message | Pick | Place | None = None  # the learner's last message, awaiting a reply
        self.asked: list[Message] = []  # this task's questions
        self.turn = 0
        self.judged = self.correct = 0
        self.reward = 0.0
        self._hinted = False
        self.typo: Typo | None = None  # a line held back by "did you mean …?", until yes or no
        self._new_words: set[str] = set()  # words the person confirmed are new (not asked again)
        self.closed = False
        world, lines = self.stage.first_scene(scene)
        self.lexicon = Lexicon.default(self.stage.domain)  # the scene file's domain, if it gives one
        self.opening = self.stage.scene_picture(lines + self.memory.start_belief(self.agent, world))
        if self.stage.display:
            present_opening(self.opening, self._show)

    # ---- the state ------------------------------------------------------------------------------
    @property
    def belief(self) -> Belief:
        assert self.agent.belief is not None
        return self.agent.belief

    @property
    def objects(self) -> tuple[str, ...]:
        return self.belief.objects

    @property
    def world(self) -> World | None:
        """The scene on the table."""
        return self.stage.world

    @property
    def last_picture(self) -> Path | None:
        return self.stage.last_picture

    @property
    def memory_path(self) -> Path | None:
        """The memory file (``:save FILE`` makes FILE it after the memory file could not be written)."""
        return self.memory.path

    @property
    def save_failed(self) -> bool:
        """close() could not write the memory file (the memory went to the pictures' folder)."""
        return self.memory.save_failed

    # ---- one line from the person ---------------------------------------------------------------
    def say(self, text: str) -> Reply:
        """The person says ``text`` (English or a ``:command``; an empty line is silence after a pick or
        place); returns the session's reply.

        A line whose new word is one edit from a known word ("yelow") is held back: the reply is
        "did you mean 'yellow'?", and the next ``say("yes")`` uses the line with the known word,
        ``say("no")`` the line as written ('yelow' a new word).  Other lines are refused until then
        (``:commands`` still work).  After :meth:`close`, ``say`` raises :class:`SessionClosed`."""
        if self.closed:
            raise SessionClosed("this session is closed (its memory saved, its simulator released); "
                                "start a new Session to go on teaching")
        if len(text) > MAX_EXPRESSION_CHARS:
            return refused(f"the line has {len(text):,} characters, above the input limit of "
                           f"{MAX_EXPRESSION_CHARS:,}; nothing was read")
        self.memory.quit_saved = False  # a line after :quit changes the lesson again: close() saves it
        line = text.strip()
        if self.typo is not None and not line.startswith(":"):
            answer = yes_or_no(line)
            if answer is None:
                return refused(f"first answer yes or no: {self.typo.question}")
            typo, self.typo = self.typo, None
            if not answer:
                self._new_words.add(typo.word.lower())
            line = typo.corrected if answer else typo.line
        if not line and isinstance(self.pending, Finished):
            return refused(f"the learner has finished the task; answer with {expected_replies(self.pending)}")
        if not line or line.lower() == SILENCE:
            if self.awaits_silence:
                line = ""
            else:
                return Reply() if not line else refused("the learner is not waiting for silence; "
                                                        "silence answers a pick or a place")
        try:
            if not line:
                reply = self._move_reply(None)
            else:
                reply = run_command(self, line) if line.startswith(":") else self._message(line)
        except (ChatInputError, ReplyError) as exc:
            return refused(str(exc))
        except InconsistentEvidence as exc:
            return refused(f"that contradicts what you said before in this scene ({first_line(exc)}); "
                           "nothing was updated")
        if reply.picture is not None and self.stage.display and self._show(reply.picture):
            shown = f"picture: {reply.picture}"  # the image is inline: its path is not repeated under it
            reply.lines = [ln for ln in reply.lines if ln.strip() != shown]
        return reply

    def _show(self, path: Path) -> bool:
        """Show the picture inline (in a notebook); whether it was shown."""
        return self.stage.show(path)

    @property
    def awaits_silence(self) -> bool:
        """Whether the learner's last step was a pick or a place, which silence (an empty line) accepts."""
        return isinstance(self.pending, Pick | Place)

    def _message(self, line: str) -> Reply:
        hint = FORMS if self.pending is None else f"{expected_replies(self.pending)}, or a new task"
        message = read_message(line, self.objects, self.lexicon, hint)
        typo = self._typo_in(line, message)
        if typo is not None:
            self.typo = typo
            return Reply([typo.question])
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

    def _typo_in(self, line: str, message: Message) -> Typo | None:
        """A new word of ``message`` that is one edit from a known word (see :mod:`itl.chat.typos`)."""
        learned = set(self.belief.vocabulary)
        new = message_symbols(message) - learned - set(self.lexicon.symbols()) - self._new_words
        if not new:
            return None
        body, _ = split_pointing(line, self.objects)
        return find_typo(line, body, new, known_words(self.lexicon, learned))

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
            picture = self.stage.picture(f"turn-{self.turn:03d}.png", said.pointing, f"learner: {render(said, self.lexicon)}")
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
            picture = self.stage.picture(f"turn-{self.turn:03d}.png", pointed, f"learner: {text}")
            lines += [f"learner: {text}", f"         picture: {picture}"]
            if isinstance(said, Pick | Place) and not self._hinted:
                self._hinted = True  # once a session: how to stay silent
                lines.append("         (an empty line if that is right, or 'No. This is R. oN')")
            return Reply(lines, said=said, picture=picture)

    def say_text(self, said: Message | Pick | Place) -> str:
        """How the chat shows one of the learner's messages or moves."""
        return self._say_text(said)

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

    # ---- how a session shows itself, leaving -----------------------------------------------------
    def summary(self) -> list[tuple[str, str]]:
        """(what, value) rows: the scene, the vocabulary, Δ, the tasks, the memory, what is awaited."""
        return summary(self)

    def __repr__(self) -> str:
        return summary_text(self)

    def _repr_html_(self) -> str:
        return summary_html(self)

    def close(self) -> list[str]:
        """Save the memory (when a memory file was given) and release the simulator; returns what it did.

        If the memory file cannot be written, the memory goes to the pictures' folder instead
        (``memory.json`` there), so the lesson is not lost; :attr:`save_failed` says so."""
        if self.closed:
            return []
        lines = self.memory.close(self.agent.belief, self.stage.out)
        self.stage.close()
        self.closed = True
        return lines
