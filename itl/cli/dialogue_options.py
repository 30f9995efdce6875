"""The dialogue protocol's options, shared by ``itl train dialogue`` and ``itl experiment dialogue``."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from itl.errors import ItlError


def add_dialogue_arguments(parser: argparse.ArgumentParser) -> None:
    g = parser.add_argument_group("dialogue policy (docs/method.md, Dialogue; also rearrangement/fruit with --question-policy eig)")
    g.add_argument("--questions", choices=["code", "subsets"], default="code",
                   help="exploration questions: r, a + r's restrictor, every + r's restrictor (the authors' code, "
                        "default) or also a / every over every subset of r's symbols (thesis §5.2)")
    g.add_argument("--entropy", choices=["marginals", "weights"], default="marginals",
                   help="H[b] over the marginals of the grounded weights (default) or the weights (Eq. 5.3)")
    g.add_argument("--act-value", choices=["referent", "model"], default="referent",
                   help="E[R] of acting: probability of the predicted referent (default) or of the MAP model (Eq. 5.4)")
    g.add_argument("--eig-samples", type=int, default=0, metavar="K",
                   help="Monte Carlo estimate of the expected information gain from K sampled answers (default 0: exact)")
    g.add_argument("--c-point", type=float, default=None,
                   help="cost per object pointed at (default 0.1; fruit 0.2)")
    g.add_argument("--c-ref", type=float, default=None,
                   help="cost per content symbol of a question (default 0.1; fruit 0.6)")
    g.add_argument("--alpha", type=float, default=0.1, help="SARSA step size (default 0.1)")
    g.add_argument("--gamma", type=float, default=0.99, help="SARSA discount (default 0.99)")
    g.add_argument("--epsilon", type=float, default=0.1, help="SARSA exploration after a task's first decision")


def dialogue_fields(args: argparse.Namespace) -> dict:
    """The DialogueConfig fields the shared options set."""
    return {"questions": args.questions, "entropy": args.entropy, "act_value": args.act_value,
            "eig_samples": args.eig_samples, "c_point": 0.1 if args.c_point is None else args.c_point,
            "c_ref": 0.1 if args.c_ref is None else args.c_ref, "alpha": args.alpha,
            "gamma": args.gamma, "epsilon": args.epsilon}


def read_theta_file(path: str) -> dict[str, list[float]]:
    """θ per agent from a JSON file: ``{"sem": [0.2, 1.5], ...}`` or ``itl train dialogue``'s theta.json."""
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ItlError(f"--theta {path}: no such file (expected train, thesis or a theta.json)") from None
    except (OSError, ValueError) as exc:
        raise ItlError(f"--theta {path}: not a JSON file ({str(exc).splitlines()[0]})") from None
    theta = data.get("theta", data) if isinstance(data, dict) else None
    if not isinstance(theta, dict) or not theta:
        raise ItlError(f"--theta {path}: expected an object agent -> [θ1, θ2]")
    return {str(k): v for k, v in theta.items()}
