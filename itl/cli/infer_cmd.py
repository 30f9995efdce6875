"""``itl infer PROGRAM.pl``: exact marginals (or MPE) of a ProbLog program via the SDD fast path.

Output mirrors the ``problog`` command (``atom:<TAB>probability`` per query, sorted, 8 digits).  Only the reasoning
package is imported, never torch/mujoco, so this starts fast.
"""

from __future__ import annotations

import argparse
import json
import sys


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("infer", help="exact inference on a ProbLog program (SDD fast path)")
    p.add_argument("program", help="ProbLog file (.pl)")
    p.add_argument("--format", choices=["text", "json"], default="text")
    p.add_argument("--mpe", action="store_true", help="print the most probable assignment of the probabilistic atoms "
                   "(sorted), its joint probability with the evidence (as `problog mpe`) and its conditional")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from itl.inputs import read_text
    from itl.reasoning import Theory

    text = read_text(args.program, "program")
    th = Theory.from_problog(text, source=args.program)
    if args.mpe:
        assign, conditional = th.mpe()
        assign = dict(sorted(assign.items()))
        joint = conditional * th.evidence_probability()  # P(assignment, evidence), what `problog mpe` prints
        if args.format == "json":
            print(json.dumps({"assignment": assign, "probability": joint, "conditional": conditional}, indent=2))
        else:
            for atom, value in assign.items():
                print(f"{atom}:\t{'true' if value else 'false'}")
            print(f"probability:\t{joint:.10g}\t(joint P(assignment, evidence), as `problog mpe` prints)")
            print(f"conditional:\t{conditional:.10g}\t(P(assignment | evidence))")
        return 0
    marg = th.marginals()
    res = {q: marg[q] for q in th.queries}
    if args.format == "json":
        print(json.dumps(res, indent=2))
    else:
        width = max((len(q) for q in res), default=0)
        sys.stdout.write("".join(f"{q:>{width}}:\t{p:<10.8g}\n" for q, p in sorted(res.items())))
    return 0
