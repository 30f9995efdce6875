"""``itl chat``: teach the learner yourself — English at the keyboard, pointing by object ids.

Renders a scene (the top-down view with the object ids drawn on it, written to a PNG whose path is
printed), then reads your lines: tasks ("Show me the two dotted cubes."), answers to the learner's
questions ("Yes." / "No." / "Here it is. o3 o5"), feedback ("Correct." / "No. Here it is. o2" /
"No. This is a red cube. o4") and commands (:belief, :why o3 red, :program [all], :undo, :scene, :save, :quit,
:help).  The learner asks before acting when its dialogue policy says so (--question-policy eig, θ from
--theta or the thesis's) and plays move tasks ("Move the one red cube to the left of the one blue
cylinder."): after each pick or place, an empty line is silence, or correct it ("No. This is a red cube. o4").  With --memory FILE the learner's lifelong memory is loaded from FILE when it exists and saved
to it when you leave (Ctrl-D, Ctrl-C or :quit; atomic write); a FILE that cannot be written is refused
before the scene is drawn, and a save that fails keeps the session open (:save OTHER.json).

A new word one letter away from a word the chat knows ("yelow") is asked about first: "did you mean
'yellow'?"; answer yes or no (in a script, the next line answers it).

--script FILE: your lines from a file.  A script is a fixed sequence of replies, so write it for
--question-policy never: with eig the learner may ask where the script expected it to act (or act where it
expected a question); the script then stops at the first line that answers a move the learner did not
make, naming the file, the line and what the learner said.
"""

from __future__ import annotations

import argparse

from itl.analysis.readings import QUESTION_POLICIES
from itl.cli.config_options import add_deprecated

CHAT_QUESTION_POLICIES = QUESTION_POLICIES[:2]  # eig, never: a chat has no fixed policy (= itl.chat.policy.QUESTION_MODES)


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("chat", help="teach the learner yourself in English (terminal; --script for a file)",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--domain", choices=("blocks", "fruit"), default="blocks")
    p.add_argument("--objects", type=int, default=None, metavar="N", help="objects per scene: blocks 4-32 (above 16 on a larger stretch of the table), apples 4-10 (default: from the seed)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="seed of the first scene; :scene draws S+1, S+2, ... (default 0)")
    p.add_argument("--scene", default=None, metavar="SCENE.json",
                   help="start from a scene file (the one `itl scene` writes, or the logical form)")
    p.add_argument("--memory", default=None, metavar="FILE", help="lifelong memory: loaded if it exists, saved when you leave")
    p.add_argument("--agent", default="sem", metavar="NAME", help="learner preset: sem, base, mix1, mix2, corr (default sem)")
    p.add_argument("--a-referent", choices=("set", "member"), default="set",
                   help="'Show me a φ.': point at every satisfier (set, the thesis) or at one (member)")
    policy = p.add_argument("--question-policy", dest="questions", choices=CHAT_QUESTION_POLICIES, default="eig",
                            help="the learner asks before acting when the dialogue policy says so (eig, default) or "
                                 "never asks (never: use it for a --script of fixed replies)")
    add_deprecated(p, "--questions", policy)
    p.add_argument("--theta", default=None, metavar="FILE",
                   help="θ of the dialogue policy from a theta.json (itl train dialogue); default the thesis's "
                        "θ_sem = [0.2, 1.5], θ_base = [0.2, 1.0]")
    p.add_argument("--view", choices=("top", "bird"), default="top", help="bird also writes each scene's bird's-eye view")
    p.add_argument("--out", default="itl-chat", metavar="DIR", help="folder of the pictures (default itl-chat)")
    p.add_argument("--script", default=None, metavar="FILE",
                   help="read your lines from FILE instead of the keyboard (write it for --question-policy never; a line "
                        "that answers a move the learner did not make stops the script)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from itl.chat.terminal import interactive, main_thread_signals, prepare_line_editing, scripted

    if args.script is None:
        prepare_line_editing()
    from itl.chat.session import Session
    from itl.errors import ItlError

    if not args.out.strip():
        raise ItlError("--out is empty: name a folder for the pictures")
    if args.objects is not None:
        from itl.chat.stage import check_options

        check_options(args.domain, args.view, args.seed, args.objects)  # the scene limits, before anything starts
    theta = None
    if args.theta is not None:
        from itl.chat.policy import theta_from_file
        from itl.cli.dialogue_options import read_theta_file

        if args.questions == "never":
            raise ItlError("--theta is the dialogue policy's; it does nothing with --question-policy never")
        theta = theta_from_file(read_theta_file(args.theta), args.agent)
    if args.script is not None:
        from itl.inputs import read_text

        read_text(args.script, "script")  # an unreadable script fails before the scene is drawn
    with main_thread_signals():  # the renderer's threads must not take Ctrl-C (see main_thread_signals)
        session = Session(domain=args.domain, objects=args.objects, seed=args.seed, scene=args.scene,
                          memory=args.memory, agent=args.agent, view=args.view, out=args.out,
                          a_referent=args.a_referent, display=False, questions=args.questions, theta=theta)
    if args.script is not None:
        return scripted(session, args.script)
    return interactive(session)
