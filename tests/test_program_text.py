"""The leading plain facts of a program text read without ProbLog's tokenizer, and the certain facts named
without its engine: the statements, the database, the ground formula and the errors are ProbLog's own.

Each test builds the same text both ways (ProbLog's ``PrologString`` and engine against
:class:`itl.reasoning.program_text.ProgramText` and ``GroundProgram._add_facts``) and compares everything
that reaches the circuit or a message: the terms with their locations, the database nodes, the formula's nodes,
names (in order), constraints and the atoms resolved on demand afterwards.
"""

from __future__ import annotations

import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from problog.engine import DefaultEngine
from problog.logic import Constant, Term
from problog.program import PrologString

import itl.reasoning.ground_program as gp_module
from itl.reasoning.ground_program import GroundProgram
from itl.reasoning.program_text import ProgramText, leading_facts
from itl.reasoning.theory import Theory


def dump(t: object) -> object:
    """Everything of a parsed term that ProbLog's database or messages read."""
    if isinstance(t, list):
        return [dump(x) for x in t]
    if not isinstance(t, Term):
        return repr(t)
    return (type(t).__name__, repr(t), t.location, getattr(t, "op_priority", None), getattr(t, "op_spec", None),
            dump(t.probability) if t.probability is not None else None,
            type(t.value).__name__ if isinstance(t, Constant) else None, [dump(a) for a in t.args])


_OPERATOR_WORDS = ["is", "as", "not", "xor", "rdiv", "mod", "rem", "div"]  # words ProbLog's parser knows as operators
_OBJ = st.sampled_from(["o1", "o2", "o10", "a_b", "x9Y"])
_PROB = st.one_of(st.floats(0, 1, allow_nan=False).map(repr), st.sampled_from(["0.5", "1.0", "1e-05", "5e-324",
                                                                               "1", "-0.0", "1.5", ".5"]))
_FACT = st.builds(lambda p, f, args: (f"{p}::" if p else "") + f + (f"({','.join(args)})" if args else "") + ".",
                  st.one_of(st.none(), _PROB), st.sampled_from(["red", "left", "object", "q_2", *_OPERATOR_WORDS]),
                  st.lists(st.one_of(_OBJ, st.sampled_from(["X", "_", "3", "'a b'", *_OPERATOR_WORDS])), max_size=3))
_PLAIN = st.builds(lambda p, f, args: (f"{p!r}::" if p is not None else "") + f + (f"({','.join(args)})" if args else "")
                   + ".", st.one_of(st.none(), st.floats(0, 1)), st.sampled_from(["red", "left", "q_2"]),
                   st.lists(_OBJ, max_size=3))
_LINE = st.one_of(_PLAIN, _PLAIN, _PLAIN, _FACT, st.sampled_from([
    "", "% a comment", "%", "  red(o1).", "red(o1). % trailing", "red( o1 ).", "/* block */", "/* open",
    "close */ red(o2).", "near(X, Y) :- left(X, Y).", "b :-", "0.4::c; 0.6::d.", "0.3::\\+red(o1).",
    "red(o1)", "query(red(o1)).", "evidence(red(o2), true).", "r(o1) :- red(o1).", "#!shebang"]))


@st.composite
def texts(draw: st.DrawFn) -> str:
    lines = draw(st.lists(_LINE, max_size=12))
    text = "\n".join(lines)
    return text + ("\n" if draw(st.booleans()) else "")


def statements(text: str, kind: type) -> object:
    """The dump of the parsed statements, or the parse error (only the parse may raise: a dump that failed
    would compare equal on both sides and test nothing)."""
    try:
        parsed = list(kind(text))
    except Exception as exc:  # noqa: BLE001 - the error itself is what is compared
        return ("error", type(exc).__name__, str(exc))
    return dump(parsed)


@settings(max_examples=400, deadline=None)
@given(texts())
def test_statements_are_problogs(text: str) -> None:
    assert statements(text, ProgramText) == statements(text, PrologString)


def test_the_block_is_taken_where_it_is_one() -> None:
    text = "% objects\nobject(o1).\n\n0.25::red(o1).\nleft(o1,o2).\nb :-\nred(o2).\nred(o3).\n"
    facts, end = leading_facts(text)
    assert [str(f) for f in facts] == ["object(o1)", "0.25::red(o1)", "left(o1,o2)"]
    assert text[end:].startswith("b :-")  # "red(o2)." below it is the rule's body, not a fact
    assert facts[1].location == (0, text.index("red(o1)")) and facts[1].probability.location == (0, text.index("0.25"))
    assert facts[2].args[1].location == (0, text.index("o2)"))
    assert leading_facts("red(o1). % why\nblue(o1).\n") == ([], 0)
    assert leading_facts("red(o1).")[1] == 0  # no newline: ProbLog's to read


@pytest.mark.parametrize("word", _OPERATOR_WORDS)
def test_operator_words_in_the_block_are_read_as_problog_reads_them(word: str) -> None:
    text = f"{word}.\n0.5::{word}.\n{word}(o1).\nred({word}).\nleft(o1,{word}).\n0.25::{word}({word},o2).\nb :- {word}.\n"
    assert leading_facts(text)[1] == text.index("b :-")  # the whole block taken
    assert statements(text, ProgramText) == statements(text, PrologString)
    assert statements(text, PrologString)[0] != "error"


def test_negated_heads_rename_the_block_as_problog_does() -> None:
    text = "0.5::red(o1).\n0.5::red(o2).\n0.3::\\+red(o1).\n"
    ours, theirs = list(ProgramText(text)), list(PrologString(text))
    assert [(t.functor, t.location) for t in ours] == [(t.functor, t.location) for t in theirs]
    assert [t.functor for t in ours][:2] == ["red_p", "red_p"]


def _message(text: str, slow: bool) -> str:
    with pytest.MonkeyPatch.context() as mp:
        if slow:
            mp.setattr(gp_module, "ProgramText", PrologString)
        with pytest.raises(Exception) as err:
            Theory.from_problog(text)
    return f"{type(err.value).__name__}: {err.value}"


@pytest.mark.parametrize("tail", ["1.5::red(o40).\n", "b :- .\n", "c(o1) :- d(X, .\n", "0.5::red(o40). oops\n"])
def test_errors_point_where_problog_points(tail: str) -> None:
    text = "% scene\n" + "".join(f"0.5::red(o{i}).\n" for i in range(1, 39)) + tail
    message = _message(text, slow=False)
    assert message == _message(text, slow=True)
    assert re.search(r"line 4[01]\b|\b4[01]:", message), message  # below the block, where ProbLog points


def _engine_only(self: GroundProgram, functor: str, ids: object, facts: list) -> bool:
    """Every predicate through ProbLog's engine, the way every predicate was enumerated before."""
    return False


def formula_state(program: GroundProgram) -> tuple:
    lf = program.lf
    return (list(lf), list(lf.get_names_with_label()), [(str(c), sorted(getattr(c, "nodes", ()))) for c in
                                                         lf.constraints()],
            list(program._nodes.items()), sorted(program._complete), [repr(n) for _, n in program.db.enum_nodes()])


@st.composite
def belief_programs(draw: st.DrawFn) -> tuple[str, list[str]]:
    objs = [f"o{i}" for i in range(1, draw(st.integers(1, 4)) + 1)]
    lines = ["% objects of the scene"] + [f"object({o})." for o in objs]
    pairs = [(a, b) for a in objs for b in objs if a != b]
    rel = draw(st.lists(st.sampled_from(pairs), max_size=6)) if pairs else []
    lines += [f"left({a},{b})." for a, b in rel]  # repeats allowed: ProbLog names a repeated fact once
    symbols = draw(st.lists(st.sampled_from(["red", "cube", "blue"]), min_size=1, max_size=3, unique=True))
    for o in objs:
        for p in symbols:
            w = draw(st.sampled_from([0.0, 0.25, 0.5, 1.0, 1e-300]))
            lines.append(f"{w!r}::{p}({o}).")
            if draw(st.integers(0, 9)) == 0:  # a repeated grounded atom: the engine's or-node
                lines.append(f"0.5::{p}({o}).")
    rules = draw(st.lists(st.sampled_from([
        "near(X, Y) :- left(X, Y).", "near(X, Y) :- left(Y, X).", "0.7::big(X) :- object(X), red(X).",
        "lonely(X) :- object(X), \\+ left(X, _).", "evidence(object(o1), true).", "far(o1, o9).", "t(o1, X).",
        "0.5::odd(3).", "grey(o1) :- red(o1).",
        f"0.5::side({objs[0]}); 0.5::back({objs[0]}).", f"evidence({symbols[0]}({objs[0]}), true)."]),
        max_size=4, unique=True))
    asks = [f"near({a},{b})" for a, b in pairs[:3]] + [f"big({o})" for o in objs] + [f"lonely({o})" for o in objs]
    return "\n".join(lines + rules) + "\n", asks


@settings(max_examples=150, deadline=None)
@given(belief_programs())
def test_ground_formula_is_problogs(case: tuple[str, list[str]]) -> None:
    text, asks = case
    ours = GroundProgram(text)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(gp_module, "ProgramText", PrologString)
        mp.setattr(GroundProgram, "_add_facts", _engine_only)
        mp.setattr(gp_module, "Engine", DefaultEngine)
        theirs = GroundProgram(text)
    assert formula_state(ours) == formula_state(theirs)
    for key in asks:  # grounded on demand afterwards, through rules over the certain facts
        assert ours.resolve(key) == theirs.resolve(key), key
    assert formula_state(ours) == formula_state(theirs)


def test_marginals_bit_for_bit_on_a_belief_program() -> None:
    objs = [f"o{i}" for i in range(1, 7)]
    text = "".join(f"object({o}).\n" for o in objs)
    text += "".join(f"left({a},{b}).\n" for a in objs for b in objs if a < b)
    text += "".join(f"{0.1 + 0.13 * i:.17g}::red({o}).\n" for i, o in enumerate(objs))
    text += "near(X, Y) :- left(X, Y), red(Y).\nquery(near(o1,o3)).\n"
    ours = Theory.from_problog(text).conjoin("red(o2), \\+ red(o3)")
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(gp_module, "ProgramText", PrologString)
        mp.setattr(GroundProgram, "_add_facts", _engine_only)
        mp.setattr(gp_module, "Engine", DefaultEngine)
        theirs = Theory.from_problog(text).conjoin("red(o2), \\+ red(o3)")
    assert ours.marginals() == theirs.marginals()
    assert ours.size == theirs.size
