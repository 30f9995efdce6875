"""A hypothesis generator of small random ProbLog programs, for differential tests against ProbLog.

It aims at the classes where a fast path can silently differ from ProbLog's own pipeline: several
clauses per head (probabilistic facts, rules and annotated-disjunction heads for the same atom),
probabilities 0 and 1, probability expressions (``0.5*0.6::a``), negation, recursion and cycles,
evidence true/false, and queries with variables (``query(p(X))``).
"""

from __future__ import annotations

from hypothesis import strategies as st

PROPS = ("a", "b", "c", "d")  # propositional atoms
UNARY = ("p", "q")  # unary predicates over the constants
CONSTS = ("k1", "k2")

_PLAIN = st.sampled_from([0.0, 1.0, 0.1, 0.25, 0.3, 0.5, 0.6, 0.75, 0.9])


@st.composite
def probability(draw) -> str:
    """A probability as ProbLog text: a number, 0 or 1, or an arithmetic expression."""
    kind = draw(st.sampled_from(["plain", "plain", "plain", "product", "difference"]))
    if kind == "product":
        return f"{draw(_PLAIN)}*{draw(_PLAIN)}"
    if kind == "difference":
        return f"(1-{draw(_PLAIN)})"
    return repr(draw(_PLAIN))


@st.composite
def atom(draw, *, ground: bool = True) -> str:
    if draw(st.booleans()):
        return draw(st.sampled_from(PROPS))
    arg = draw(st.sampled_from(CONSTS + (() if ground else ("X",))))
    return f"{draw(st.sampled_from(UNARY))}({arg})"


@st.composite
def literal(draw, *, ground: bool = True) -> str:
    a = draw(atom(ground=ground))
    return f"\\+{a}" if draw(st.integers(0, 4)) == 0 else a


@st.composite
def clause(draw) -> str:
    kind = draw(st.sampled_from(["fact", "fact", "rule", "prule", "ad", "ad_rule", "var_rule", "det"]))
    if kind == "fact":
        return f"{draw(probability())}::{draw(atom())}."
    if kind == "det":
        return f"{draw(atom())}."
    if kind in ("rule", "prule"):
        head = draw(atom())
        body = ", ".join(draw(st.lists(literal(), min_size=1, max_size=3)))
        prefix = f"{draw(probability())}::" if kind == "prule" else ""
        return f"{prefix}{head} :- {body}."
    if kind == "var_rule":  # p(X) :- q(X): the head variable is bound by a positive body atom first
        head, first = draw(st.permutations(UNARY))[:2]
        rest = draw(st.lists(literal(), max_size=1))
        return f"{head}(X) :- {', '.join([f'{first}(X)', *rest])}."
    heads = draw(st.lists(atom(), min_size=2, max_size=3, unique=True))
    ws = draw(st.lists(_PLAIN, min_size=len(heads), max_size=len(heads)))
    if sum(ws) > 1.0 and draw(st.integers(0, 3)) > 0:  # mostly valid ADs; a few over-weight ones
        ws = [w / (2 * sum(ws)) for w in ws]
    text = "; ".join(f"{w!r}::{h}" for w, h in zip(ws, heads, strict=True))
    if kind == "ad_rule":
        text += f" :- {draw(literal())}"
    return text + "."


@st.composite
def program(draw) -> str:
    """Clauses, a few ground or variable queries, and optional evidence."""
    lines = draw(st.lists(clause(), min_size=1, max_size=7))
    queries = draw(st.lists(atom(ground=False), min_size=1, max_size=3, unique=True))
    lines += [f"query({q})." for q in queries]
    for _ in range(draw(st.integers(0, 2))):
        lines.append(f"evidence({draw(atom())}, {draw(st.sampled_from(['true', 'false']))}).")
    return "\n".join(lines) + "\n"
