"""Brute-force enumerator of ProbLog programs: the test oracle for every number the engine reports.

(Formulas over independent atoms are enumerated by :mod:`itl.logic.enumeration`; this module adds
what a program brings: annotated disjunctions, derived atoms and evidence.)

It shares only ProbLog's grounding with the fast path: every total choice (one value per
independent probabilistic fact, one alternative per annotated disjunction incl. "none") is
enumerated, the ground and/or graph is evaluated to its least model under that choice, evidence
and the Δ formulas are checked, and exact ``Fraction`` weights are summed.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable, Mapping, Sequence
from fractions import Fraction

from itl.logic.formula import Atom, Formula
from itl.logic.propositional import holds
from itl.reasoning.ground_program import GroundProgram
from itl.reasoning.render import atom_text


def evaluate(f: Formula, value: Mapping[str, bool] | Callable[[Atom], bool]) -> bool:
    """Truth of a ground formula; ``value`` maps atom strings (or is a function of the Atom)."""
    return holds(f, value if callable(value) else (lambda a: bool(value.get(a.key, False))))


class Oracle:
    """Enumerates the possible worlds of a ProbLog program conditioned on evidence and Δ."""

    def __init__(
        self, text: str | Iterable[str], formulas: Iterable[Formula] = (), weights: Mapping[str, float] | None = None
    ):
        self.program = GroundProgram(text if isinstance(text, str) else list(text))
        self.formulas = list(formulas)
        self.weights = dict(weights or {})
        self._ground(self.formulas)
        self._enumerate()

    def _ground(self, formulas: Iterable[Formula]) -> bool:
        """Ground the formulas' derived atoms; True if that grew the ground program."""
        size = len(self.program.lf)
        for f in formulas:
            for a in f.atoms():
                self.program.resolve(atom_text(a))
        return len(self.program.lf) != size

    def _enumerate(self) -> None:
        lf = self.program.lf
        atomics = self.program.atomics()
        weights = self.weights
        self.index_name = {i: a.name for i, a in atomics}
        self.hidden = {i for i, a in atomics if a.probability is None}  # AD "none" atoms
        groups: dict[object, list[int]] = {}
        single: list[int] = []
        prob: dict[int, Fraction] = {}
        for i, a in atomics:
            if a.probability is not None:
                prob[i] = Fraction(weights.get(a.name, a.probability))
        for c in lf.constraints():
            if c.is_nontrivial():
                groups[c.group] = sorted(c.nodes) + ([c.extra_node] if c.extra_node else [])
        in_group = {i for g in groups.values() for i in g}
        for i, _ in atomics:
            if i not in in_group:
                single.append(i)
        for members in groups.values():
            extra = [m for m in members if m not in prob]
            for m in extra:
                prob[m] = 1 - sum(prob[x] for x in members if x in prob and x not in extra)
        self._worlds: list[tuple[dict[int, bool], Fraction]] = []
        choices = [[(i, True), (i, False)] for i in single]
        choices += [[(m, None) for m in members] for members in groups.values()]
        for combo in itertools.product(*choices):
            truth: dict[int, bool] = {}
            w = Fraction(1)
            for i, v in combo:
                if v is None:  # AD alternative i chosen
                    for m in next(g for g in groups.values() if i in g):
                        truth[m] = m == i
                    w *= prob[i]
                else:
                    truth[i] = v
                    w *= prob[i] if v else 1 - prob[i]
            if w:
                self._worlds.append((truth, w))
        self._models = [(t, w, self._least_model(t)) for t, w in self._worlds]
        self._models = [(t, w, m) for t, w, m in self._models if self._accepts(m)]
        self.z = sum((w for _, w, _ in self._models), Fraction(0))

    def _least_model(self, truth: dict[int, bool]) -> dict[int, bool]:
        """Values of every node: atoms from the choice, compounds by fixpoint iteration (cycles)."""
        lf = self.program.lf
        val = dict(truth)
        nodes = [(i, n, t) for i, n, t in lf if t != "atom"]
        for i, _, _ in nodes:
            val[i] = False
        changed = True
        while changed:
            changed = False
            for i, n, t in nodes:
                kids = [val[abs(c)] if c > 0 else not val[abs(c)] for c in n.children]
                v = all(kids) if t == "conj" else any(kids)
                if v != val[i]:
                    val[i] = v
                    changed = True
        return val

    def _node_value(self, key: int | None, val: dict[int, bool]) -> bool:
        if key is None:
            return False
        if key == 0:
            return True
        return val[abs(key)] if key > 0 else not val[abs(key)]

    def _atom_value(self, atom: Atom, val: dict[int, bool]) -> bool:
        return self._node_value(self.program.resolve(atom_text(atom)), val)

    def _accepts(self, val: dict[int, bool]) -> bool:
        if not all(self._node_value(k, val) for _, k in self.program.evidence):
            return False
        return all(evaluate(f, lambda a: self._atom_value(a, val)) for f in self.formulas)

    def probability(self, formula: Formula) -> Fraction:
        """CON(formula | Δ, evidence); raises ZeroDivisionError if Δ has probability 0."""
        if self._ground([formula]):
            self._enumerate()
        num = sum(
            (w for _, w, m in self._models if evaluate(formula, lambda a, m=m: self._atom_value(a, m))), Fraction(0)
        )
        return num / self.z

    def marginals(self) -> dict[str, Fraction]:
        """Every probabilistic atom (AD "none" atoms excluded) and every query."""
        out: dict[str, Fraction] = {}
        for i, name in self.index_name.items():
            if i not in self.hidden:
                out[name] = sum((w for t, w, _ in self._models if t.get(i)), Fraction(0)) / self.z
        for name, key in self.program.queries:
            if name not in out:
                out[name] = sum((w for _, w, m in self._models if self._node_value(key, m)), Fraction(0)) / self.z
        return out

    def mpe(self) -> tuple[dict[str, bool], Fraction]:
        """The most probable total choice consistent with Δ, and P(choice | Δ, evidence)."""
        truth, w, _ = max(self._models, key=lambda x: x[1])
        return {self.index_name[i]: v for i, v in truth.items() if i not in self.hidden}, w / self.z

    def mpe_tie_rule(self, order: Sequence[str]) -> dict[str, bool]:
        """Among the most probable total choices (exact weights), the lexicographically smallest on
        ``order`` (atom names; false < true): the MAP tie rule of :mod:`itl.belief.mpe`, by brute force."""
        top = max(w for _, w, _ in self._models)
        index = {name: i for i, name in self.index_name.items()}
        best = min((t for t, w, _ in self._models if w == top),
                   key=lambda t: tuple(t.get(index[k], False) for k in order))
        return {k: best.get(index[k], False) for k in order}

    def weight_of(self, assignment: Mapping[str, bool]) -> Fraction:
        """P(total choice | Δ, evidence) of a choice given by its atoms' values (0 if not a model)."""
        index = {name: i for i, name in self.index_name.items()}
        for t, w, _ in self._models:
            if all(t.get(i, False) == assignment[name] for name, i in index.items() if i not in self.hidden):
                return w / self.z
        return Fraction(0)

    def mpe_value(self) -> Fraction:
        return max(w for _, w, _ in self._models) / self.z
