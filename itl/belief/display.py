"""A belief in Jupyter: pandas frames (marginals, support memory, prototypes) and an HTML grid.

The grid is objects × symbols; each cell shows CON_{w_g}(p(o) | b) large, and below it the base
weight w_b and the grounded weight w_g that produced it — the three numbers a reader compares to
see what the conversation (Δ) and the prototype network each contributed.  A MAP-true atom is bold.
"""

from __future__ import annotations

import html
from collections.abc import Mapping, Sequence
from typing import Any

HIDDEN_PREFIX = "choice("  # ProbLog's internal atoms of probabilistic rules: not the user's atoms


def reported_marginals(atoms: Sequence[str], marginals: Mapping[str, float]) -> dict[str, float]:
    """The belief's marginals: grounded atoms p(o) first (object-major), then the rules' atoms and
    derived queries in program order; ProbLog's hidden choice atoms of probabilistic rules omitted."""
    out = {a: float(marginals[a]) for a in atoms if a in marginals}
    for k, v in marginals.items():
        if k not in out and not k.startswith(HIDDEN_PREFIX) and "#" not in k:
            out[k] = float(v)
    return out


def _split(key: str) -> tuple[str, str]:
    pred, _, rest = key.partition("(")
    return pred, rest[:-1] if rest else ""


def marginals_frame(b: Any) -> Any:
    import pandas as pd

    wb, wg = b.base_weights, b.grounded_weights
    cb, cg = b.marginals("base"), b.marginals("grounded")
    mp = b.map_assignment("grounded")
    rows = []
    for key in cg:
        pred, args = _split(key)
        rows.append({"atom": key, "symbol": pred, "object": args, "base_weight": wb.get(key, float("nan")),
                     "grounded_weight": wg.get(key, float("nan")), "con_base": cb.get(key, float("nan")),
                     "con_grounded": cg[key], "map": mp.get(key)})
    frame = pd.DataFrame(rows, columns=["atom", "symbol", "object", "base_weight", "grounded_weight", "con_base",
                                        "con_grounded", "map"])
    if frame["map"].notna().all():
        frame["map"] = frame["map"].astype(bool)
    return frame


def memory_frame(b: Any) -> Any:
    """One row per support entry: scene, object, embedding x_1..x_d, label y_<symbol> per symbol."""
    import pandas as pd

    mem = b.memory
    x, y = mem.all_x(), mem.all_y()
    data: dict[str, Any] = {"scene": [s for s, _ in mem.ids], "object": [o for _, o in mem.ids]}
    for d in range(x.shape[1]):
        data[f"x_{d + 1}"] = x[:, d]
    for j, p in enumerate(mem.symbols):
        data[f"y_{p}"] = y[:, j]
    return pd.DataFrame(data)


def prototypes_frame(b: Any) -> Any:
    """One row per symbol: z⁺ and z⁻ by dimension, sizes of S⁺/S⁻, and any fallback entry used."""
    import pandas as pd

    protos, mem = b.prototypes, b.memory
    rows = []
    if protos is not None:
        ids = [o for _, o in mem.ids]
        for j, p in enumerate(protos.symbols):
            pos, neg = mem.support(p, b.tau)
            row: dict[str, Any] = {"symbol": p, "n_pos": len(pos), "n_neg": len(neg)}
            row.update({f"z_pos_{d + 1}": float(v) for d, v in enumerate(protos.positive[j])})
            row.update({f"z_neg_{d + 1}": float(v) for d, v in enumerate(protos.negative[j])})
            row["pos_fallback"] = ids[protos.pos_fallback[j]] if protos.pos_fallback[j] >= 0 else None
            row["neg_fallback"] = ids[protos.neg_fallback[j]] if protos.neg_fallback[j] >= 0 else None
            rows.append(row)
    return pd.DataFrame(rows)


FRAMES = {"marginals": marginals_frame, "memory": memory_frame, "prototypes": prototypes_frame}


def belief_frame(b: Any, what: str = "marginals") -> Any:
    if what not in FRAMES:
        raise ValueError(f"to_frame() shows {', '.join(repr(k) for k in FRAMES)}, not {what!r}")
    return FRAMES[what](b)


def _shade(p: float) -> str:
    """Background from white (0) to a light blue (1)."""
    r = int(255 - 110 * p)
    g = int(255 - 60 * p)
    return f"rgb({r},{g},255)"


def belief_html(b: Any) -> str:
    """Objects × symbols grid of CON_{w_g}, with w_b and w_g per cell; then the rules' probabilistic facts,
    the derived atoms (rule heads) and Δ."""
    cg = b.marginals("grounded")
    wb, wg = b.base_weights, b.grounded_weights
    mp = b.map_assignment("grounded")
    head = "".join(f"<th>{html.escape(p)}</th>" for p in b.vocabulary)
    body = []
    for o in b.objects:
        cells = []
        for p in b.vocabulary:
            key = f"{p}({o})"
            con = cg[key]
            weight = "bold" if mp.get(key) else "normal"
            cells.append(f'<td style="background:{_shade(con)};text-align:center;padding:2px 8px">'
                         f'<span style="font-size:1.1em;font-weight:{weight}">{con:.3f}</span><br>'
                         f'<small>w<sub>b</sub> {wb[key]:.2f} · w<sub>g</sub> {wg[key]:.2f}</small></td>')
        body.append(f"<tr><th>{html.escape(o)}</th>{''.join(cells)}</tr>")
    grid = (f"<table><thead><tr><th></th>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"
            if b.vocabulary else "<p>(no symbols known yet)</p>")
    atoms = set(b.atoms())
    rule_facts = set(b.theory.atoms) - atoms  # the rules' own probabilistic facts (0.6::on(o1,o2).)
    facts = [(k, v) for k, v in cg.items() if k in rule_facts]
    derived = [(k, v) for k, v in cg.items() if k not in atoms and k not in rule_facts]
    extra = "".join(f"<p>{title}: " + ", ".join(f"<code>{html.escape(k)}</code> {v:.3f}" for k, v in part) + "</p>"
                    for title, part in (("probabilistic facts of the rules", facts),
                                        ("derived atoms (rule heads)", derived)) if part)
    msgs = "".join(f"<li>{html.escape(src or str(f))}</li>" for f, src in b.delta)
    rules = ", ".join(html.escape(str(r.name)) for r in b.rules())
    return (f"<div><p><b>Belief</b>: {len(b.objects)} objects, vocabulary {html.escape(', '.join(b.vocabulary))}"
            f"; τ = {b.tau} nats; |S| = {len(b.memory)}{'; rules: ' + rules if rules else ''}</p>"
            f"{grid}<p><small>cell: CON<sub>w_g</sub>(p(o) | b), bold when true in MAP<sub>w_g</sub>(b)"
            f"</small></p>{extra}{'<p>Δ:</p><ol>' + msgs + '</ol>' if msgs else ''}</div>")


__all__ = ["belief_frame", "belief_html", "marginals_frame", "memory_frame", "prototypes_frame", "reported_marginals"]
