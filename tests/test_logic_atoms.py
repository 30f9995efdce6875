"""The atom-key text codec round-trips and agrees with Atom.key."""

from __future__ import annotations

from itl.logic.atoms import atom_key, parse_atom_key
from itl.logic.formula import Atom, Const


def test_round_trip() -> None:
    for pred, args in [("red", ("o1",)), ("left", ("o1", "o2")), ("p", ())]:
        key = atom_key(pred, *args)
        assert parse_atom_key(key) == (pred, args)
        atom = Atom(pred, tuple(Const(a) for a in args))
        assert atom.key == key and Atom.from_key(key) == atom


def test_spelling() -> None:
    assert atom_key("left", "o1", "o2") == "left(o1,o2)" and atom_key("p") == "p"
    assert parse_atom_key(" left(o1, o2) ") == ("left", ("o1", "o2"))
    assert parse_atom_key("f(g(a,b),c)") == ("f", ("g(a,b)", "c"))
