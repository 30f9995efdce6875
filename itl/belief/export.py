"""The belief as a ProbLog program: the display form and the self-contained, runnable form.

``program()`` shows the grounded atoms in DeepProbLog notation (``nn(grounder, [o3]) :: red(o3).``),
which explains where the numbers come from but is not a program any engine here runs; a comment at the
top says so.  ``program(resolved=True)`` / ``to_problog()`` resolve them to the numbers the engine
compiles and add a ``query/1`` per atom of ``b.marginals()``, so ``problog FILE`` and ``itl infer FILE``
print the belief's marginals.
"""

from __future__ import annotations

import os
from typing import Any

from itl.belief.program import base_program, render_delta

DISPLAY_NOTE = ("display only: 'nn(grounder, [o]) :: p(o).' is DeepProbLog notation for the prototype network's "
                "output; b.to_problog() / b.program(resolved=True) give the runnable program")


def _header(b: Any) -> str:
    s = b._s
    return (f"itl belief program — objects {', '.join(b.objects)}; vocabulary "
            f"{', '.join(b.vocabulary) or '(none)'}; tau = {s.config.tau} nats")


def query_lines(b: Any, kind: str) -> list[str]:
    """``query(A).`` for every atom of ``b.marginals(kind)`` that the rules do not query already."""
    stated = "\n".join(r.text for r in b.rules()).replace(" ", "")
    return [f"query({a})." for a in b.marginals(kind) if f"query({a})." not in stated]


def belief_program(b: Any, *, resolved: bool = False, kind: str = "grounded") -> str:
    s = b._s
    header = _header(b) if resolved else _header(b) + "\n" + DISPLAY_NOTE
    weights = b.weights(kind) if resolved else None
    text = base_program(b.objects, b.vocabulary, weights, s.scene.relations, s.rules, header=header)
    text += render_delta([(b._prepare(f), src) for f, src in s.delta])
    queries = query_lines(b, kind)
    if queries:
        text += "% queries: every atom of the belief's marginals\n" + "\n".join(queries) + "\n"
    return text


def to_problog(b: Any, path: str | os.PathLike[str] | None, kind: str) -> str:
    text = belief_program(b, resolved=True, kind=kind)
    if path is not None:
        from itl.files import atomic_write_text

        atomic_write_text(path, text)
    return text
