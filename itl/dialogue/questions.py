"""The candidate questions of a "Show me r." task (docs/method.md, Protocols).

Only symbols of r may appear.  Exploration: "Before that, show me r_exp." with r_exp = r, `a` + r's
restrictor, `every` + r's restrictor (the authors' code, default ``"code"``); ``"subsets"`` (thesis
§5.2) adds `a` / `every` over each non-empty subset of r's content symbols — never "the one cylinder",
never "two green cylinders".  Clarification: "Before that, is this a p?" pointing at o, for each
content symbol p of r and each object o.  A question already asked in the task is never generated.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable, Sequence
from itertools import combinations

from itl.errors import ItlError
from itl.language.generator import describe
from itl.language.lexicon import Lexicon
from itl.language.messages import ClarificationQuestion, ExplorationQuestion
from itl.logic.formula import RefExpr, content_symbols
from itl.logic.quantifiers import Quantifier

QUESTION_SETS = ("code", "subsets")  # docs/method.md, Readings: the authors' code (default) | the thesis text


def check_questions(mode: str) -> str:
    if mode not in QUESTION_SETS:
        raise ItlError(f"questions must be one of {', '.join(QUESTION_SETS)}, not {mode!r}")
    return mode


def _expr(kind: str, symbols: Iterable[str], lexicon: Lexicon | None) -> RefExpr:
    return describe(Quantifier(kind), symbols, lexicon=lexicon).to_refexpr()


def exploration_questions(ref: RefExpr, mode: str = "code", lexicon: Lexicon | None = None) -> list[ExplorationQuestion]:
    """r, `a` + r's restrictor, `every` + r's restrictor (and, under ``"subsets"``, `a` / `every` over every
    smaller non-empty subset of r's symbols), without duplicates, in that order."""
    check_questions(mode)
    symbols = content_symbols(ref)
    if not symbols:
        return []
    exprs: list[RefExpr] = [ref, _expr("a", symbols, lexicon), _expr("every", symbols, lexicon)]
    if mode == "subsets":
        for k in range(len(symbols) - 1, 0, -1):
            for subset in combinations(symbols, k):
                exprs += [_expr("a", subset, lexicon), _expr("every", subset, lexicon)]
    return [ExplorationQuestion(e) for e in dict.fromkeys(exprs)]


def clarification_questions(ref: RefExpr, objects: Sequence[str], lexicon: Lexicon | None = None
                            ) -> list[ClarificationQuestion]:
    """"Is this a p?" for each content symbol p of r (r's order) and each object (scene order)."""
    return [ClarificationQuestion(_expr("a", [p], lexicon), pointing=(o,))
            for p in content_symbols(ref) for o in objects]


def candidate_questions(ref: RefExpr, objects: Sequence[str], asked: Collection[object] = (), mode: str = "code",
                        lexicon: Lexicon | None = None) -> list[ExplorationQuestion | ClarificationQuestion]:
    """Every question the learner may ask now: explorations, then clarifications, minus ``asked``."""
    out = [*exploration_questions(ref, mode, lexicon), *clarification_questions(ref, objects, lexicon)]
    return [q for q in out if q not in asked]
