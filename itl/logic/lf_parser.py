"""Recursive-descent parser for LF notation (both spellings, see :mod:`itl.logic.notation`).

Hand-written rather than generated so that every error names the 1-based column of the offending
token and says what was expected there.  Grammar (loosest first)::

    refexpr  := '<' QSYM VAR '.' formula '>'
    formula  := implies [('↔' | '<->') implies]          -- not chainable: parenthesise
    implies  := or [('→' | '->') or]                      -- not chainable: parenthesise
    or       := and (('∨' | '|') and)*
    and      := unary (('∧' | '&') unary)*
    unary    := ('¬' | '~') unary | primary
    primary  := '(' formula ')' | '⊤' | 'true' | '⊥' | 'false' | 'neg' '(' formula ')'
              | QSYM VAR '.' '(' formula ',' formula ')'
              | '#' '[' [formula (',' formula)*] ']' ('=' | '==' | '≥' | '>=' | '≤' | '<=') INT
              | IDENT ['(' [term (',' term)*] ')']

``neg``, ``true`` and ``false`` are reserved words, not predicate names.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from itl.errors import ParseError
from itl.inputs import check_nesting, describe_char
from itl.logic.formula import (
    FALSE,
    TRUE,
    And,
    Atom,
    Const,
    Count,
    Formula,
    Iff,
    Implies,
    Not,
    Or,
    Quantified,
    RefExpr,
    Term,
    Var,
)
from itl.logic.quantifiers import Quantifier, UnknownQuantifier
from itl.logic.signature import signature
from itl.logic.symbols import is_variable_name

_TOKEN = re.compile(
    r"(?P<ws>\s+)"
    r"|(?P<qsym>_(?:[A-Za-z0-9_]|-(?=\d))*)"
    r"|(?P<ident>[A-Za-z][A-Za-z0-9_]*)"
    r"|(?P<int>\d+)"
    r"|(?P<op><->|->|<=|>=|==|[=<>()\[\],.#~&|¬∧∨→↔⊤⊥≥≤])"
)
_CANON = {"~": "¬", "&": "∧", "|": "∨", "->": "→", "<->": "↔", ">=": "≥", "<=": "≤", "==": "="}
_COUNT_OPS = {"=": "==", "≥": ">=", "≤": "<="}
_RESERVED = {"true", "false", "neg"}


@dataclass(frozen=True, slots=True)
class Token:
    kind: str  # 'qsym', 'ident', 'int', 'op', 'eof'
    text: str  # canonical text for operators
    column: int  # 1-based
    raw: str


def tokenize(text: str) -> list[Token]:
    tokens: list[Token] = []
    pos = 0
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if not match:
            raise ParseError(f"unexpected character {describe_char(text[pos])}", text, pos + 1)
        kind = match.lastgroup or ""
        raw = match.group()
        if kind != "ws":
            tokens.append(Token(kind, _CANON.get(raw, raw) if kind == "op" else raw, pos + 1, raw))
        pos = match.end()
    tokens.append(Token("eof", "", len(text) + 1, ""))
    return tokens


def _describe(tok: Token) -> str:
    return "end of input" if tok.kind == "eof" else repr(tok.raw)


class _Parser:
    def __init__(self, text: str):
        self.text = text
        self.tokens = tokenize(text)
        self.i = 0

    # -- token helpers -------------------------------------------------------------------------
    @property
    def tok(self) -> Token:
        return self.tokens[self.i]

    def error(self, message: str, tok: Token | None = None) -> ParseError:
        tok = tok or self.tok
        return ParseError(message, self.text, tok.column)

    def at(self, text: str) -> bool:
        return self.tok.kind == "op" and self.tok.text == text

    def advance(self) -> Token:
        tok = self.tok
        self.i += 1
        return tok

    def expect(self, text: str, what: str | None = None) -> Token:
        if not self.at(text):
            raise self.error(f"expected {what or repr(text)}, found {_describe(self.tok)}")
        return self.advance()

    def expect_eof(self) -> None:
        if self.tok.kind != "eof":
            raise self.error(f"unexpected {_describe(self.tok)} after the end of the expression")

    # -- grammar ---------------------------------------------------------------------------------
    def refexpr(self) -> RefExpr:
        self.expect("<", "'<' opening a referential expression")
        quantifier, var = self.binder()
        self.expect(".", "'.' after the variable")
        rstr = self.formula()
        self.expect(">", "'>' closing the referential expression")
        return RefExpr(quantifier, var, rstr)

    def binder(self) -> tuple[Quantifier, Var]:
        tok = self.tok
        if tok.kind != "qsym":
            raise self.error(f"expected a quantifier symbol such as _the_1_q, found {_describe(tok)}")
        self.advance()
        quantifier = self.quantifier(tok)
        return quantifier, self.variable()

    def quantifier(self, tok: Token) -> Quantifier:
        if re.search(r"_-\d", tok.text):
            raise self.error(f"negative count in quantifier {tok.text!r}", tok)
        try:
            return Quantifier.from_symbol(tok.text)
        except UnknownQuantifier as exc:
            raise self.error(str(exc), tok) from None

    def variable(self) -> Var:
        tok = self.tok
        if tok.kind != "ident" or not is_variable_name(tok.text):
            raise self.error(f"expected a variable (x, y, z, x1, ...), found {_describe(tok)}")
        self.advance()
        return Var(tok.text)

    def formula(self) -> Formula:
        left = self.implies()
        if self.at("↔"):
            self.advance()
            right = self.implies()
            if self.at("↔"):
                raise self.error("chained '↔' is ambiguous; add parentheses")
            return Iff(left, right)
        return left

    def implies(self) -> Formula:
        left = self.disjunction()
        if self.at("→"):
            self.advance()
            right = self.disjunction()
            if self.at("→"):
                raise self.error("chained '→' is ambiguous; add parentheses")
            return Implies(left, right)
        return left

    def disjunction(self) -> Formula:
        args = [self.conjunction()]
        while self.at("∨"):
            self.advance()
            args.append(self.conjunction())
        return args[0] if len(args) == 1 else Or(tuple(args))

    def conjunction(self) -> Formula:
        args = [self.unary()]
        while self.at("∧"):
            self.advance()
            args.append(self.unary())
        return args[0] if len(args) == 1 else And(tuple(args))

    def unary(self) -> Formula:
        if self.at("¬"):
            self.advance()
            return Not(self.unary())
        return self.primary()

    def primary(self) -> Formula:
        tok = self.tok
        if self.at("("):
            self.advance()
            inner = self.formula()
            self.expect(")", "')'")
            return inner
        if self.at("⊤") or (tok.kind == "ident" and tok.text == "true"):
            self.advance()
            return TRUE
        if self.at("⊥") or (tok.kind == "ident" and tok.text == "false"):
            self.advance()
            return FALSE
        if tok.kind == "ident" and tok.text == "neg":
            self.advance()
            self.expect("(", "'(' after neg")
            inner = self.formula()
            self.expect(")", "')' closing neg(...)")
            return Not(inner)
        if tok.kind == "qsym":
            quantifier, var = self.binder()
            self.expect(".", "'.' after the variable")
            self.expect("(", "'(' opening (restrictor, body)")
            rstr = self.formula()
            self.expect(",", "',' between restrictor and body")
            body = self.formula()
            self.expect(")", "')' closing (restrictor, body)")
            return Quantified(quantifier, var, rstr, body)
        if self.at("#"):
            return self.count()
        if tok.kind == "ident":
            return self.atom()
        if tok.kind == "eof":
            raise self.error("unexpected end of input: expected a formula")
        raise self.error(f"expected a formula, found {_describe(tok)}")

    def count(self) -> Formula:
        self.expect("#")
        self.expect("[", "'[' after '#'")
        args: list[Formula] = []
        if not self.at("]"):
            args.append(self.formula())
            while self.at(","):
                self.advance()
                args.append(self.formula())
        self.expect("]", "']' or ',' in a count")
        tok = self.tok
        if tok.kind != "op" or tok.text not in _COUNT_OPS:
            raise self.error(f"expected '=', '>=' or '<=' after a count, found {_describe(tok)}")
        self.advance()
        num = self.tok
        if num.kind != "int":
            raise self.error(f"expected a non-negative integer bound, found {_describe(num)}")
        self.advance()
        return Count(tuple(args), _COUNT_OPS[tok.text], int(num.text))  # type: ignore[arg-type]

    def atom(self) -> Formula:
        name = self.advance()
        if name.text in _RESERVED:
            raise self.error(f"{name.text!r} is a reserved word, not a predicate", name)
        if is_variable_name(name.text):
            raise self.error(f"expected a formula, found the variable {name.text!r}", name)
        args: list[Term] = []
        if self.at("("):
            self.advance()
            if not self.at(")"):
                args.append(self.term())
                while self.at(","):
                    self.advance()
                    args.append(self.term())
            self.expect(")", "')' or ',' in the argument list")
        return Atom(name.text, tuple(args))

    def term(self) -> Term:
        tok = self.tok
        if tok.kind != "ident" or tok.text in _RESERVED:
            raise self.error(f"expected a variable or constant, found {_describe(tok)}")
        self.advance()
        return Var(tok.text) if is_variable_name(tok.text) else Const(tok.text)


def _token_column(parser: _Parser, name: str) -> int:
    for tok in parser.tokens:
        if tok.kind == "ident" and tok.text == name:
            return tok.column
    return 1


def parse_formula(text: str) -> Formula:
    """Parse one formula (free variables allowed); ParseError names the column, ArityError the predicate."""
    check_nesting(text)
    parser = _Parser(text)
    formula = parser.formula()
    parser.expect_eof()
    signature(formula)
    return formula


def parse_lf_refexpr(text: str) -> RefExpr:
    """Parse ``<Q x. φ>``; φ may mention no free variable other than x."""
    check_nesting(text)
    parser = _Parser(text)
    ref = parser.refexpr()
    parser.expect_eof()
    extra = sorted(v.name for v in ref.rstr.free_vars() - {ref.var})
    if extra:
        raise ParseError(f"free variable {extra[0]!r} in the restrictor of {ref.quantifier.symbol} {ref.var.name}",
                         text, _token_column(parser, extra[0]))
    signature(ref)
    return ref
