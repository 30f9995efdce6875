"""``itl analyse``: the formula FSA derives from an expression plus pointing, optionally its marginals."""

from __future__ import annotations

import argparse
import json

from itl.cli.parse_cmd import add_expression_arguments
from itl.errors import ItlError
from itl.inputs import MAX_SCENE_OBJECTS


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("analyse", help="print the semantic analysis of an expression with pointing",
                              description="Print ξ_sem(r, D) (or ξ_base with --base) over the scene's objects; with "
                                          "--marginals also P(p(o) | formula) for every object and property of EXPR, "
                                          "relations observed from the scene, priors 0.5, exact.")
    p.add_argument("--scene", required=True, metavar="SCENE.json", help=f"scene file (objects, labels, relations; at most {MAX_SCENE_OBJECTS} objects)")
    p.add_argument("--referent", required=True, metavar="O1,O2", help="comma-separated ids of the objects pointed at")
    p.add_argument("--base", action="store_true", help="base analysis ξ_base (no consequences for other objects)")
    p.add_argument("--marginals", action="store_true", help='print JSON {"formula": ..., "marginals": {...}}')
    p.add_argument("--ascii", action="store_true", help="print the formula in the ASCII spelling")
    p.add_argument("--problog", metavar="NAME", help="print the formula as ProbLog clauses defining NAME (+ evidence)")
    add_expression_arguments(p)
    p.set_defaults(func=run)


def parse_referent(text: str, objects: tuple[str, ...]) -> list[str]:
    ids = [t.strip() for t in text.split(",")]
    if not text.strip() or any(not t for t in ids):
        raise ItlError(f"--referent {text!r}: expected comma-separated object ids such as o1,o2")
    from itl.analysis.reference import check_designated

    return check_designated(ids, objects)


def run(args: argparse.Namespace) -> int:
    from itl.analysis.posterior import posterior_marginals
    from itl.analysis.reference import xi
    from itl.cli.parse_cmd import read_refexpr
    from itl.logic.model import load_scene
    from itl.logic.notation import to_string
    from itl.logic.semantics import admits_size
    from itl.logic.signature import check_compatible, signature

    model = load_scene(args.scene)
    ref = read_refexpr(args.expr, args.lf, args.domain)
    check_compatible(signature(ref), model.signature)
    designated = parse_referent(args.referent, model.objects)
    if not admits_size(ref.quantifier, len(designated)):
        raise ItlError(f"--referent names {len(designated)} object(s), which {ref.quantifier.symbol} cannot designate")
    formula = xi(ref, designated, model.objects, semantic=not args.base)
    text = to_string(formula, ascii=args.ascii)
    if args.problog is not None:
        if not args.problog.strip():
            raise ItlError("--problog is empty: name the ProbLog head to define, e.g. --problog r1")
        from itl.reasoning.render import formula_to_problog

        try:
            print(formula_to_problog(formula, args.problog).rstrip())
        except ValueError as exc:
            raise ItlError(f"--problog {args.problog!r}: {exc}") from None
        return 0
    if not args.marginals:
        print(text)
        return 0
    marginals = posterior_marginals(formula, model)
    print(json.dumps({"formula": text, "marginals": marginals}, ensure_ascii=False))
    return 0
