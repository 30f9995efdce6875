"""The generic traversal: children/rebuild round-trip on every node type, fold, truth functions."""

from __future__ import annotations

import itertools

from itl.logic.formula import (
    FALSE,
    TRUE,
    And,
    Atom,
    Const,
    Count,
    Iff,
    Implies,
    Not,
    Or,
    Quantified,
    Var,
    fold,
)
from itl.logic.quantifiers import Quantifier

a, b, c = (Atom(p, (Const("o1"),)) for p in "abc")
x = Var("x")
NODES = [TRUE, FALSE, a, Not(a), And((a, b, c)), Or((a, b)), Implies(a, b), Iff(a, b), Count((a, b, c), ">=", 2),
         Quantified(Quantifier.from_symbol("_a_q"), x, Atom("red", (x,)), Atom("cube", (x,)))]


def test_rebuild_of_own_children_is_identity() -> None:
    for f in NODES:
        assert f.rebuild(f.children()) == f
        assert fold(f, lambda n, kids: n.rebuild(kids)) == f


def test_fold_counts_atoms() -> None:
    f = And((Not(a), Or((b, Implies(a, c)))))
    assert fold(f, lambda n, kids: (1 if isinstance(n, Atom) else 0) + sum(kids)) == len(list(f.atoms()))


def test_truth_functions_match_their_tables() -> None:
    for va, vb in itertools.product((False, True), repeat=2):
        assert Not(a).truth(iter([va])) is (not va)
        assert And((a, b)).truth(iter([va, vb])) is (va and vb)
        assert Or((a, b)).truth(iter([va, vb])) is (va or vb)
        assert Implies(a, b).truth(iter([va, vb])) is ((not va) or vb)
        assert Iff(a, b).truth(iter([va, vb])) is (va == vb)
        assert Count((a, b), "==", 1).truth(iter([va, vb])) is (va + vb == 1)
    assert TRUE.truth(iter(())) and not FALSE.truth(iter(()))
