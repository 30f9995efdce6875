"""The atom-key text codec: ``red(o1)``, ``left(o1,o2)``, ``p`` — ProbLog-style ground names.

One spelling everywhere (belief programs, marginals, models, MAP assignments): no spaces, arguments
joined by ``,``; a 0-ary atom is its predicate.  :func:`parse_atom_key` reads that back and is
tolerant of spaces and nested terms (kept whole).  ``Atom.key`` and ``Atom.from_key`` in
:mod:`itl.logic.formula` use this module.
"""

from __future__ import annotations


def atom_key(pred: str, *args: str) -> str:
    """``atom_key("left", "o1", "o2") == "left(o1,o2)"``; ``atom_key("p") == "p"``."""
    return f"{pred}({','.join(args)})" if args else pred


def parse_atom_key(text: str) -> tuple[str, tuple[str, ...]]:
    """``"left(o1, o2)"`` -> ``("left", ("o1", "o2"))``; nested terms such as ``f(g(a),b)`` keep ``g(a)``."""
    text = text.strip()
    if "(" not in text or not text.endswith(")"):
        return text, ()
    pred, _, rest = text.partition("(")
    args, depth, cur = [], 0, ""
    for ch in rest[:-1]:
        if ch == "," and depth == 0:
            args.append(cur.strip())
            cur = ""
            continue
        depth += ch in "(["
        depth -= ch in ")]"
        cur += ch
    args.append(cur.strip())
    return pred.strip(), tuple(args)
