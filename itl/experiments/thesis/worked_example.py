"""The thesis's worked example (§4.3.2; docs/method.md, Update) and the builders of its Tables 4.1 and 4.2.

Four objects with 2-D embeddings, τ = 0.7, all base weights 0.5.  The learner hears English, which is
parsed to LF, analysed (ξ_sem) with the teacher's pointing and conjoined into its belief:

- b1:  "a red cube" → {o2}
- b2:  "the one red cube" → {o2}
- b23: "the one red cube" → {o2}, then "the one blue cube" → {o4}

Table 4.1 reports CON_{w_b}(A | b) and MAP_{w_b}(b); Table 4.2 the support sets, prototypes,
grounded posteriors CON_{w_g}(A | b) and MAP_{w_g}(b).  Cells of symbols the learner is unaware of
in a belief are empty (it is unaware of ``sphere`` throughout and of ``blue`` in b1, b2).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from itl.belief.mpe import TIE_RULE
from itl.logic.atoms import atom_key

OBJECTS: tuple[str, ...] = ("o1", "o2", "o3", "o4")
EMBEDDINGS = np.array([[0.7, 0.2], [0.1, 0.7], [0.6, 0.1], [0.9, 0.8]])
GROUND_TRUTH: dict[str, frozenset[str]] = {
    "blue": frozenset({"o1", "o3", "o4"}),
    "red": frozenset({"o2"}),
    "sphere": frozenset({"o1", "o3"}),
    "cube": frozenset({"o2", "o4"}),
}
SYMBOLS: tuple[str, ...] = ("red", "blue", "sphere", "cube")  # row order of both tables
TAU = 0.7
BELIEFS: dict[str, tuple[tuple[str, tuple[str, ...]], ...]] = {
    "b1": (("a red cube", ("o2",)),),
    "b2": (("the one red cube", ("o2",)),),
    "b23": (("the one red cube", ("o2",)), ("the one blue cube", ("o4",))),
}
MAP_TIE_RULE = "MAP: " + TIE_RULE


@dataclass(frozen=True)
class Step:
    """One message of the example as it flows through the pipeline."""

    english: str
    pointing: tuple[str, ...]
    lf: Any  # RefExpr
    formula: Any  # analysed ground formula ξ_sem(r, D)


def steps(name: str) -> list[Step]:
    """English → LF → ξ_sem for the messages of belief ``name``."""
    from itl.analysis.reference import xi_sem
    from itl.language.parser import parse_refexpr

    out = []
    for text, pointing in BELIEFS[name]:
        ref = parse_refexpr(text)
        out.append(Step(text, pointing, ref, xi_sem(ref, pointing, OBJECTS)))
    return out


def build_belief(name: str) -> Any:
    """The belief b1, b2 or b23: a fresh learner updated with the messages of the worked example."""
    from itl.belief import Belief

    if name not in BELIEFS:
        raise KeyError(f"unknown belief {name!r}; choose from {', '.join(BELIEFS)}")
    b = Belief(OBJECTS, EMBEDDINGS, tau=TAU, default_prior=0.5)
    for step in steps(name):
        b.update(step.formula, source=f"{step.english} -> {{{', '.join(step.pointing)}}}")
    return b


def build_beliefs() -> dict[str, Any]:
    return {name: build_belief(name) for name in BELIEFS}


def atoms() -> list[str]:
    """Rows of both tables: red, blue, sphere, cube over o1..o4."""
    return [atom_key(p, o) for p in SYMBOLS for o in OBJECTS]


def exact(value: float, max_denominator: int = 100) -> str:
    """``1/3`` when the float is a small fraction up to rounding (1e-12), else 4 decimals."""
    f = Fraction(value).limit_denominator(max_denominator)
    if abs(float(f) - value) <= 1e-12:
        return str(f.numerator) if f.denominator == 1 else f"{f.numerator}/{f.denominator}"
    return f"{value:.4f}"


def exact_marginals(belief: Any, kind: str = "base") -> dict[str, Fraction]:
    """CON_w(A | b) by exact enumeration (Fraction arithmetic), checked against the engine's floats.

    The example is small enough to enumerate, so its tables print exact values: 1/3, not
    0.33333333333333337.  A disagreement beyond 1e-9 with the compiled circuit is an error.
    """
    from itl.errors import ItlError
    from itl.logic.enumeration import weighted_marginals

    weights = belief.weights(kind)
    _, exact_m = weighted_marginals(belief.delta_formula(), belief.atoms(), {k: Fraction(v) for k, v in weights.items()})
    engine = belief.marginals(kind)
    for a, p in exact_m.items():
        if abs(float(p) - engine[a]) > 1e-9:
            raise ItlError(f"engine and enumeration disagree on CON({a}): {engine[a]!r} vs {float(p)!r}")
    return exact_m


# ---- Table 4.1 ------------------------------------------------------------------------------------

def table_4_1(beliefs: dict[str, Any] | None = None) -> list[dict[str, Any]]:
    """Rows ``{atom, con_b1.., map_b1..}``; None where the learner is unaware of the symbol."""
    beliefs = beliefs or build_beliefs()
    rows = []
    cons = {n: {a: float(p) for a, p in exact_marginals(b, "base").items()} for n, b in beliefs.items()}
    maps = {n: b.map_assignment("base") for n, b in beliefs.items()}
    for a in atoms():
        row: dict[str, Any] = {"atom": a}
        for n in BELIEFS:
            row[f"con_{n}"] = cons[n].get(a) if a in maps[n] else None
        for n in BELIEFS:
            row[f"map_{n}"] = int(maps[n][a]) if a in maps[n] else None
        rows.append(row)
    return rows


TABLE_4_1_COLUMNS = ["atom"] + [f"con_{n}" for n in BELIEFS] + [f"map_{n}" for n in BELIEFS]


# ---- Table 4.2 ------------------------------------------------------------------------------------

def _vec(v: np.ndarray) -> str:
    return "[" + ", ".join(f"{x:.4f}" for x in v) + "]"


def support_table(belief: Any) -> list[dict[str, Any]]:
    """Per symbol: S⁺/S⁻ (object ids), whether a fallback entry was used, z⁺ and z⁻."""
    mem, protos, tau = belief.memory, belief.prototypes, belief.tau
    out = []
    ids = [o for _, o in mem.ids]
    for j, p in enumerate(belief.vocabulary):
        pos, neg = mem.support(p, tau)
        zp, zn = protos.positive[j], protos.negative[j]
        out.append({"symbol": p, "pos": [ids[i] for i in pos], "neg": [ids[i] for i in neg],
                    "pos_fallback": ids[protos.pos_fallback[j]] if protos.pos_fallback[j] >= 0 else None,
                    "neg_fallback": ids[protos.neg_fallback[j]] if protos.neg_fallback[j] >= 0 else None,
                    "z_pos": zp, "z_neg": zn})
    return out


def _membership(obj: str, s: dict[str, Any]) -> str:
    if obj in s["pos"]:
        return "+"
    if obj in s["neg"]:
        return "-"
    marks = []
    if s["pos_fallback"] == obj:
        marks.append("+*")
    if s["neg_fallback"] == obj:
        marks.append("-*")
    return " ".join(marks)


def table_4_2(beliefs: dict[str, Any] | None = None) -> list[dict[str, Any]]:
    """One row per belief × aware atom: label y, support membership, prototypes, w_g, CON_{w_g}, MAP_{w_g}."""
    beliefs = beliefs or build_beliefs()
    rows = []
    for n, b in beliefs.items():
        labels, wg = b.labels(), b.grounded_weights
        con = {a: float(p) for a, p in exact_marginals(b, "grounded").items()}
        mp = b.map_assignment("grounded")
        sup = {s["symbol"]: s for s in support_table(b)}
        for a in atoms():
            if a not in mp:
                continue
            p, o = a[: a.index("(")], a[a.index("(") + 1: -1]
            s = sup[p]
            rows.append({"belief": n, "atom": a, "label": labels[a], "support": _membership(o, s),
                         "z_pos": s["z_pos"], "z_neg": s["z_neg"], "weight": wg[a], "grounded": con[a],
                         "map": int(mp[a])})
    return rows


TABLE_4_2_COLUMNS = ["belief", "atom", "label", "support", "z_pos", "z_neg", "weight", "grounded", "map"]


# ---- rendering --------------------------------------------------------------------------------------

def _grid(header: Sequence[str], body: Sequence[Sequence[str]]) -> str:
    widths = [max(len(h), *(len(r[i]) for r in body)) for i, h in enumerate(header)]
    line = lambda cells: "  ".join(c.ljust(w) for c, w in zip(cells, widths, strict=True)).rstrip()  # noqa: E731
    return "\n".join([line(header), line(["-" * w for w in widths]), *(line(r) for r in body)])


def table_4_1_frame(rows: Sequence[dict[str, Any]] | None = None) -> Any:
    """Table 4.1 as a tidy DataFrame: one row per belief × atom the learner is aware of, columns
    ``belief, atom, con`` (float) and ``map`` (int 0/1) — no blanks, so every column stays numeric."""
    import pandas as pd

    rows = table_4_1() if rows is None else rows
    data = [{"belief": n, "atom": r["atom"], "con": float(r[f"con_{n}"]), "map": int(r[f"map_{n}"])}
            for n in BELIEFS for r in rows if r[f"con_{n}"] is not None]
    return pd.DataFrame(data, columns=["belief", "atom", "con", "map"])


def table_4_2_frame(rows: Sequence[dict[str, Any]] | None = None) -> Any:
    """Table 4.2 as a DataFrame with z⁺/z⁻ split into one numeric column per dimension
    (``z_pos_1, z_pos_2, ..., z_neg_1, ...``) and ``map`` as int 0/1."""
    import pandas as pd

    rows = table_4_2() if rows is None else rows
    data = []
    for r in rows:
        row = {c: r[c] for c in TABLE_4_2_COLUMNS if c not in ("z_pos", "z_neg")}
        row.update({f"z_pos_{d + 1}": float(v) for d, v in enumerate(r["z_pos"])})
        row.update({f"z_neg_{d + 1}": float(v) for d, v in enumerate(r["z_neg"])})
        data.append(row)
    frame = pd.DataFrame(data)
    dims = [c for c in frame.columns if c.startswith("z_")]
    order = [c for c in TABLE_4_2_COLUMNS if c not in ("z_pos", "z_neg", "weight", "grounded", "map")]
    return frame[order + dims + ["weight", "grounded", "map"]]


def _frame_csv(frame: Any) -> str:
    return frame.to_csv(index=False, lineterminator="\n")


def render_table_4_1(rows: Sequence[dict[str, Any]], fmt: str = "text") -> str:
    if fmt == "csv":
        return _frame_csv(table_4_1_frame(rows))
    header = ["atom", *(f"CON {n}" for n in BELIEFS), *(f"MAP {n}" for n in BELIEFS)]
    body = [[r["atom"], *("—" if r[f"con_{n}"] is None else exact(r[f"con_{n}"]) for n in BELIEFS),
             *("—" if r[f"map_{n}"] is None else str(r[f"map_{n}"]) for n in BELIEFS)] for r in rows]
    title = ("Table 4.1  CON_{w_b}(A | b) and MAP_{w_b}(b) of the worked example (thesis §4.3.2)\n"
             "b1: \"a red cube\" -> {o2};  b2: \"the one red cube\" -> {o2};  "
             "b23: b2 + \"the one blue cube\" -> {o4};  base weights 0.5\n")
    notes = ("\n— : the learner is unaware of the symbol in that belief.\n" + MAP_TIE_RULE + ".\n")
    return title + _grid(header, body) + "\n" + notes


def render_table_4_2(rows: Sequence[dict[str, Any]], beliefs: dict[str, Any] | None = None,
                     fmt: str = "text") -> str:
    if fmt == "csv":
        return _frame_csv(table_4_2_frame(rows))
    beliefs = beliefs or build_beliefs()
    out = [f"Table 4.2  support, prototypes and grounded posteriors of the worked example (tau = {TAU} nats)",
           "w_g(p(o)) = sigmoid(cos(x_o, z+_p) - cos(x_o, z-_p));  grounded = CON_{w_g}(A | b);  "
           "map = MAP_{w_g}(b)", ""]
    for n, b in beliefs.items():
        out.append(f"== {n} ==")
        sup_rows = []
        for s in support_table(b):
            pos = ", ".join(s["pos"]) or f"∅ -> {s['pos_fallback']} (fallback)"
            neg = ", ".join(s["neg"]) or f"∅ -> {s['neg_fallback']} (fallback)"
            sup_rows.append([s["symbol"], pos, neg, _vec(s["z_pos"]), _vec(s["z_neg"])])
        out.append(_grid(["symbol", "S+", "S-", "z+", "z-"], sup_rows))
        out.append("")
        body = [[r["atom"], exact(r["label"]), r["support"] or "", f"{r['weight']:.4f}", f"{r['grounded']:.4f}",
                 str(r["map"])] for r in rows if r["belief"] == n]
        out.append(_grid(["atom", "y = CON_wb", "support", "w_g", "CON_wg", "MAP_wg"], body))
        out.append("")
    out.append("support: + in S+, - in S-, +*/-* the fallback entry of an empty S+/S-.")
    out.append(MAP_TIE_RULE + ".")
    return "\n".join(out) + "\n"
