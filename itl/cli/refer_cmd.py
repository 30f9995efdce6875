"""``itl refer --scene SCENE.json EXPR``: the referent (a set of object sets) of an expression in a scene."""

from __future__ import annotations

import argparse
import json

from itl.cli.parse_cmd import add_expression_arguments
from itl.errors import ItlError
from itl.inputs import MAX_SCENE_OBJECTS

PRINT_LIMIT = 10_000  # referent sets printed at most; --count reports any size


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("refer", help="print the referent of an expression in a scene",
                              description="Evaluate an expression against the scene's labels and relations and print "
                                          'its referent as JSON {"referent": [[...], ...]} (empty list = failure).')
    p.add_argument("--scene", required=True, metavar="SCENE.json", help=f"scene file (objects, labels, relations; at most {MAX_SCENE_OBJECTS} objects)")
    p.add_argument("--count", action="store_true",
                   help='print only the number of referent sets, {"count": N} (no limit; never enumerates)')
    add_expression_arguments(p)
    p.set_defaults(func=run)


def sorted_referent(sets, objects) -> list[list[str]]:
    """Deterministic JSON form: objects in scene order inside each set, sets in lexicographic order of that."""
    rank = {o: i for i, o in enumerate(objects)}
    rows = [sorted(s, key=rank.__getitem__) for s in sets]
    rows.sort(key=lambda row: (len(row), [rank[o] for o in row]))
    return rows


def run(args: argparse.Namespace) -> int:
    from itl.cli.parse_cmd import read_refexpr
    from itl.logic.model import load_scene
    from itl.logic.semantics import count_referents, referents

    model = load_scene(args.scene)
    ref = read_refexpr(args.expr, args.lf, args.domain)
    count = count_referents(ref, model)
    if args.count:
        print(json.dumps({"count": count}))
        return 0
    if count > PRINT_LIMIT:
        raise ItlError(f"the referent has {count} sets, more than {PRINT_LIMIT} to print; use --count")
    print(json.dumps({"referent": sorted_referent(referents(ref, model), model.objects)}))
    return 0
