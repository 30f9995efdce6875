"""``itl episode``: one rearrangement conversation with the Panda really moving, as frames and a GIF."""

from __future__ import annotations

import argparse

from itl.analysis.readings import QUESTION_POLICIES, QUESTION_POLICY_ALIASES
from itl.cli.config_options import add_setting, question_policy
from itl.errors import ItlError
from itl.experiments.protocols.base import QUESTION_POLICY


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("episode", help="play one rearrangement task and record it (frames, captioned GIF)")
    p.add_argument("--domain", choices=["blocks", "fruit"], default="blocks")
    p.add_argument("--seed", type=int, default=0, help="blocks: scene and task; fruit: environment (seed mod 4)")
    p.add_argument("--executed", action="store_true",
                   help="the Panda carries out every pick and place by IK under physics (else kinematic moves)")
    p.add_argument("--agent", choices=["sem", "base", "corr"], default="sem")  # the chapter-6 agents
    add_setting(p, "--question-policy", choices=QUESTION_POLICIES, type=question_policy(QUESTION_POLICY_ALIASES),
                   help="π_sem / π_base ask by the EIG policy with the thesis's θ (default), never, or by a fixed "
                        "policy (r_direct, r_indirect once)")
    p.add_argument("--view", choices=["bird", "side", "top"], default="bird")
    p.add_argument("--out", required=True, help="output folder: frames/, episode.gif, conversation.txt")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from itl.experiments.run.episode import run_episode

    if args.seed < 0:
        raise ItlError(f"--seed must be a non-negative integer, got {args.seed}")
    if not args.out.strip():
        raise ItlError("--out is empty: name an output folder")
    s = run_episode(args.domain, args.seed, args.out, executed=args.executed, agent_name=args.agent,
                    view=args.view, questions=args.question_policy or QUESTION_POLICY.default)
    print(f"{s['task']}  →  reward {s['reward']:g}, {'done' if s['correct'] else 'not done'} after "
          f"{s['attempts']} correction(s)")
    print(f"wrote {args.out}/episode.gif ({s['frames']} frames, {s['bytes'] / 1e6:.2f} MB), frames/, conversation.txt")
    return 0
