"""``itl infer [TASK] PROGRAM.pl``: exact marginals (or MPE) of a ProbLog program via the SDD fast path.

It speaks the ``problog`` command's language: the task word ``mpe`` before the file (``itl infer mpe FILE``, as
``problog mpe FILE``), ``--format prolog``, ``-o FILE`` and ``--propagate-evidence`` /
``--dont-propagate-evidence``, with the same output: ``atom:<TAB>probability`` per query, sorted, 8 digits;
``problog_result(atom, p).`` per query; for ``mpe`` the query literals of the world then ``% Probability: p``.
Only the reasoning package is imported, never torch/mujoco, so this starts fast.
"""

from __future__ import annotations

import argparse
import json
import os
import sys

MPE_HELP = ("itl's own MPE report (the task word `mpe` prints exactly what `problog mpe` prints): the most probable "
            "explanation of the relevant ground program (the probabilistic atoms the queries and evidence depend "
            "on; other facts and unused rules take no part); prints each query's truth in that world (queries true "
            "or false outright left out; with no queries, the relevant probabilistic facts), sorted, then its joint "
            "probability P(world, evidence) and the conditional P(world | evidence)")
#: ProbLog's other task words, each answered by the ``problog`` command only
OTHER_TASKS = ("sample", "map", "explain", "ground", "lfi", "dt", "bn")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("infer", help="exact inference on a ProbLog program (SDD fast path), as the `problog` command")
    p.add_argument("words", nargs="+", metavar="[mpe] PROGRAM",
                   help="ProbLog file (.pl; consult/use_module resolve against its folder), optionally after "
                        "ProbLog's task word `mpe` (as `problog mpe FILE`)")
    p.add_argument("--format", choices=["text", "json", "prolog"], default="text",
                   help="text: as `problog FILE`; prolog: as `problog --format prolog FILE` "
                        "(`problog_result(atom, p).`); json: itl's (for mpe: the world, joint and conditional)")
    p.add_argument("-o", "--output", metavar="FILE", help="write the answer to FILE instead of stdout")
    p.add_argument("--propagate-evidence", dest="propagate_evidence", action="store_const", const=True,
                   default=None, help="fix what the evidence determines before grounding the queries (the default, "
                                      "as `problog`)")
    p.add_argument("--dont-propagate-evidence", dest="propagate_evidence", action="store_const", const=False,
                   help="ground the queries without evidence propagation (as `problog --dont-propagate-evidence`: "
                        "query instances the evidence rules out are listed, at 0)")
    p.add_argument("--mpe", action="store_true", help=MPE_HELP)
    p.set_defaults(func=run, words_dest="words")


def task_and_program(words: list[str]) -> tuple[str, str]:
    """(task, program) from ``[TASK] PROGRAM``; ItlError for a task itl does not answer (naming what does)."""
    from itl.errors import ItlError

    if len(words) == 1:
        return "probability", words[0]
    if len(words) > 2:
        raise ItlError(f"takes one program file, optionally after the task word mpe; got {' '.join(words)}")
    task, program = words
    if task == "mpe":
        return task, program
    if task in OTHER_TASKS:
        raise ItlError(f"ProbLog's task {task!r} is not itl's (itl computes exact marginals and the MPE): "
                       f"use `problog {task} {program}`; `itl infer {program}` gives the exact marginals")
    raise ItlError(f"unknown task {task!r} before {program!r}: itl infer answers `itl infer FILE` (marginals) and "
                   "`itl infer mpe FILE`")


def query_marginals(text: str, source: str | None = None, propagate_evidence: bool = True) -> dict[str, float]:
    """P(q | evidence) per query, in the program's query order, as the ``problog`` command computes them.

    Only the relevant ground program is compiled (the probabilistic atoms the queries and evidence depend
    on), as ProbLog does: the other facts cannot change these numbers, and a file of many facts loads in
    time linear in its size."""
    from itl.reasoning import Theory

    th = Theory.from_problog(text, source=source, relevant_only=True, propagate_evidence=propagate_evidence)
    marg = th.marginals()
    return {q: marg[q] for q in th.queries}


def mpe_report(text: str, source: str | None = None) -> tuple[dict[str, bool], float, float]:
    """(what `problog mpe` prints, joint P(world, evidence), conditional P(world | evidence)).

    The world is the MPE of the relevant ground program; what is shown of it, in the program's query order:
    the truth values of the queries whose grounding is not certain when the program has queries, otherwise
    its probabilistic facts and AD alternatives (never the internal ``choice(...)`` atoms of
    probabilistic rules)."""
    from itl.reasoning import Theory

    th = Theory.from_problog(text, source=source, relevant_only=True)
    world, full = th._mpe_world()
    if th.queries:
        shown = th._query_truth(full, certain=False)
    else:
        shown = dict(world.assignment)
    return shown, world.probability, world.conditional


def mpe_text(shown: dict[str, bool], joint: float) -> str:
    """``problog mpe``'s output: each shown atom, ``\\+atom`` when false, then ``% Probability: p``."""
    lines = [atom if value else f"\\+{atom}" for atom, value in shown.items()]
    return "".join(f"{line}\n" for line in lines) + f"% Probability: {joint:.10g}\n"


def marginals_text(res: dict[str, float], fmt: str) -> str:
    """The ``problog`` command's output of the marginals (text: sorted, aligned, 8 digits; prolog: in query
    order, full floats)."""
    if fmt == "prolog":
        return "".join(f"problog_result({q}, {p!r}).\n" for q, p in res.items())
    if fmt == "json":
        return json.dumps(res, indent=2) + "\n"
    if not res:
        return "\n"  # (`problog` prints an empty line for a program without queries)
    width = max(len(q) for q in res)
    return "".join(f"{q:>{width}}:\t{p:<10.8g}\n" for q, p in sorted(res.items()))


def run(args: argparse.Namespace) -> int:
    from itl.errors import ItlError
    from itl.inputs import read_text

    task, program = task_and_program(args.words)
    if args.mpe:
        if task == "mpe":
            raise ItlError("give the task word mpe or --mpe, not both")
        task = "itl-mpe"
    if task != "probability":
        if args.propagate_evidence is not None:
            raise ItlError("the MPE takes no --propagate-evidence / --dont-propagate-evidence (`problog mpe` grounds "
                           "the relevant program without propagation)")
        if args.format == "prolog":
            raise ItlError("the MPE has no --format prolog (`problog mpe` has none); use text or json")
    text = read_text(program, "program")
    if task == "probability":
        res = query_marginals(text, program, args.propagate_evidence is not False)
        out = marginals_text(res, args.format)
    else:
        shown, joint, conditional = mpe_report(text, program)
        if args.format == "json":
            out = json.dumps({"assignment": dict(sorted(shown.items())), "probability": joint,
                              "conditional": conditional}, indent=2) + "\n"
        elif task == "mpe":
            out = mpe_text(shown, joint)
        else:
            out = "".join(f"{atom}:\t{'true' if value else 'false'}\n" for atom, value in sorted(shown.items()))
            out += (f"probability:\t{joint:.10g}\t(joint P(world, evidence), as `problog mpe` prints)\n"
                    f"conditional:\t{conditional:.10g}\t(P(world | evidence))\n")
    write_output(out, args.output)
    return 0


def write_output(text: str, path: str | None) -> None:
    """The answer on stdout, or in ``path`` whole (written once the answer is complete: an error leaves no
    partial file)."""
    if path is None:
        sys.stdout.write(text)
        return
    tmp = f"{path}.itl-tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)
