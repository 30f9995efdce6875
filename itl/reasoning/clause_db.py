"""ProbLog's clause database, filled the same way at less cost for a program of many ground facts.

A belief program at 16 objects has some 750 ground facts, and ProbLog's :class:`~problog.clausedb.ClauseDB`
spent most of a recompilation's front end on two things a fact-only program never uses: the argument index
of each predicate (every argument of every fact hashed into a set, for calls with bound arguments), and a
variable count that copies each fact with a probability.  :class:`ClauseDatabase` is the same database with
the index built the first time the engine searches a predicate (:class:`LazyClauseIndex`: the same sets, in
the same order) and without the copy for a fact that has no variable.  Nodes, their numbers and their order
are those of ProbLog's database, so the ground formula is too.
"""

from __future__ import annotations

from problog.clausedb import ClauseDB, ClauseIndex
from problog.engine import DefaultEngine
from problog.logic import Term, is_ground
from problog.program import LogicProgram


class LazyClauseIndex(ClauseIndex):
    """:class:`~problog.clausedb.ClauseIndex` whose argument index is built on the first :meth:`find` (from
    the clauses in the order they came, as appending them one at a time builds it)."""

    def __init__(self, parent: ClauseDB, arity: int):
        super().__init__(parent, arity)
        self._db = parent
        self._indexed = 0  # clauses in the argument index so far

    def append(self, item: int) -> None:
        list.append(self, item)

    def find(self, arguments):
        if self._indexed < len(self):
            self._catch_up()
        return super().find(arguments)

    def _catch_up(self) -> None:
        get_node = self._db.get_node
        for item in self[self._indexed:]:
            node = get_node(item)
            try:
                args = node.args
            except AttributeError:  # as ProbLog's append: a node without arguments
                args = [None] * node.arity
            self._add([a if is_ground(a) else None for a in args], item)
        self._indexed = len(self)


class ClauseDatabase(ClauseDB):
    """ProbLog's clause database with a lazy argument index and a cheaper ground fact."""

    def _create_index(self, arity: int) -> LazyClauseIndex:
        return LazyClauseIndex(self, arity)

    def add_fact(self, term: Term, scope=None):
        # ProbLog counts the fact's variables by copying it (with its probability) through a substitution; a
        # fact without variables anywhere (arguments and probability) takes the same fact node without it
        p = term.probability
        if scope is None and term.is_ground() and (p is None or isinstance(p, Term) and p.is_ground()):
            node = self._append_node(self._fact(term.functor, term.args, p, term.location))
            return self._add_define_node(term, node)
        return super().add_fact(term, scope)


class Engine(DefaultEngine):
    """ProbLog's default engine preparing programs into a :class:`ClauseDatabase`.  As ProbLog's, it takes a
    clause database it is given as it is (every grounding prepares its database again: a copy there would
    undo what the database saves), attaches itself and runs the directives."""

    def prepare(self, db: LogicProgram) -> ClauseDB:
        result = db if isinstance(db, ClauseDB) else ClauseDatabase.createFrom(db, builtins=self.get_builtins())
        result.engine = self
        self._process_directives(result)
        return result
