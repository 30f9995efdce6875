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
        self, text: str | Iterable[str], formulas: Iterable[Formula] = (), weights: Mapping[str, float] | None = None,
        *, relevant_only: bool = False,
    ):
        """``relevant_only``: ground as ``problog mpe`` does (no evidence propagation, no fact
        enumeration), for :meth:`relevant_mpe` only."""
        self.program = GroundProgram(text if isinstance(text, str) else list(text), relevant_only=relevant_only)
        self.formulas = list(formulas)
        self.weights = dict(weights or {})
        if not relevant_only:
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
                # as written: the members' decimals (0.57; 0.31; 0.12 leaves no "none chosen"), as the engine reads them
                prob[m] = 1 - sum(_decimal(prob[x]) for x in members if x in prob and x not in extra)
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
                # a child 0 is ProbLog's TRUE (cycles can leave one in an or-node)
                kids = [True if c == 0 else val[c] if c > 0 else not val[-c] for c in n.children]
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

    def queries_in(self, assignment: Mapping[str, bool]) -> dict[str, bool]:
        """Each query's truth in the model of the total choice given by its atoms' values."""
        index = {name: i for i, name in self.index_name.items()}
        for t, _, m in self._models:
            if all(t.get(i, False) == assignment[name] for name, i in index.items() if i not in self.hidden):
                return {name: self._node_value(k, m) for name, k in self.program.queries}
        raise KeyError("not a model of the program, evidence and Δ")

    def mpe_value(self) -> Fraction:
        return max(w for _, w, _ in self._models) / self.z

    # -- ProbLog's MPE: over the relevant ground program ----------------------------------------
    def _relevant_atoms(self) -> set[int]:
        """Atom nodes the queries and evidence reach in the ground and/or graph (walked here, not
        taken from the engine, so that the fast path's own notion of relevance is under test)."""
        lf = self.program.lf
        stack = [abs(k) for _, k in self.program.queries + self.program.evidence if isinstance(k, int) and k]
        seen: set[int] = set()
        atoms: set[int] = set()
        while stack:
            i = stack.pop()
            if i in seen:
                continue
            seen.add(i)
            node = lf.get_node(i)
            if type(node).__name__ == "atom":
                atoms.add(i)
            else:
                stack.extend(abs(c) for c in node.children if c)
        return atoms

    def relevant_mpe(self) -> tuple[Fraction, list[dict[str, bool]]]:
        """``problog mpe`` by brute force: the maximum over total choices of the relevant atoms (an
        AD keeps its reached members and "none" of the rest) of P(choice, evidence), and every world
        reaching it as {atom or query: truth} (probabilistic atoms by name, queries by their name).

        Probabilities are taken as the decimals they print as, so that ``0.1::b; 0.45::a`` ties its
        "none" (0.45) with ``a`` exactly.  Δ formulas are not part of it (a program's MPE); raises
        ValueError when evidence has no model.  Build the oracle with ``relevant_only=True``."""
        if not self.program.relevant_only:
            raise ValueError("relevant_mpe needs Oracle(..., relevant_only=True): problog mpe's grounding")
        atoms = dict(self.program.atomics())
        relevant = self._relevant_atoms()
        groups: list[list[tuple[int | None, Fraction]]] = []
        grouped: set[int] = set()
        for c in self.program.lf.constraints():
            if not c.is_nontrivial():
                continue
            members = [m for m in sorted(c.nodes) if m in relevant]
            if members:
                alts = [(m, _decimal(atoms[m].probability)) for m in members]
                alts.append((None, 1 - sum((w for _, w in alts), Fraction(0))))
                groups.append(alts)
                grouped.update(c.nodes)
        single = sorted(i for i in relevant if i not in grouped)
        choices: list[list[tuple[tuple[int, bool], ...]]] = []
        for i in single:
            p = _decimal(atoms[i].probability)
            choices.append([(((i, True),), p), (((i, False),), 1 - p)])
        for alts in groups:
            choices.append([(tuple((m, m == chosen) for m, _ in alts if m is not None), w) for chosen, w in alts])
        every_atom = [i for i, _, kind in self.program.lf if kind == "atom"]
        best, worlds = Fraction(-1), []
        for combo in itertools.product(*choices):
            w = Fraction(1)
            truth: dict[int, bool] = dict.fromkeys(every_atom, False)  # irrelevant atoms: any value does
            for lits, p in combo:
                w *= p
                truth.update(lits)
            if not w or w < best:
                continue
            val = self._least_model(truth)
            if not all(self._node_value(k, val) for _, k in self.program.evidence):
                continue
            world = {atoms[i].name: truth[i] for i in relevant}
            world.update({name: self._node_value(k, val) for name, k in self.program.queries})
            if w > best:
                best, worlds = w, []
            worlds.append(world)
        if best < 0:
            raise ValueError("the evidence has no model")
        return best, worlds


def _decimal(p: float) -> Fraction:
    """A float probability as the decimal it prints as (0.1 -> 1/10), for exact ties."""
    return Fraction(repr(float(p)))
