"""A teaching session with a person: the core that the terminal chat and notebooks share.

    s = Session(seed=3)                       # a MuJoCo blocks scene; the learner knows no word
    s.say("Show me the two dotted cubes.")    # -> the learner's reply (and a picture of its pointing)
    s.say("No. Here it is. o1 o4")
    s.say(":belief")                          # what it now believes

The person's words go through the same parser and semantic analyses as the simulated teacher's,
and the conversation runs through the experiments' one rollout, environment and
:class:`~itl.interaction.agent.Agent`, with a :class:`~itl.chat.teacher.HumanTeacher` behind the Teacher
protocol (:mod:`~itl.chat.conversation`).  Scores come from the person: "Correct." is the judgement; there is no
F1, since no ground truth is consulted.

"Move r1 <rel> r2." is played by the learner's own
:class:`~itl.interaction.move_session.MoveSession` (the experiments' code): it plans from its MAP
model, each pick / place is carried out in the world and shown, and the person stays silent (an empty
line) or corrects ("No. This is a red cube. o4"); a correction undoes the move, the learner updates with
ζ and tries again, at most 5 times.

Input the session cannot use (unknown object, ungrammatical English, pointing missing or where none
belongs, an answer when the learner asked nothing, a reply that contradicts what was said before)
gets one line saying why and what is accepted, and changes nothing: the belief, the conversation
state and the files stay as they were.

The session owns its helpers: the scenes and pictures (:mod:`~itl.chat.stage`), the memory file
(:mod:`~itl.chat.memory`), the ``:commands`` (:mod:`~itl.chat.commands`) and how it shows itself
(:mod:`~itl.chat.summary`), the turns of the conversation (:mod:`~itl.chat.conversation`); here is what
reads the person's lines.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from itl.belief.state import Belief
from itl.chat.commands import run_command
from itl.chat.conversation import Conversation
from itl.chat.memory import Memory
from itl.chat.policy import chat_policy
from itl.chat.reading import FORMS, ChatInputError, read_message, split_pointing
from itl.chat.reply import Reply, SessionClosed, first_line, refused
from itl.chat.stage import Stage, check_options, present_opening
from itl.chat.summary import summary, summary_html, summary_text
from itl.chat.teacher import HumanTask, HumanTeacher
from itl.chat.typos import Typo, find_typo, known_words, message_symbols, yes_or_no
from itl.chat.undo import take_back
from itl.errors import InconsistentEvidence
from itl.inputs import MAX_EXPRESSION_CHARS
from itl.interaction.actions import Pick, Place
from itl.interaction.agent import Agent, agent_spec
from itl.interaction.question_policy import QuestionPolicy
from itl.interaction.turns import ReplyError
from itl.interaction.world import World
from itl.language.lexicon import Lexicon
from itl.language.messages import Finished, Message, Move, Put, ShowMe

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
        spec = agent_spec(agent)
        self._new_agent = lambda: Agent.make(agent, a_referent=a_referent, questions=policy if policy is not None
                                             else chat_policy(questions, spec, theta, a_referent))
        self.stage = Stage(domain, objects, seed, view, out, display)
        self.typo: Typo | None = None  # a line held back by "did you mean …?", until yes or no
        self._new_words: set[str] = set()  # words the person confirmed are new (not asked again)
        self.closed = False
        self._scene = scene
        self._said: list[str] = []  # the person's lines that changed the lesson, in order (what :undo replays)
        self._memory_at_start = self.memory.text()  # the file as it was (a :save may overwrite it; :undo replays)
        self.opening = self.stage.scene_picture(self._begin(self.memory.path))
        if self.stage.display:
            present_opening(self.opening, self._show)

    def _begin(self, memory: Path | None) -> list[str]:
        """A new learner, conversation and first scene, the learner's memory loaded from ``memory``."""
        self.agent = self._new_agent()
        self.lexicon = Lexicon.default(self.stage.domain)
        self.conversation = Conversation(self.agent, self.stage, self.lexicon)
        world, lines = self.stage.first_scene(self._scene)
        self.lexicon = self.conversation.lexicon = Lexicon.default(self.stage.domain)  # the scene file's domain
        arrange = self.stage.sim.arranged if not self.stage.logical else None
        loaded, table = self.memory.start_belief(self.agent, world, arrange, memory)
        if table is not world:  # the scene as the learner left it (a move task): its objects put back
            self.stage.enter(table)
        return lines + loaded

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

    @property
    def policy(self) -> QuestionPolicy:
        """The learner's question policy (its ``last`` decision laid open)."""
        return self.agent.questions

    @property
    def pending(self) -> Message | Pick | Place | None:
        """The learner's last message, awaiting a reply."""
        return self.conversation.pending

    @property
    def task(self) -> HumanTask | None:
        return self.conversation.task

    @property
    def asked(self) -> list[Message]:
        """This task's questions."""
        return self.agent.asked

    @property
    def judged(self) -> int:
        return self.conversation.judged

    @property
    def correct(self) -> int:
        return self.conversation.correct

    @property
    def reward(self) -> float:
        return self.conversation.reward

    @property
    def env(self) -> Any:
        return self.conversation.env

    @property
    def teacher(self) -> HumanTeacher:
        return self.conversation.teacher

    @property
    def _tasks(self) -> list[HumanTask]:
        return self.conversation.tasks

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
            return refused(f"the learner has finished the task; answer with {self.conversation.expected(self.pending)}")
        if not line or line.lower() == SILENCE:
            if self.awaits_silence:
                line = ""
            else:
                return Reply() if not line else refused("the learner is not waiting for silence; "
                                                        "silence answers a pick or a place")
        try:
            if not line:
                reply = self.conversation.reply(None)
            else:
                reply = run_command(self, line) if line.startswith(":") else self._message(line)
        except (ChatInputError, ReplyError) as exc:
            return refused(str(exc))
        except InconsistentEvidence as exc:
            return refused(f"that contradicts what you said before in this scene ({first_line(exc)}); "
                           "nothing was updated")
        if reply.accepted and self.typo is None and (not line.startswith(":") or line.lower().startswith(":scene")):
            self._said.append(line)
        if reply.picture is not None and self.stage.display and self._show(reply.picture):
            shown = f"picture: {reply.picture}"  # the image is inline: its path is not repeated under it
            reply.lines = [ln for ln in reply.lines if ln.strip() != shown]
        return reply

    def undo(self) -> Reply:
        """``:undo``: take back the person's last line and all it caused (:func:`~itl.chat.undo.take_back`)."""
        return take_back(self)

    def _show(self, path: Path) -> bool:
        """Show the picture inline (in a notebook); whether it was shown."""
        return self.stage.show(path)

    @property
    def awaits_silence(self) -> bool:
        """Whether the learner's last step was a pick or a place, which silence (an empty line) accepts."""
        return isinstance(self.pending, Pick | Place)

    def _message(self, line: str) -> Reply:
        hint = FORMS if self.pending is None else f"{self.conversation.expected(self.pending)}, or a new task"
        message = read_message(line, self.objects, self.lexicon, hint)
        typo = self._typo_in(line, message)
        if typo is not None:
            self.typo = typo
            return Reply([typo.question])
        if isinstance(message, ShowMe | Move | Put):
            return self.conversation.start(message)
        if self.pending is None:
            raise ChatInputError("the learner has not asked or answered anything to reply to; give a task first, "
                                 "e.g. 'Show me the one red cube.'")
        return self.conversation.reply(message)

    def _typo_in(self, line: str, message: Message) -> Typo | None:
        """A new word of ``message`` that is one edit from a known word (see :mod:`itl.chat.typos`)."""
        learned = set(self.belief.vocabulary)
        new = message_symbols(message) - learned - set(self.lexicon.symbols()) - self._new_words
        if not new:
            return None
        body, _ = split_pointing(line, self.objects)
        return find_typo(line, body, new, known_words(self.lexicon, learned))

    def say_text(self, said: Message | Pick | Place) -> str:
        """How the chat shows one of the learner's messages or moves."""
        return self.conversation.say_text(said)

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
        lines = self.memory.close(self.agent.belief, self.stage.out, self.stage.table())
        self.stage.close()
        self.closed = True
        return lines
