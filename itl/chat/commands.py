"""The chat's ``:commands``: what the learner believes and why, its program, a new scene, the picture,
saving the memory, leaving.  Each takes the session and the rest of the line and returns the reply;
a command that cannot be carried out raises :class:`~itl.chat.reading.ChatInputError` or is refused,
and changes nothing.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from itl.belief.state import Belief
from itl.chat.memory import fallback_path, write_memory
from itl.chat.program_view import short_program, whole_program
from itl.chat.reading import ChatInputError
from itl.chat.reply import Reply, refused
from itl.chat.role import ChatSession
from itl.interaction.env import Percept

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
             :program [all]       the belief as a ProbLog program (short; all: every line)
             :undo                take back your last message and what followed from it
             :scene [SEED]        a new scene (the memory persists, Δ resets)
             :picture             draw the current scene again
             :save [FILE]         write the memory (atomic); also on :quit, Ctrl-D, Ctrl-C with --memory
             :quit                leave (also Ctrl-D, Ctrl-C)"""

NO_ARGUMENT = ("help", "belief", "picture", "undo", "quit", "exit", "q")


def run_command(session: ChatSession, line: str) -> Reply:
    """Carry out the ``:command`` of ``line`` (its name in any case, then its argument)."""
    name, _, rest = line[1:].partition(" ")
    name, rest = name.lower(), rest.strip()
    commands: dict[str, Callable[[ChatSession, str], Reply]] = {
        "help": lambda s, r: Reply(HELP.splitlines()), "belief": lambda s, r: Reply(belief_table(s.belief)),
        "why": why, "program": program, "undo": lambda s, r: s.undo(),
        "scene": new_scene, "picture": lambda s, r: s.stage.scene_picture(),
        "save": save, "quit": leave, "exit": leave, "q": leave,
    }
    if name not in commands:
        raise ChatInputError(f"unknown command ':{name}'; commands: :belief, :why o3 red, :program [all], :undo, "
                             ":scene, :picture, :save, :quit, :help")
    if rest and name in NO_ARGUMENT:
        raise ChatInputError(f":{name} takes no argument")
    return commands[name](session, rest)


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


def program(session: ChatSession, rest: str) -> Reply:
    """``:program`` (the short view) or ``:program all`` (every line): the belief as a ProbLog program."""
    if rest.lower() not in ("", "all"):
        raise ChatInputError(f":program takes no argument or 'all', not {rest!r}")
    view = whole_program if rest else short_program
    return Reply(view(session.belief))


def why(session: ChatSession, rest: str) -> Reply:
    """``:why o3 red`` (or ``:why red(o3)``): where the numbers of one atom come from."""
    words = rest.replace("(", " ").replace(")", " ").replace(",", " ").split()
    if len(words) < 2:
        raise ChatInputError("say which atom: ':why o3 red' (or ':why red(o3)')")
    obj = next((w for w in words if w in session.objects), None)
    if obj is None:
        raise ChatInputError(f"no object among {' '.join(words)!r}: the scene has {', '.join(session.objects)}")
    symbol = "_".join(w.lower() for w in words if w != obj)
    if symbol not in session.belief.vocabulary:
        known = ", ".join(session.belief.vocabulary) or "none yet"
        raise ChatInputError(f"the learner does not know the word {symbol!r} (it knows: {known})")
    return Reply(str(session.belief.explain(f"{symbol}({obj})")).splitlines())


def new_scene(session: ChatSession, rest: str) -> Reply:
    """``:scene [SEED]``: a new simulated scene; the task in progress is dropped, Δ resets, the memory stays."""
    stage = session.stage
    if rest and not rest.isdigit():
        raise ChatInputError(f":scene takes a non-negative integer seed, not {rest!r}")
    if stage.logical:
        raise ChatInputError(":scene draws simulated scenes, but this chat started from a logical scene file, "
                             "whose objects the learner sees as label codes, not the simulator's features; "
                             "start a new chat (without --scene, or with a file of `itl scene`) for other scenes")
    seed = int(rest) if rest else stage.next_seed
    world = stage.sim.world(stage.world.scene_id + 1, seed)  # type: ignore[union-attr]
    dim = session.belief.memory.dim
    if world.embeddings.shape[1] != dim:  # e.g. a memory file of another featurizer: refuse before changing
        raise ChatInputError(f":scene: the new scene's features have dimension {world.embeddings.shape[1]}, "
                             f"the learner's memory {dim}; the scene is not changed")
    stage.scene_seed = seed
    stage.next_seed = seed + 1
    lines = session.conversation.leave_scene()
    stage.enter(world)
    session.agent.start_scene(Percept.of(world))  # Δ resets; vocabulary and support memory persist
    return stage.scene_picture([*lines, f"new scene (seed {seed}): {len(world.objects)} objects "
                                         f"{', '.join(world.objects)}; Δ is empty, the memory is kept"])


def save(session: ChatSession, rest: str) -> Reply:
    """``:save [FILE]``: write the memory; a file that works after the memory file failed becomes it."""
    memory = session.memory
    path = Path(rest) if rest else memory.path
    if path is None:
        raise ChatInputError("no memory file: start with --memory FILE or say ':save FILE'")
    problem = write_memory(session.belief, path, session.stage.table())
    if problem is not None:
        if path == memory.path:
            memory.failed = True
        return refused(f"{problem}; nothing was written and the session goes on: save elsewhere with "
                       f"':save FILE' (e.g. ':save {fallback_path(session.stage.out)}')")
    lines = [f"saved the memory to {path}"]
    if memory.failed and path != memory.path:
        lines.append(f"(the memory file is now {path}: :quit saves there)")
        memory.path, memory.failed = path, False
    elif path == memory.path:
        memory.failed = False
    return Reply(lines)


def leave(session: ChatSession, rest: str) -> Reply:
    """``:quit`` (``:exit``, ``:q``): save the memory and leave; if it cannot be saved, stay."""
    memory = session.memory
    if memory.path is None:
        return Reply(quit=True)
    problem = write_memory(session.belief, memory.path, session.stage.table())
    if problem is not None:  # leaving now would lose the lesson
        memory.failed = True
        return refused(f"{problem}; the session stays open so that the lesson is not lost: ':save FILE' "
                       f"(e.g. ':save {fallback_path(session.stage.out)}') saves it there and makes it the memory "
                       f"file, then ':quit'")
    memory.quit_saved = True
    return Reply([f"saved the memory to {memory.path}"], quit=True)
