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
    p.add_argument("--mpe", action="store_true", help="print the most probable assignment of the probabilistic atoms")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from itl.inputs import read_text
    from itl.reasoning import Theory

    text = read_text(args.program, "program")
    th = Theory.from_problog(text)
    if args.mpe:
        assign, p = th.mpe()
        if args.format == "json":
            print(json.dumps({"assignment": assign, "probability": p}, indent=2))
        else:
            for atom, value in assign.items():
                print(f"{atom}:\t{'true' if value else 'false'}")
            print(f"probability:\t{p:.10g}")
        return 0
    marg = th.marginals()
    res = {q: marg[q] for q in th.queries}
    if args.format == "json":
        print(json.dumps(res, indent=2))
    else:
        width = max((len(q) for q in res), default=0)
        sys.stdout.write("".join(f"{q:>{width}}:\t{p:<10.8g}\n" for q, p in sorted(res.items())))
    return 0
