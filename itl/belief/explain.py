"""``b.explain(atom)``: where the belief's numbers for one atom come from.

- its base weight w_b (the prior) and grounded weight w_g (the prototype network's output);
- its marginals CON_{w_b}(A | b) and CON_{w_g}(A | b), and its value in MAP_w(b) (for an atom of the rules,
  its value in the MPE world ``b.mpe()``, where the rules' probabilistic facts take their values too);
- every message of Δ that mentions it, and what that message alone does to it under the base
  weights: *forces* it true/false (alone it leaves one value), or *constrains* it (alone it moves
  the marginal to the value shown); messages that do not mention it act only through other atoms;
- every rule clause that defines it (its predicate is the head) or uses it (body, evidence);
- when MAP and the thresholded marginal (CON > 0.5) disagree, why: the most probable joint
  assignment and the best assignment with the atom flipped, with their probabilities — the
  marginal sums many assignments, MAP picks the single most probable one.
"""

from __future__ import annotations

import html
import textwrap
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from itl.logic.formula import Atom, Formula, Not, conj
from itl.reasoning.query import UnknownName, hint, parse_goal, to_formula
from itl.ties import tie

FORCE_TOL = 1e-12
HTML_WIDTH = 100  # characters per line of the HTML view


@dataclass(frozen=True)
class Explanation:
    atom: str
    kind: str
    base_weight: float | None
    grounded_weight: float | None
    con_base: float
    con_grounded: float
    map_value: bool
    messages: list[tuple[int, str, str, float]] = field(default_factory=list)  # (i, source, effect, CON alone)
    rules: list[tuple[str, str, str]] = field(default_factory=list)  # (block, role, clause)
    disagreement: str | None = None
    map_world: dict[str, bool] | None = None  # set when MAP and the thresholded marginal disagree
    map_probability: float | None = None  # P(MAP assignment | b)
    flipped_world: dict[str, bool] | None = None  # the best assignment with the atom flipped
    flipped_probability: float | None = None

    @property
    def con(self) -> float:
        return self.con_grounded if self.kind == "grounded" else self.con_base

    def lines(self) -> list[str]:
        w = lambda v: "—" if v is None else f"{v:.4f}"  # noqa: E731
        out = [f"{self.atom}: CON_w_b = {self.con_base:.4f}, CON_w_g = {self.con_grounded:.4f}; "
               f"w_b = {w(self.base_weight)}, w_g = {w(self.grounded_weight)}; "
               f"MAP_w_{self.kind[0]} = {'true' if self.map_value else 'false'}"]
        if self.messages:
            out.append("messages of Δ that mention it (effect of each alone, base weights):")
            out += [f"  Δ{i} {src!r}: {effect}" + (f" (CON alone {p:.4f})" if effect == "constrains" else "")
                    for i, src, effect, p in self.messages]
        else:
            moved = self.base_weight is not None and abs(self.con_base - self.base_weight) > 1e-12
            out.append("no message of Δ mentions it" + (" (Δ acts on it through other atoms)" if moved else ""))
        if self.rules:
            out.append("rules:")
            out += [f"  {block}: {role}: {clause}" for block, role, clause in self.rules]
        if self.disagreement:
            out.append(self.disagreement)
        return out

    def __str__(self) -> str:
        return "\n".join(self.lines())

    def _repr_html_(self) -> str:
        # lines wrapped between words (a notebook's output CSS breaks a long <pre> line inside a word)
        wrapped = "\n".join(textwrap.fill(line, HTML_WIDTH, subsequent_indent="    ", break_long_words=False,
                                           break_on_hyphens=False) for line in self.lines())
        return ("<pre style='white-space: pre-wrap; word-break: normal; overflow-wrap: normal'>"
                + html.escape(wrapped) + "</pre>")


def _literal(key: str, value: bool) -> Formula:
    a = _atom(key)
    return a if value else Not(a)


def _atom(key: str) -> Atom:
    g = parse_goal(key)
    f = to_formula(g.term, key)
    if not isinstance(f, Atom):
        raise UnknownName(f"explain() takes one ground atom, not {key!r}")
    return f


def _world(assign: dict[str, bool]) -> Formula:
    return conj(*(_literal(k, v) for k, v in assign.items()))


def _true(assign: dict[str, bool]) -> str:
    return "{" + ", ".join(k for k, v in assign.items() if v) + "}"


def _rules_about(b: Any, pred: str) -> list[tuple[str, str, str]]:
    from problog.logic import AnnotatedDisjunction, Clause, Term
    from problog.program import PrologString

    out = []
    for src in b.rules():
        for c in PrologString(src.text):
            if isinstance(c, AnnotatedDisjunction):
                heads, body = list(c.heads), c.body
            elif isinstance(c, Clause):
                heads, body = [c.head], c.body
            elif isinstance(c, Term):
                heads, body = [c], None
            else:  # pragma: no cover
                continue
            text = str(c)
            if any(h.functor == "evidence" for h in heads):
                if _mentions(heads[0], pred):
                    out.append((str(src.name), "evidence", text))
            elif any(h.functor == pred for h in heads):
                out.append((str(src.name), "defines", text))
            elif body is not None and _mentions(body, pred):
                out.append((str(src.name), "uses", text))
    return out


def _mentions(term: Any, pred: str) -> bool:
    if getattr(term, "functor", None) == pred:
        return True
    return any(_mentions(a, pred) for a in getattr(term, "args", ()))


def explain(b: Any, atom: str, kind: str = "grounded", *, base_theory: Callable[[], Any]) -> Explanation:
    """``base_theory()`` compiles the belief's base program without Δ (passed in by the belief)."""
    from itl.belief.mpe import canonical_mpe
    from itl.errors import InconsistentEvidence

    cg, cb = b.marginals("grounded"), b.marginals("base")
    key = atom.replace(" ", "")
    if key not in cg:
        raise UnknownName(f"{atom!r} is not an atom of the belief{hint(key, cg)}")
    a = _atom(key)
    s = b._s
    weights = b.weights(kind)
    mp = b.map_assignment(kind)
    if key in mp:
        map_value = mp[key]
    else:  # a rule's own probabilistic fact or a derived atom: its value in the MPE world (b.mpe()), which
        # sets the rules' facts too (averaging over them instead could contradict that world)
        world = b.mpe(kind)
        map_value = world.facts[key] if key in world.facts else world.derived.get(key, cg[key] > 0.5)
    # messages that mention the atom, each alone on the base program
    messages = []
    mentioned = [(i, f, src) for i, (f, src) in enumerate(s.delta, start=1) if key in {x.key for x in f.atoms()}]
    if mentioned:
        base = base_theory()
        for i, f, src in mentioned:
            g = b._prepare(f)
            p = base.conjoin(g).probability(a, weights=s.base_weights)
            effect = "forces true" if p >= 1 - FORCE_TOL else "forces false" if p <= FORCE_TOL else "constrains"
            messages.append((i, src or str(f), effect, p))
    # MAP vs thresholded marginal
    con = cg[key] if kind == "grounded" else cb[key]
    disagreement = None
    p_map = p_alt = alt = None
    if key in mp and map_value != (con > 0.5):
        p_map = b.theory.probability(_world(mp), weights=weights)
        try:
            flipped = b.theory.conjoin(_literal(key, not map_value))
            alt = canonical_mpe(flipped, weights, b.atoms())
            p_alt = b.theory.probability(_world(alt), weights=weights)
            alt_text = f"the best assignment with {key} {'true' if not map_value else 'false'} is {_true(alt)} " \
                       f"(P = {p_alt:.4g})"
            if tie(p_alt, p_map, atol=0.0):  # the MAP's tie rule: relative tolerance only
                from itl.belief.mpe import TIE_RULE

                alt_text += f" — a tie, and {TIE_RULE}"
        except InconsistentEvidence:
            alt = p_alt = None
            alt_text = f"no assignment with {key} {'true' if not map_value else 'false'} is possible"
        disagreement = (f"MAP and the marginal disagree: CON = {con:.4f} but MAP has {key} "
                        f"{'true' if map_value else 'false'}.  The most probable joint assignment (true atoms) is "
                        f"{_true(mp)} (P = {p_map:.4g}); {alt_text}.  The marginal sums all assignments; MAP "
                        "is the single most probable one.")
    return Explanation(key, kind, s.base_weights.get(key), s.grounded_weights.get(key), cb[key], cg[key],
                       bool(map_value), messages, _rules_about(b, a.pred), disagreement,
                       dict(mp) if disagreement else None, p_map, alt, p_alt)


__all__ = ["Explanation", "explain"]
