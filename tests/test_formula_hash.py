"""Formula nodes remember their hash (dictionary keys all the way down), never across processes."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys

from hypothesis import given
from hypothesis import strategies as st

from itl.logic.formula import And, Atom, Const, Count, Iff, Implies, Not, Or

ATOMS = st.builds(lambda p, o: Atom(p, (Const(o),)), st.sampled_from(["red", "cube", "dotted"]),
                  st.sampled_from(["o1", "o2", "o3"]))


def trees() -> st.SearchStrategy:
    return st.recursive(ATOMS, lambda kids: st.one_of(
        kids.map(Not),
        st.lists(kids, min_size=1, max_size=3).map(lambda xs: And(tuple(xs))),
        st.lists(kids, min_size=1, max_size=3).map(lambda xs: Or(tuple(xs))),
        st.tuples(kids, kids).map(lambda ab: Implies(*ab)),
        st.tuples(kids, kids).map(lambda ab: Iff(*ab)),
        st.tuples(st.lists(kids, min_size=1, max_size=3), st.integers(0, 3)).map(
            lambda xs_k: Count(tuple(xs_k[0]), "==", xs_k[1]))), max_leaves=12)


def rebuilt(f):
    """An equal tree of fresh nodes (no hash computed yet)."""
    return pickle.loads(pickle.dumps(f))


@given(trees())
def test_a_remembered_hash_is_the_hash_of_an_equal_fresh_tree(f) -> None:
    first = hash(f)
    assert hash(f) == first  # remembered
    twin = rebuilt(f)
    assert twin == f and twin is not f
    assert hash(twin) == first
    assert {f: 1}[twin] == 1


def test_the_remembered_hash_is_not_pickled() -> None:
    f = And((Atom("red", (Const("o1"),)), Not(Atom("cube", (Const("o2"),)))))
    hash(f)
    assert f._hash is not None
    assert pickle.loads(pickle.dumps(f))._hash is None
    assert repr(f) == ("And(args=(Atom(pred='red', args=(Const(name='o1'),)), "
                       "Not(arg=Atom(pred='cube', args=(Const(name='o2'),)))))")


def test_a_formula_pickled_with_its_hash_is_found_in_another_process() -> None:
    """String hashes differ between processes: a worker must not inherit the sender's hash."""
    f = Or((Atom("red", (Const("o1"),)), Atom("cube", (Const("o2"),))))
    hash(f)
    script = ("import pickle, sys\n"
              "from itl.logic.formula import Atom, Const, Or\n"
              "g = pickle.loads(sys.stdin.buffer.read())\n"
              "fresh = Or((Atom('red', (Const('o1'),)), Atom('cube', (Const('o2'),))))\n"
              "print(hash(g) == hash(fresh), {fresh: 1}.get(g))\n")
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    out = subprocess.run([sys.executable, "-c", script], input=pickle.dumps(f), capture_output=True, env=env,
                         check=True)
    assert out.stdout.decode().split() == ["True", "1"]
