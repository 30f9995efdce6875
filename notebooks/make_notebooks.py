"""Writes the notebooks (python notebooks/make_notebooks.py); with ``--execute`` also runs them and stores
their outputs (``--execute 03_reference_resolution.ipynb`` for some only).

The notebooks are generated so that their code stays reviewable as plain Python; every cell that
shows a number also asserts it, and tests/test_notebooks.py executes them (figures must come out as
images: the notebooks use the inline backend, which works headless).  The committed notebooks carry
their outputs, so that their figures show on the repository's web page; without ``--execute`` the
outputs of unchanged cells are kept (see notebooks/stored_outputs.py for what is stored and how the
test checks that it is current).
"""

from __future__ import annotations

import argparse
import copy
import importlib.util
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

import nbformat as nbf

HERE = Path(__file__).resolve().parent


def stored_outputs():  # noqa: ANN201 - the module beside this script (notebooks/ is not a package)
    spec = importlib.util.spec_from_file_location("stored_outputs", Path(__file__).resolve().parent / "stored_outputs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def md(text: str) -> nbf.NotebookNode:
    return nbf.v4.new_markdown_cell(text.strip())


def code(text: str) -> nbf.NotebookNode:
    return nbf.v4.new_code_cell(text.strip())


NB1 = [
    md("""
# Exploring inferences: the thesis's worked example, step by step

Four objects, 2-D embeddings, τ = 0.7 nats, all base weights 0.5 (thesis §4.3.2; `itl reproduce
table-4.1|table-4.2` prints the same tables, see the README).  We follow one message through the whole pipeline:
English → LF → analysed formula → ProbLog program → CON and MAP → support → prototypes → grounded weights.
"""),
    code("""
%matplotlib inline
from fractions import Fraction

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from IPython.display import display

from itl.analysis.reference import xi_base, xi_sem
from itl.belief import Belief
from itl.experiments.thesis import worked_example as we
from itl.language.parser import parse_refexpr

pd.DataFrame(we.EMBEDDINGS, index=list(we.OBJECTS), columns=["x_1", "x_2"])
"""),
    md("## 1. English → logical form"),
    code("""
ref = parse_refexpr("the one red cube")
assert str(ref) == "<_the_1_q x. red(x) ∧ cube(x)>"
ref
"""),
    md("""
## 2. Formal semantic analysis

The teacher points at o2.  The base analysis only says o2 is a red cube; the full analysis adds what
*the one* entails about the rest of the scene: no other object is a red cube.
"""),
    code("""
phi = xi_sem(ref, ["o2"], we.OBJECTS)
assert "¬(red(o1) ∧ cube(o1))" in str(phi)
formulas = pd.DataFrame({"analysis": ["ξ_base", "ξ_sem"], "formula": [str(xi_base(ref, ["o2"], we.OBJECTS)), str(phi)]})
formulas.style.hide(axis="index").set_uuid("formulas").set_properties(**{"text-align": "left", "white-space": "normal"})
"""),
    md("## 3. The belief and its ProbLog program\n\nIn a notebook a belief shows itself as a grid: objects × symbols, "
       "each cell CON under the grounded weights with the base weight w_b and grounded weight w_g below it."),
    code("""
b = Belief(we.OBJECTS, we.EMBEDDINGS, tau=we.TAU)
b.update(phi, source="the one red cube -> {o2}")
assert "nn(grounder, [o1]) :: red(o1)." in b.program()
b
"""),
    md("The program shows the grounded atoms as neural facts (display only, as its comment says); "
       "`b.to_problog()` resolves them to the numbers the engine compiles:"),
    code("""
print(b.program())
"""),
    md("## 4. CON and MAP under the base weights (Table 4.1, belief b2)"),
    code("""
exact = we.exact_marginals(b, "base")
frame = b.to_frame()
frame["con_base_exact"] = [str(exact[a]) for a in frame["atom"]]
assert exact["red(o1)"] == Fraction(1, 3) and exact["red(o2)"] == 1
assert abs(frame.set_index("atom").loc["cube(o4)", "con_base"] - 1 / 3) < 1e-12
frame
"""),
    md("All three beliefs of the example side by side (`itl reproduce table-4.1`), and a heatmap of CON "
       "across b1, b2, b23 (blank: the learner is unaware of the symbol in that belief):"),
    code("""
beliefs = we.build_beliefs()
t41 = we.table_4_1_frame()
con = t41.pivot(index="atom", columns="belief", values="con").reindex(we.atoms())[list(we.BELIEFS)]
assert abs(con.loc["red(o1)", "b23"] - 0.4) < 1e-12 and abs(con.loc["cube(o1)", "b23"] - 0.2) < 1e-12
assert np.isnan(con.loc["sphere(o1)", "b1"])
fig, ax = plt.subplots(figsize=(4, 6))
im = ax.imshow(con.to_numpy(dtype=float), cmap="viridis", vmin=0, vmax=1, aspect="auto")
ax.set_xticks(range(con.shape[1]), con.columns)
ax.set_yticks(range(con.shape[0]), con.index)
for i in range(con.shape[0]):
    for j in range(con.shape[1]):
        v = con.iat[i, j]
        if not np.isnan(v):
            ax.text(j, i, we.exact(v), ha="center", va="center", color="white" if v < 0.6 else "black")
ax.set_title("CON_w_b(A | b)")
fig.colorbar(im, ax=ax, shrink=0.6)
plt.show()
"""),
    md("""
## 5. Support sets and prototypes

Labels y = CON_{w_b}: positive support S⁺ = {y > 0.5, H(y) ≤ τ}, negative S⁻ = {y < 0.5, H(y) ≤ τ}.
H(1/3) = 0.637 nats ≤ 0.7, so in b2 the three other objects are negative examples of `red`.
"""),
    code("""
zp, zn = b.prototypes.of("red")
x = we.EMBEDDINGS
assert np.allclose(zp, x[1]) and np.allclose(zn, (2 / 3) * (x[0] + x[2] + x[3]) / 3)
display(b.to_frame("memory"))
b.to_frame("prototypes")
"""),
    md("## 6. Grounded weights w_g(p(o)) = σ(cos(x, z⁺) − cos(x, z⁻)) and the grounded posteriors"),
    code("""
def cos(a, c):
    return a @ c / np.linalg.norm(a) / np.linalg.norm(c)

rows = []
for i, o in enumerate(we.OBJECTS):
    w = 1 / (1 + np.exp(-(cos(x[i], zp) - cos(x[i], zn))))
    assert abs(w - b.grounded_weights[f"red({o})"]) < 1e-12
    rows.append({"object": o, "w_g(red) by hand": w, "w_g(red)": b.grounded_weights[f"red({o})"],
                 "CON_w_g(red)": b.marginals()[f"red({o})"]})
print("entropy of the belief:", round(b.entropy(), 4), "nats")
pd.DataFrame(rows)
"""),
    md("Table 4.2 (`itl reproduce table-4.2`) as a frame, z⁺/z⁻ one column per dimension:"),
    code("""
we.table_4_2_frame()
"""),
    md("## 7. Why is an atom what it is?\n\n`explain` lists the messages and rules that force or constrain an atom; "
       "where MAP and the thresholded marginal disagree it shows the two competing joint assignments."),
    code("""
b23 = beliefs["b23"]
e = b23.explain("blue(o1)")
assert e.disagreement is not None and e.flipped_probability <= e.map_probability
e
"""),
    md("## 8. The embeddings and the prototypes of b23"),
    code("""
fig, axes = plt.subplots(1, len(b23.vocabulary), figsize=(4.6 * len(b23.vocabulary), 4))
for ax, p in zip(axes, b23.vocabulary, strict=True):
    zp, zn = b23.prototypes.of(p)
    dots = ax.scatter(x[:, 0], x[:, 1], c=[b23.labels()[f"{p}({o})"] for o in we.OBJECTS], cmap="coolwarm",
                      vmin=0, vmax=1, s=80, zorder=2)
    for i, o in enumerate(we.OBJECTS):
        ax.annotate(f"{o} ({b23.grounded_weights[f'{p}({o})']:.2f})", x[i], textcoords="offset points", xytext=(5, 5))
    ax.scatter(*zp, marker="+", s=260, c="black", linewidths=2.5, label="z⁺", zorder=4)  # above the dots
    ax.scatter(*zn, marker="x", s=140, c="dimgrey", linewidths=2, label="z⁻", zorder=4)
    fig.colorbar(dots, ax=ax, shrink=0.8, label=f"label y = CON_w_b({p}(o))")
    ax.set_title(f"{p}: labels (colour), w_g (text)")
    ax.set_xlim(0, 1.3)  # room for the labels of the objects on the right
    ax.set_ylim(0, 1.0)
    ax.legend()
fig.tight_layout()
assert len(axes) == 3
plt.show()
"""),
    md("## 9. The circuit\n\n`to_dot()` gives the compiled SDD of Δ as Graphviz text, literals named by their atoms. "
       "`dot_figure` draws that text with matplotlib, so the picture shows wherever the notebook runs; with the "
       "`graphviz` package and Graphviz's `dot` program installed, `render_dot(small.to_dot())` gives Graphviz's layout."),
    code("""
from itl.reasoning.dot_figure import dot_figure, parse_dot

small = Belief(["o1", "o2"], we.EMBEDDINGS[:2], tau=we.TAU)
small.update(xi_sem(parse_refexpr("the one red cube"), ["o2"], small.objects))
print(f"circuit size {small.theory.size}, {small.theory.node_count} decision nodes")
fig = dot_figure(small.to_dot())
nodes, edges = parse_dot(small.to_dot())
assert len(fig.axes[0].texts) == len(nodes) + len(edges)  # every node and edge of the DOT text is drawn
plt.show()
"""),
]

NB2 = [
    md("""
# Writing rules, asking queries

The belief is a ProbLog program, and you can talk to it in ProbLog: ask queries and give evidence in
ProbLog syntax, add rules — from a string or a `.pl` file — and export a program the `problog`
command runs.  We start from belief b23 of the worked example (notebook 01; `itl reproduce table-4.1` in the README).
"""),
    code("""
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pandas as pd

import itl_kb
from itl.experiments.thesis import worked_example as we


def fresh():
    return we.build_belief("b23")


b = fresh()
b
"""),
    md("## 1. Queries and evidence in ProbLog syntax\n\n"
       "A ground goal gives a probability; `,` is and, `;` or, `\\+` not.  A goal with variables gives a table "
       "of the instances ProbLog derives.  Evidence (text or a dict) conditions this query only."),
    code("""
p = b.query("\\\\+ red(o1), cube(o2)")
assert abs(p - b.con("\\\\+ red(o1), cube(o2)")) < 1e-15
print("P(¬red(o1) ∧ cube(o2)) =", round(p, 4))
print("P(cube(o1) | blue(o1)) =", round(b.query("cube(o1)", evidence="blue(o1)"), 4))
assert b.query("cube(o1)", evidence={"blue(o1)": True}) == b.query("cube(o1)", evidence="blue(o1)")
b.query("cube(X)")
"""),
    md("## 2. A derived predicate, an atom without arguments, and a probabilistic rule\n\n"
       "Blocks are named, so re-running this cell replaces the block instead of adding it twice."),
    code("""
b.add_rules(\"\"\"
cuboid(X) :- cube(X).
red_cube_present :- red(X), cube(X).
0.8::big(X) :- cube(X).
\"\"\", name="shapes")
b.add_rules("cuboid(X) :- cube(X).\\nred_cube_present :- red(X), cube(X).\\n0.8::big(X) :- cube(X).\\n", name="shapes")
m = b.marginals()
for o in we.OBJECTS:
    assert abs(m[f"cuboid({o})"] - m[f"cube({o})"]) < 1e-12
    assert abs(m[f"big({o})"] - 0.8 * m[f"cube({o})"]) < 1e-12  # one 0.8 rule, not two
assert abs(m["red_cube_present"] - 1.0) < 1e-12
assert b.map_model().unary["cuboid"] == frozenset({"o2", "o4"})
pd.Series({k: v for k, v in m.items() if k.startswith(("cuboid", "big", "red_cube"))}, name="CON_w_g")
"""),
    md("## 3. Rules from a `.pl` file\n\n`kb/example_rules.pl` ships with the package: a derived predicate, a "
       "probabilistic rule, an atom without arguments and a hard constraint (no object is both red and blue)."),
    code("""
print(itl_kb.path("example_rules.pl").read_text())
"""),
    code("""
b = fresh()
before = b.marginals()
b.add_rules(str(itl_kb.path("example_rules.pl")))
m = b.marginals()
assert m["red(o1)"] < before["red(o1)"]
# the constraint relabels the memory; check it by enumeration over o1's (red, blue, cube) worlds
w = b.grounded_weights
r, bl, c = w["red(o1)"], w["blue(o1)"], w["cube(o1)"]
worlds = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1) if not (x and y) and not (z and (x or y))]
mass = lambda t: (r if t[0] else 1 - r) * (bl if t[1] else 1 - bl) * (c if t[2] else 1 - c)  # noqa: E731
assert abs(m["red(o1)"] - sum(mass(t) for t in worlds if t[0]) / sum(map(mass, worlds))) < 1e-12
print([r.name for r in b.rules()])
b
"""),
    md("## 4. A self-contained program: `to_problog`\n\n"
       "Resolved weights, the rules, Δ as evidence and a `query/1` per atom.  The `problog` command on that "
       "file prints the belief's marginals."),
    code("""
out = Path(tempfile.mkdtemp()) / "b23.pl"
text = b.to_problog(out)
print("\\n".join(text.splitlines()[:12]), "\\n...")
problog = Path(sys.executable).with_name("problog")  # the command the problog package installs
problog = str(problog) if problog.exists() else shutil.which("problog")
res = subprocess.run([problog, "--format", "prolog", str(out)], capture_output=True, text=True, check=True).stdout
theirs = {}
for line in res.splitlines():
    atom, _, p = line.removeprefix("problog_result(").removesuffix(").").rpartition(", ")
    theirs[atom] = float(p)
ours = b.marginals()
assert set(theirs) == set(ours) and all(abs(theirs[a] - ours[a]) < 1e-9 for a in ours)
pd.DataFrame({"itl": ours, "problog": theirs})
"""),
    md("## 5. Errors point at your own text\n\n"
       "A rule that contradicts what the teacher said is named as the culprit (the belief stays as it was); "
       "syntax errors and typos name the line in your block, or the closest known name."),
    code("""
b = fresh()
for attempt in (lambda: b.add_rules("evidence(red(o4), true).", name="o4 is red"),
                lambda: b.add_rules("cuboid(X) :- cube(X),", name="typo"),
                lambda: b.query("cubiod(o1)")):
    try:
        attempt()
    except Exception as exc:
        print(f"{type(exc).__name__}: {exc}")
assert b.rules() == ()
"""),
    md("## 6. Why? `explain`"),
    code("""
b.add_rules("cuboid(X) :- cube(X).", name="shapes")
print(b.explain("cube(o4)"))
print()
print(b.explain("cuboid(o1)"))
"""),
]

NB3 = [
    md("""
# Reference resolution under unawareness: π_sem vs π_base (thesis Fig. 4.3, Table 4.3)

The learner starts knowing no content word.  The teacher says "Show me r." in MuJoCo blocks scenes; the
learner points at the referent of r in its MAP model; the teacher says "Correct." or "No. Here it is."
and points.  π_sem updates with the full semantic analysis ξ_sem (the quantifier's consequences for
the rest of the scene), π_base with ξ_base only.

By default this notebook runs a CI-sized configuration.  Set `FULL = True` for the thesis protocol
(5 runs × 60 tasks, 2 tasks per scene, 6–8 objects; about 1–2 minutes with 2 workers).
"""),
    code("""
import os
os.environ.setdefault("MUJOCO_GL", "egl")
import tempfile
from pathlib import Path
import pandas as pd
from IPython.display import Image, display
from itl.experiments.protocols.resolution import ResolutionConfig
from itl.experiments.run.runner import run_experiment
from itl.experiments.report.plots import METRIC_RANGES, band
from itl.experiments.report.statistics import curve_matrix

FULL = False
config = ResolutionConfig() if FULL else ResolutionConfig(runs=2, tasks=12)
out = Path(tempfile.mkdtemp(prefix="itl-resolution-"))
results = run_experiment(config, out, workers=2 if FULL else 1, progress=False)
assert len(results) == config.runs * config.tasks * len(config.agents)
results.head()
"""),
    md("## Fig. 4.3: cumulative reward and running mean F1\n\n"
       "Mean over runs; the band is the 95% bootstrap interval of that mean (the runs resampled), so it stays "
       "within the runs' own values and the metric's range: cR within [−t, t] after t tasks, mF1 within [0, 1]."),
    code("""
display(Image(filename=str(out / "curves.png")))
"""),
    md("## Table 4.3: final cR and mF1 per agent, and the paired t-tests on the curves"),
    code("""
rows = []
for agent in config.agents:
    row = {"agent": f"π_{agent}"}
    for metric in ("cum_reward", "mean_f1"):  # the bootstrap interval of the figure's bands, at the last task
        mean, lower, upper = band(curve_matrix(results, agent, metric)[:, -1:], METRIC_RANGES.get(metric))
        row[metric] = f"{mean[0]:.2f} (95% bootstrap interval {lower[0]:.2f} to {upper[0]:.2f})"
    rows.append(row)
table = pd.DataFrame(rows).set_index("agent")
stats = pd.read_csv(out / "stats.csv")
display(table)
stats
"""),
    code("""
# the curves are consistent with the per-task rows, whatever the configuration
for _, g in results.groupby(["run", "agent"]):
    g = g.sort_values("task")
    assert g["cum_reward"].tolist() == g["reward"].cumsum().tolist()
assert set(stats["metric"]) >= {"cum_reward", "mean_f1"}
if FULL:  # the thesis finding: π_sem above π_base on both curves, p < 0.05
    curves = stats[stats["metric"].isin(["cum_reward", "mean_f1"])]
    assert (curves["mean_difference"] > 0).all() and (curves["p_value"] < 0.05).all(), curves
"""),
    md("""
## Table 4.3 side by side: the thesis's p-values beside ours

`itl.experiments.report.findings` holds the thesis's findings as data; `table_4_3` sets a results frame beside
them: our curve test (`p_value`, pairs = run × task) and final-value test (`p_value_final`, pairs = runs),
whether ours is significant, and whether the thesis's finding (direction and significance) is matched.
On this CI-sized run the p-values mean little; the full tables below are the committed output of
`itl reproduce chapter-4 --out docs/results/chapter4`.
"""),
    code("""
from itl.experiments.report import findings as thesis
from itl.experiments.protocols.resolution import reading_text

pd.options.display.float_format = "{:.3g}".format
SIDE = ["reading", "setting", "metric", "comparison", "finding", "thesis_p", "p_value", "p_value_final",
        "significant", "finding_matched"]


def readable(frame, name):
    \"\"\"The frame as a table that fits the page: numbers on one line (a p-value such as 4.62e‑19 never breaks
    inside: its exponent's hyphen is a non-breaking one), text wrapped between words.\"\"\"
    numbers = list(frame.select_dtypes("number").columns)
    words = [c for c in frame.columns if c not in numbers]
    return (frame.style.format(lambda v: f"{v:.3g}".replace("e-", "e\\u2011"), subset=numbers, na_rep="")
            .hide(axis="index").set_uuid(name)  # a fixed id: the stored output is the same on every run
            .set_properties(subset=numbers, **{"white-space": "nowrap"})
            .set_properties(subset=words, **{"white-space": "normal", "max-width": "16em", "text-align": "left"}))


ours = thesis.table_4_3(results, "thesis")
assert len(ours) == len(thesis.TABLE_4_3) and (ours["status"] == "ok").all()
print("this run's reading:", reading_text(config))
readable(ours[SIDE], "ours")
"""),
    code("""
import itl
committed = Path(itl.__file__).resolve().parents[1] / "docs" / "results" / "chapter4"
if (committed / "table_4_3.csv").is_file():
    t43 = pd.read_csv(committed / "table_4_3.csv")
    t44 = pd.read_csv(committed / "table_4_4.csv")
    display(readable(thesis.rows_run(t43[t43["reading"].isin(["thesis", "previous"])])[SIDE + ["final_mean"]], "t43"))
    display(readable(thesis.rows_run(t44[t44["finding_matched"].notna()])[SIDE + ["ours"]], "t44"))  # thesis findings
    readings = thesis.rows_run(pd.read_csv(committed / "readings.csv"))  # the reading's name says its settings
    display(readable(readings[["reading", "metric", "mean_difference", "p_value", "p_value_runs", "final_difference",
                               "p_value_final", "significant"]], "readings"))
else:
    print(f"no committed tables under {committed} (not a source checkout)")
"""),
    md("""
A conversation from the first run (π_sem); `traces.txt` in the output folder holds all of them.
"""),
    code("""
print("\\n".join((out / "traces.txt").read_text().splitlines()[:14]))
"""),
]

NB4 = [
    md("""
# Dialogue strategies under unawareness (thesis ch. 5: Fig. 5.2, Tables 5.1 and 5.2)

Before pointing at the referent of "Show me r.", the learner may ask: "Before that, show me r_exp."
(r, `a` + r's restrictor, `every` + r's restrictor) or, pointing at an object, "Before that, is this a
p?".  Each candidate action a gets Q(b, a) = θ1·I[b, a] + θ2·E[R(a)]: the exact expected information
gain over its possible answers (each a hypothetical Update of the belief) and its expected reward
(−C̃(q) for a question, 2·P(R̂ is the referent) − 1 for the act).  The learner takes the largest.

By default this notebook runs a CI-sized configuration on synthetic scenes with the thesis's θ.  Set
`FULL = True` for the whole protocol (MuJoCo scenes, SARSA training of the four agents, 5 runs × 60
tasks; tens of minutes with 2 workers).
"""),
    code("""
import os
os.environ.setdefault("MUJOCO_GL", "egl")
import tempfile
from pathlib import Path
import matplotlib.pyplot as plt
import pandas as pd
from IPython.display import Image, display
from itl.analysis.task import task_theory
from itl.belief import Belief
from itl.dialogue import Act, DecisionSettings, Policy, candidate_questions
from itl.dialogue.plots import decision_bars
from itl.experiments.protocols.dialogue import DialogueConfig
from itl.experiments.run.runner import run_experiment
from itl.figure_data import save_figure
from itl.language import parse_refexpr
from itl.language.messages import PointAnswer
from itl.ties import tie
import numpy as np

pd.options.display.max_colwidth = 100  # whole action texts, object ids included
FULL = False
"""),
    md("""
## One decision laid open

Six objects, the learner knows nothing yet; the teacher says "Show me the two red cubes." and the
learner stores Φ(t).
"""),
    code("""
objects = [f"o{i}" for i in range(1, 7)]
b = Belief(objects, np.random.default_rng(0).normal(size=(6, 8)))
r = parse_refexpr("the two red cubes")
b.update(task_theory(r, objects), source="Show me the two red cubes.")
r_hat = tuple(sorted(b.predict_referent(r), key=objects.index))
policy = Policy((0.2, 1.5), DecisionSettings("sem"))
decision = policy.decide(b, [Act(PointAnswer(pointing=r_hat), r), *candidate_questions(r, objects)])
table = pd.DataFrame([{"action": c.text, "I": c.info_gain, "E[R]": c.expected_reward, "Q": c.q,
                       "answers": c.answers} for c in decision.candidates])
ax = decision_bars(decision)  # labels wrapped between words; the figure as tall as they need
ax.set_title(f"H[b] = {decision.entropy:.2f} nats; {decision.updates} hypothetical updates")
fig = ax.figure
fig.tight_layout()
picture = save_figure(fig, Path(tempfile.mkdtemp(prefix="itl-decision-")) / "decision.png", dpi=100)  # with its data
plt.close(fig)
display(Image(filename=str(picture)))
# the tie rule (docs/method.md, Decisions and ties): the chosen action ties with the best Q, and no
# candidate before it does; which float is largest in the last bits depends on the CPU
best_q = table["Q"].max()
first_tied = next(i for i, q in enumerate(table["Q"]) if tie(q, best_q))
assert tie(decision.chosen.q, best_q) and decision.chosen is decision.candidates[first_tied]
table
"""),
    md("## The protocol: four agents"),
    code("""
config = (DialogueConfig() if FULL else
          DialogueConfig(runs=2, tasks=6, scenes="synthetic", theta="thesis", objects=(5, 6)))
out = Path(tempfile.mkdtemp(prefix="itl-dialogue-"))
results = run_experiment(config, out, workers=2 if FULL else 1, progress=False)
assert len(results) == config.runs * config.tasks * len(config.agents)
results.groupby("agent")[["reward", "f1", "questions", "question_cost"]].mean()
"""),
    md("## Fig. 5.2: cumulative reward and running mean F1\n\n"
       "Mean over runs with its 95% bootstrap interval (the runs resampled: the band stays within the runs' values). "
       "Each agent has its own colour, line style and marker; on a CI-sized run the agents' mF1 curves often "
       "coincide, and the staggered markers show each of them."),
    code("""
display(Image(filename=str(out / "curves.png")))
"""),
    md("## Table 5.1: pairwise comparisons, the thesis's p-values beside ours"),
    code("""
stats = pd.read_csv(out / "stats.csv")
turns = pd.read_csv(out / "turns.csv", keep_default_na=False)
per_task = turns.groupby(["run", "agent", "task"])["reward"].sum()
assert np.allclose(per_task.sort_index().to_numpy(),
                   results.set_index(["run", "agent", "task"]).sort_index()["reward"].to_numpy())
numbers = ["thesis_p", "p_value", "mean_difference"]  # on one line each: the exponent's hyphen does not break
(stats[["comparison", "metric", *numbers, "significant", "finding_matched"]].style.hide(axis="index").set_uuid("t51")
 .format(lambda v: f"{v:.3g}".replace("e-", "e\\u2011"), subset=numbers, na_rep=""))
"""),
    md("## Table 5.2: the four agents' conversations on one task"),
    code("""
print((out / "table_5_2.txt").read_text())
"""),
]


NB5 = [
    md("""
# Rearrangement under unawareness with corrections (thesis chapter 6)

The teacher says "Move r1 to the left of r2." (or right of / in front of / behind); the learner, who has
never heard the content words, plans from its MAP model M̂ of Δ: it picks each object it believes r1
denotes and puts it down in the relation to what it believes r2 denotes.  The teacher watches every pick
and place: silence if the move is consistent with the task, else "No. This is a dotted red cube." pointing
at the object.  The move is undone, the learner says "Sorry. Let's try again." and updates with the
correction's analysis ζ: what the teacher said about the object, and (the *coherence* conjunct) that the
picked object was not one to move, or the landmark not the landmark.

**Questions** (`questions="eig"`, the default): before each attempt π_sem and π_base choose between
"Before that, show me r_show." (r_show = r1 or r2 under its own quantifier, `a` or `every`) and acting, by
Q = θ·[I, E[R]] with the thesis's learned θ — I the expected information gain (the act's possible answers
are the candidate pairs of r1's and r2's referents), E[R] the probability that the plan is right, or minus
the question's cost.  π_corr never asks and learns from corrections only.  `questions="never"` (no agent asks)
and `questions="fixed"` (a fixed, non-EIG policy asking r1 and r2 once) are the other readings.

By default the notebook runs a CI-sized configuration (well under a minute): synthetic scenes of 4–5
objects, 2 runs × 4 tasks with the default priors; Table 6.4 is the committed full run.  Set `FULL = True`
for the protocol of Table 6.2 (MuJoCo scenes, three prior settings × 3 agents × 5 runs × 60 tasks; with the
exact EIG policy this takes hours on 2 cores) and to rerun all 24 fruit orderings.
"""),
    code("""
import os
os.environ.setdefault("MUJOCO_GL", "egl")
import tempfile
from pathlib import Path
import pandas as pd
from IPython.display import Image, display
from itl.experiments.report import findings as thesis
from itl.experiments.thesis.chapter6 import run_fruit, run_rearrangement
from itl.experiments.protocols.fruit import FruitConfig
from itl.experiments.protocols.rearrangement import RearrangementConfig

pd.options.display.max_colwidth = 100  # whole instructions
FULL = False
QUESTIONS = "eig"  # "never": no agent asks; "fixed": the fixed non-EIG policy described above
config = (RearrangementConfig(questions=QUESTIONS) if FULL
          else RearrangementConfig(runs=2, tasks=4, objects=(4, 5), scenes="synthetic", questions=QUESTIONS))
settings = ["default", "optimistic", "pessimistic"] if FULL else ["default"]
out = Path(tempfile.mkdtemp(prefix="itl-rearrangement-"))
table = run_rearrangement(config, settings, out, workers=2 if FULL else 1, progress=False)
results = pd.read_csv(out / "results.csv")
assert len(results) == len(settings) * config.runs * config.tasks * len(config.agents)
results[["priors", "run", "agent", "task", "instruction", "attempts", "reward", "f1"]].head(9)
"""),
    md("## Figs 6.2–6.4: learning curves per prior setting (mean and 95% CI over runs)"),
    code("""
display(Image(filename=str(out / f"curves_{settings[0]}.png")))
display(Image(filename=str(out / "differences_sem-corr.png")))
"""),
    md("## Table 6.2: paired t-tests on the curves, with the thesis's p-values beside ours\n\n"
       "Only the prior settings this notebook ran (`table_6_2.csv` in the output folder lists all three)."),
    code("""
cols = ["setting", "metric", "comparison", "questions", "thesis_p", "p_value", "mean_difference", "finding_matched"]
compact = thesis.rows_run(table)
assert len(compact) == len(settings) * 3 * 2  # settings × comparisons × (cR, mF1)
compact[cols]
"""),
    code("""
# the per-task rows add up to the curves, and every episode ends correct or after at most 5 corrections
for _, g in results.groupby(["priors", "run", "agent"]):
    g = g.sort_values("task")
    assert abs(g["cum_reward"].iloc[-1] - g["reward"].sum()) < 1e-9
assert results["attempts"].max() <= config.max_attempts
assert ((results["correct"] == 1) | (results["attempts"] == config.max_attempts)).all()
"""),
    md("## Table 6.3: one task as each agent played it\n\n"
       "Before each attempt the trace lists every candidate's Q (I, E[R]), the chosen one starred; here one per line."),
    code("""
import textwrap


def readable_trace(text):
    \"\"\"A trace with each "[Q: a | b | …]" line as one candidate per line, other long lines wrapped between words.\"\"\"
    lines = []
    for line in text.splitlines():
        if line.strip().startswith("[Q: "):
            lines.append("  Q (I, E[R]) of each candidate, * the chosen one:")
            lines += ["    " + item for item in line.strip().removeprefix("[Q: ").removesuffix("]").split(" | ")]
        else:
            lines += textwrap.wrap(line, 100, subsequent_indent="    ", break_long_words=False) or [""]
    return "\\n".join(lines)


trace = readable_trace((out / "table_6_3.txt").read_text())
assert max(map(len, trace.splitlines())) <= 100
print(trace)
"""),
    md("""
## Table 6.4: "Put the two granny smiths inside the basket."

Four fixed apple environments, exactly two granny smiths each; the learner's base weight of
`granny_smith` per apple is a simulated detector score in [0.4, 0.7] (in two environments a bramley
outscores a granny smith).  A run is one order of the four environments, 24 orders in all.  By default
this shows the committed result of `itl reproduce chapter-6` (`docs/results/chapter6/fruit` in a source
checkout); with `FULL`, another `QUESTIONS`, or no committed table, it runs the experiment here (one order
unless `FULL`).
"""),
    code("""
import itl

committed = Path(itl.__file__).resolve().parents[1] / "docs" / "results" / "chapter6" / "fruit" / "table_6_4.csv"
fruit_table = pd.read_csv(committed) if committed.is_file() else None
if FULL or fruit_table is None or set(fruit_table["questions"]) != {QUESTIONS}:
    fruit = FruitConfig(questions=QUESTIONS) if FULL else FruitConfig(runs=1, questions=QUESTIONS)
    fruit_table = run_fruit(fruit, out / "fruit", workers=2 if FULL else 1, progress=False)
else:  # the committed table: the protocol's defaults, every ordering
    fruit = FruitConfig(questions=QUESTIONS)
    assert (fruit_table["runs"] == fruit.runs).all()
assert set(fruit_table["agent"]) == set(fruit.agents)


def compact(table):
    \"\"\"One row per metric and agent, one column per reading: mean ± 95% CI half-width, mF1 on 0–1 as in the rest of
    the notebook (the table stores it in percent, the thesis's unit), the thesis's value first.\"\"\"
    t = table.copy()
    t["reading"] = t["reading"] if "reading" in t else "this run"
    f1 = t["metric"] == "mF1"
    if t.loc[f1, "mean"].abs().max() > 1:
        t.loc[f1, ["mean", "ci95", "thesis_mean", "thesis_ci95"]] /= 100
    cell = lambda m, c: "" if pd.isna(m) else f"{m:.2f}" if pd.isna(c) else f"{m:.2f} ± {c:.2f}"  # noqa: E731
    t["ours"] = [cell(m, c) for m, c in zip(t["mean"], t["ci95"], strict=True)]
    wide = t.pivot_table(index=["metric", "agent"], columns="reading", values="ours", aggfunc="first")
    first = t.groupby(["metric", "agent"]).first()
    wide.insert(0, "thesis", [cell(m, c) for m, c in zip(first["thesis_mean"], first["thesis_ci95"], strict=True)])
    return wide


wide = compact(fruit_table)
assert len(wide) == fruit_table["metric"].nunique() * len(fruit.agents)
for (metric, finding), g in fruit_table.dropna(subset=["finding"]).groupby(["metric", "finding"]):
    matched = sorted(set(g.loc[g["finding_matched"].astype(str) == "True", "reading"]))
    print(f"{metric}: {finding} — matched by {', '.join(matched) or 'none'}")
wide
"""),
]


NB6 = [
    md("""
# The scoreboard: how much of the thesis is reproduced

`itl reproduce scoreboard` scores every quantitative finding of the thesis's chapters 4–6 from the result CSVs
in `docs/results` (docs/results/README.md, "Scoreboard"): the thesis's value, ours under the chapter's main
reading with the curve test and the run-level test, and whether the finding is matched (a significant gap the
wrong way never is; `calibrated` marks a value the protocol was tuned to reach).  This notebook recomputes it
from the committed CSVs, checks it against the committed `scoreboard.csv`, and draws the matched fraction per table.
"""),
    code("""
%matplotlib inline
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd
from IPython.display import display

import itl
from itl.experiments.report.equivalence import compare_text_files
from itl.experiments.thesis.scoreboard import scoreboard, summary

results = Path(itl.__file__).resolve().parents[1] / "docs" / "results"
board = scoreboard(results)  # computed here from the result CSVs
# the committed file is what the CSVs give (under the reproducibility contract: floats within its tolerance)
verdict = compare_text_files("scoreboard.csv", (results / "scoreboard.csv").read_text(encoding="utf-8"),
                             board.to_csv(index=False, lineterminator="\\n"))
assert verdict.ok, verdict.line()
table = summary(board)
assert (table["matched"] <= table["scored"]).all()
assert table["matched"].sum() == (board["matched"] == "yes").sum()  # exact: counts
print(f"matched {table['matched'].sum()} of {table['scored'].sum()} findings scored; "
      f"{(board['matched'] == 'calibrated').sum()} calibrated (not counted)")
display(table)
"""),
    md("The matched fraction per table (the bar's label: matched / scored):"),
    code("""
fraction = table["matched"] / table["scored"]
fig, ax = plt.subplots(figsize=(8, 4))
ax.barh(table["table"], fraction, color="tab:green")
ax.barh(table["table"], 1 - fraction, left=fraction, color="lightgray")
for y, (m, n) in enumerate(zip(table["matched"], table["scored"], strict=True)):
    ax.text(1.01, y, f"{m}/{n}", va="center")
ax.set_xlim(0, 1.15)
ax.invert_yaxis()
ax.set_xlabel("findings matched (of those scored)")
ax.set_title("The thesis's findings of chapters 4-6, reproduced")
plt.tight_layout()
plt.show()
"""),
    md("The findings not matched under the main reading, with the cause class and its evidence:"),
    code("""
missed = board[board["matched"] == "no"]
assert len(missed) == (table["scored"] - table["matched"]).sum()  # exact: counts
assert (missed["cause"] != "").all()  # every miss has a cause class
with pd.option_context("display.max_colwidth", 80, "display.max_rows", 100):
    display(missed[["id", "finding", "thesis_value", "ours", "cause"]])
"""),
]


def main(argv: Sequence[str] = ()) -> None:
    parser = argparse.ArgumentParser(description="write the notebooks; --execute also runs them and stores their outputs")
    parser.add_argument("--execute", nargs="*", metavar="NOTEBOOK", default=None,
                        help="execute (all, or the notebooks named) headless and store the outputs")
    args = parser.parse_args(list(argv))
    outputs = stored_outputs()
    for name, cells in (("01_exploring_inferences.ipynb", NB1), ("02_writing_rules.ipynb", NB2),
                        ("03_reference_resolution.ipynb", NB3), ("04_dialogue_strategies.ipynb", NB4),
                        ("05_rearrangement.ipynb", NB5), ("06_scoreboard.ipynb", NB6)):
        nb = nbf.v4.new_notebook()
        nb.cells = cells
        for i, cell in enumerate(cells):
            cell.id = f"cell-{i:02d}"  # stable ids: regenerating an unchanged notebook changes nothing
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
        nb = copy.deepcopy(nb)  # executing fills the cells' outputs: not those of the lists above
        if args.execute is not None and (not args.execute or name in args.execute):
            print(f"executing {name}", flush=True)
            with tempfile.TemporaryDirectory(prefix="itl-notebook-") as work:
                outputs.execute(nb, Path(work), HERE.parent)
        else:
            outputs.keep_outputs(nb, HERE / name)
        nbf.write(nb, HERE / name)


if __name__ == "__main__":
    main(sys.argv[1:])
