"""``itl scene``: render a simulated scene and write its ground truth and object patches.

Writes ``scene.png`` (RGB from ``--view``), ``scene.json`` (``{"objects": [{"id", "labels", "bbox", "pose"},
...]}``, boxes in top-down pixels) and ``patches/<id>.png``.  With ``--pick-place`` the Panda executes one
pick-and-place (a block moved next to another by a spatial relation, or an apple into the basket) and
``before.png`` / ``after.png`` are written as well.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from itl.errors import ItlError, SceneDescriptionError
from itl.logic.model import MOVE_RELATIONS


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("scene", help="render a simulated tabletop scene (blocks or fruit) with ground truth",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--domain", choices=("blocks", "fruit"), default="blocks")
    p.add_argument("--objects", type=int, default=None, metavar="N", help="number of blocks (4-32; above 16 on a larger stretch of the table) / apples (4-10) (default: from the seed, 4-10 blocks)")
    p.add_argument("--seed", type=int, required=True, metavar="S")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--view", choices=("top", "side", "bird"), default="top", help="camera of scene.png (default top)")
    p.add_argument("--pick-place", action="store_true", help="execute one arm pick-and-place; write before.png and after.png")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import cv2
    import numpy as np
    from itl_sims.env import TabletopEnv
    from itl_sims.perception import crop
    from itl_sims.scene import rng_for

    if args.seed < 0:
        raise SceneDescriptionError(f"--seed must be a non-negative integer, got {args.seed}")
    if not args.out.strip():
        raise ItlError("--out is empty: name an output folder")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ItlError(f"--out {out} exists and is not a directory")
    env = TabletopEnv(args.domain, n_objects=args.objects, mode="executed" if args.pick_place else "kinematic")
    obs, _ = env.reset(seed=args.seed)
    (out / "patches").mkdir(parents=True, exist_ok=True)

    def save(name: str, img: np.ndarray) -> None:
        if not cv2.imwrite(str(out / name), np.ascontiguousarray(img[..., ::-1])):
            raise ItlError(f"could not write {out / name}")

    def dump(name: str, records: list[dict]) -> None:
        (out / name).write_text(json.dumps({"domain": args.domain, "seed": args.seed, "objects": records}, indent=1) + "\n")

    save("scene.png", obs["image"] if args.view == "top" else env.render(args.view))
    dump("scene.json", obs["objects"])
    for rec in obs["objects"]:
        if rec["kind"] != "basket":
            save(f"patches/{rec['id']}.png", crop(obs["image"], rec["bbox"]))
    msg = f"wrote {out}/scene.png, scene.json and {sum(r['kind'] != 'basket' for r in obs['objects'])} patches"
    if args.pick_place:
        rng = rng_for(args.seed, 11)
        movable = [r["id"] for r in obs["objects"] if r["kind"] != "basket"]
        obj = str(rng.choice(movable))
        if args.domain == "fruit":
            relation, landmark = "inside", "basket"
        else:
            relation = str(rng.choice(list(MOVE_RELATIONS)))
            landmark = str(rng.choice([i for i in movable if i != obj]))
        save("before.png", env.render(args.view))
        res = env.move(obj, relation, landmark)
        save("after.png", env.render(args.view))
        dump("scene_after.json", env.records())
        err = float(np.hypot(res.final.x - res.target.x, res.final.y - res.target.y))
        msg += (f"; moved {obj} {relation} {landmark} in {res.sim_time:.1f} s simulated, {1000 * err:.1f} mm from target"
                "; wrote before.png, after.png, scene_after.json")
    env.close()
    print(msg)
    return 0
