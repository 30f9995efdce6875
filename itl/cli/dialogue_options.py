"""The dialogue protocol's options, shared by ``itl train dialogue`` and ``itl experiment dialogue``."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from itl.cli.config_options import add_deprecated, add_setting, given
from itl.errors import ItlError


def add_dialogue_arguments(parser: argparse.ArgumentParser) -> None:
    from itl.experiments.protocols import base as s

    g = parser.add_argument_group("dialogue policy (docs/method.md, Dialogue; also rearrangement/fruit with --question-policy eig)")
    question_set = add_setting(
        g, "--question-set", choices=s.QUESTION_SETS,
        help="dialogue: exploration questions: r, a + r's restrictor, every + r's restrictor (the authors' code, "
             "default) or also a / every over every subset of r's symbols (thesis §5.2)")
    add_deprecated(g, "--questions", question_set)
    add_setting(g, "--entropy", choices=s.ENTROPIES,
                help="H[b] over the marginals of the grounded weights (default) or the weights (Eq. 5.3)")
    add_setting(g, "--entropy-scope", choices=s.ENTROPY_SCOPES,
                help="the atoms H[b] sums over: only those of the task's content symbols (the authors' code, "
                     "default) or those of every symbol learned so far")
    add_setting(g, "--act-value", choices=s.ACT_VALUES,
                help="E[R] of acting: probability of the predicted referent (default) or of the MAP model (Eq. 5.4)")
    g.add_argument("--eig-samples", type=int, default=None, metavar="K",
                   help="Monte Carlo estimate of the expected information gain from K sampled answers "
                        f"(default {s.EIG_SAMPLES.default}: exact)")
    g.add_argument("--c-point", type=float, default=None,
                   help=f"cost per object pointed at (default {s.C_POINT.default:g}; fruit 0.2)")
    g.add_argument("--c-ref", type=float, default=None,
                   help=f"cost per content symbol of a question (default {s.C_REF.default:g}; fruit 0.6)")
    add_setting(g, "--trainer", choices=s.TRAINER_NAMES,
                help=f"dialogue: how SARSA learns θ (default {s.TRAINER.default}): code (the authors' code: Adam, a "
                     "target θ copied every 5 updates, no update after the act, θ0 = [0.2, 1.5], ε = 0), algorithm2 "
                     "(Algorithm 2 with its steps shrunk so none overshoots) or plain (Algorithm 2's steps as printed)")
    g.add_argument("--alpha", type=float, default=None,
                   help="SARSA step size (default: the trainer's, 0.1; code: Adam's learning rate 0.1)")
    g.add_argument("--gamma", type=float, default=None, help="SARSA discount (default: the trainer's, 0.99)")
    g.add_argument("--epsilon", type=float, default=None,
                   help="SARSA exploration after a task's first decision (default: the trainer's, 0.1; code 0)")


def dialogue_fields(args: argparse.Namespace) -> dict:
    """The DialogueConfig fields the shared options set (the config's defaults for those not given)."""
    return given(questions=args.question_set, entropy=args.entropy, entropy_scope=args.entropy_scope,
                 act_value=args.act_value,
                 eig_samples=args.eig_samples, c_point=args.c_point, c_ref=args.c_ref, trainer=args.trainer,
                 alpha=args.alpha, gamma=args.gamma, epsilon=args.epsilon)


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
