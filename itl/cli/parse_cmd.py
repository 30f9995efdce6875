"""``itl parse EXPR``: print the logical form of a referential expression (English or LF)."""

from __future__ import annotations

import argparse

from itl.errors import ItlError, ParseError


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("parse", help="print the logical form of a referential expression",
                              description="Print the LF of an English referential expression, e.g. "
                                          "'the one red cube' -> <_the_1_q x. red(x) ∧ cube(x)>.")
    add_expression_arguments(p)
    p.add_argument("--ascii", action="store_true", help="print the ASCII spelling (&, |, ~, ->, <->)")
    p.set_defaults(func=run)


def add_expression_arguments(p: argparse.ArgumentParser) -> None:
    """The EXPR argument and --lf flag shared by parse, refer and analyse."""
    p.add_argument("expr", metavar="EXPR", help="English expression, or LF with --lf (LF starting with '<' is detected)")
    p.add_argument("--lf", action="store_true", help="EXPR is already a logical form such as '<_a_q x. cube(x)>'")
    p.add_argument("--domain", default="blocks", metavar="NAME",
                   help="domain lexicon kb/lexicon_NAME.pl for multiword nouns (blocks, fruit; default blocks)")


def read_refexpr(text: str, lf: bool = False, domain: str = "blocks"):  # -> RefExpr
    """Parse EXPR as LF (``--lf`` or a leading '<') or as English via :mod:`itl.language.parser`."""
    if not text.strip():
        raise ParseError("empty expression", text, 1)
    if lf or text.lstrip().startswith("<"):
        from itl.logic.notation import parse_lf_refexpr

        return parse_lf_refexpr(text)
    from itl.language.lexicon import Lexicon
    from itl.language.parser import parse_refexpr as parse_english

    try:
        lexicon = Lexicon.default(domain)
    except FileNotFoundError:
        raise ItlError(f"no lexicon for domain {domain!r} (expected kb/lexicon_{domain}.pl)") from None
    return parse_english(text, lexicon)


def run(args: argparse.Namespace) -> int:
    from itl.logic.notation import to_string

    print(to_string(read_refexpr(args.expr, args.lf, args.domain), ascii=args.ascii))
    return 0
