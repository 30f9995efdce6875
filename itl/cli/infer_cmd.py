"""``itl infer PROGRAM.pl``: exact marginals (or MPE) of a ProbLog program via the SDD fast path.

Output mirrors the ``problog`` command (``atom:<TAB>probability`` per query, sorted, 8 digits).  Only the reasoning
package is imported, never torch/mujoco, so this starts fast.
"""

from __future__ import annotations

import argparse
import json
import sys

MPE_HELP = ("as `problog mpe`: the most probable explanation of the relevant ground program (the probabilistic "
            "atoms the queries and evidence depend on; other facts and unused rules take no part); prints each "
            "query's truth in that world (queries true or false outright left out; with no queries, the relevant "
            "probabilistic facts), sorted, then its joint probability P(world, evidence) and the conditional "
            "P(world | evidence)")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("infer", help="exact inference on a ProbLog program (SDD fast path)")
    p.add_argument("program", help="ProbLog file (.pl); consult/use_module resolve against its folder")
    p.add_argument("--format", choices=["text", "json"], default="text")
    p.add_argument("--mpe", action="store_true", help=MPE_HELP)
    p.set_defaults(func=run)


def mpe_report(text: str, source: str | None = None) -> tuple[dict[str, bool], float, float]:
    """(what `problog mpe` prints, joint P(world, evidence), conditional P(world | evidence)).

    The world is the MPE of the relevant ground program; what is shown of it: the truth values of
    the queries whose grounding is not certain when the program has queries, otherwise its
    probabilistic facts and AD alternatives (never the internal ``choice(...)`` atoms of
    probabilistic rules)."""
    from itl.reasoning import Theory

    th = Theory.from_problog(text, source=source, relevant_only=True)
    world, conditional = th.mpe()
    joint = conditional * th.evidence_probability()
    if th.queries:
        shown = th.query_truth(world, certain=False)
    else:
        shown = {a: v for a, v in world.items() if not a.startswith("choice(")}
    return dict(sorted(shown.items())), joint, conditional


def run(args: argparse.Namespace) -> int:
    from itl.inputs import read_text
    from itl.reasoning import Theory

    text = read_text(args.program, "program")
    if args.mpe:
        shown, joint, conditional = mpe_report(text, args.program)
        if args.format == "json":
            print(json.dumps({"assignment": shown, "probability": joint, "conditional": conditional}, indent=2))
        else:
            for atom, value in shown.items():
                print(f"{atom}:\t{'true' if value else 'false'}")
            print(f"probability:\t{joint:.10g}\t(joint P(world, evidence), as `problog mpe` prints)")
            print(f"conditional:\t{conditional:.10g}\t(P(world | evidence))")
        return 0
    th = Theory.from_problog(text, source=args.program)
    marg = th.marginals()
    res = {q: marg[q] for q in th.queries}
    if args.format == "json":
        print(json.dumps(res, indent=2))
    else:
        width = max((len(q) for q in res), default=0)
        sys.stdout.write("".join(f"{q:>{width}}:\t{p:<10.8g}\n" for q, p in sorted(res.items())))
    return 0
