"""The files ``itl bench infer --peers`` gives every engine: chapter-4 beliefs and classic ProbLog programs.

:func:`chapter4_belief` plays the π_sem agent of the reference-resolution protocol
(:mod:`itl.experiments.protocols.resolution`) through a seeded stream of MuJoCo blocks scenes of n objects
until its vocabulary holds all 13 symbols, then through a few tasks of the next scene that has both a
`the <number>` and an `every` instruction, and exports ``agent.belief.to_problog()``: Δ holds the analyses of
those instructions (counting constraints included) and the teacher's pointing.  The protocol's user-facing
``--objects`` stops at the 10 blocks its random scene sizes are drawn from; the benchmark builds its stream
with :func:`~itl.experiments.protocols.resolution.make_stream` directly, which takes an explicit size up to
the blocks domain's largest (``itl_sims.blocks.LARGEST_SCENE``).

:data:`CLASSIC` are small programs of the kinds ProbLog's examples show (a burglary alarm, coins with an
annotated disjunction, smokers with a positive cycle, reachability in a probabilistic graph, a weather
chain), written for this benchmark, each with evidence (true and false) and ground queries.
"""

from __future__ import annotations

from pathlib import Path

BELIEF_SIZES = (4, 8, 12, 16)
SYMBOLS = 13  # colours, shapes and textures of the blocks domain

CLASSIC: dict[str, str] = {
    "alarm": """\
% A burglary alarm: two causes, noisy calls from two neighbours.
0.15::burglary.
0.05::earthquake.
person(ann).
person(bob).
0.95::alarm :- burglary, earthquake.
0.85::alarm :- burglary, \\+ earthquake.
0.25::alarm :- \\+ burglary, earthquake.
0.7::calls(X) :- alarm, person(X).
0.05::calls(X) :- \\+ alarm, person(X).
evidence(calls(ann)).
evidence(calls(bob), false).
query(burglary).
query(earthquake).
query(alarm).
""",
    "coins": """\
% Three biased coins, one of them picked by an annotated disjunction.
coin(c1).
coin(c2).
coin(c3).
0.4::heads(c1).
0.7::heads(c2).
0.55::heads(c3).
0.25::pick(c1); 0.35::pick(c2); 0.4::pick(c3).
some_heads :- coin(C), heads(C).
picked_heads :- pick(C), heads(C).
all_heads :- heads(c1), heads(c2), heads(c3).
evidence(all_heads, false).
evidence(picked_heads, true).
query(some_heads).
query(heads(c1)).
query(heads(c2)).
query(heads(c3)).
query(pick(c1)).
query(pick(c2)).
query(pick(c3)).
""",
    "smokers": """\
% Smoking spreads along friendships (a positive cycle through smokes/1).
person(ann).
person(bob).
person(cid).
person(dee).
friend(ann, bob).
friend(bob, ann).
friend(bob, cid).
friend(bob, dee).
friend(cid, dee).
friend(dee, bob).
0.3::stress(X) :- person(X).
0.2::influences(X, Y) :- friend(X, Y).
smokes(X) :- stress(X).
smokes(X) :- friend(X, Y), influences(Y, X), smokes(Y).
0.4::asthma(X) :- smokes(X).
evidence(smokes(bob)).
evidence(asthma(cid), false).
query(smokes(ann)).
query(smokes(cid)).
query(smokes(dee)).
query(asthma(ann)).
query(stress(bob)).
""",
    "graph": """\
% Reachability in a directed graph whose edges are present independently (with cycles).
0.6::edge(a, b).
0.5::edge(b, c).
0.3::edge(a, c).
0.45::edge(c, d).
0.25::edge(b, d).
0.8::edge(d, e).
0.35::edge(c, a).
0.1::edge(e, b).
path(X, Y) :- edge(X, Y).
path(X, Y) :- edge(X, Z), path(Z, Y).
evidence(path(a, e)).
evidence(edge(a, c), false).
query(path(a, d)).
query(path(c, e)).
query(path(e, a)).
query(edge(b, d)).
query(edge(c, a)).
""",
    "weather": """\
% A three-step weather chain (annotated disjunctions per step) observed through an umbrella.
step(1, 0).
step(2, 1).
step(3, 2).
0.6::sun(0); 0.4::rain(0).
0.7::sun(T); 0.3::rain(T) :- step(T, S), sun(S).
0.4::sun(T); 0.6::rain(T) :- step(T, S), rain(S).
0.85::umbrella(T) :- rain(T).
0.1::umbrella(T) :- sun(T).
evidence(umbrella(1)).
evidence(umbrella(2)).
evidence(umbrella(3), false).
query(rain(0)).
query(rain(1)).
query(rain(2)).
query(rain(3)).
""",
}


def chapter4_belief(n_objects: int, seed: int = 0, run: int = 0, scenes: int = 12, tasks_per_scene: int = 6):
    """The π_sem agent's belief after a seeded chapter-4 stream of ``n_objects``-block scenes (see the module
    docstring) and a description of the scene it ends in: (belief, {"scene", "tasks": [instruction, ...]})."""
    from itl_sims.concepts import COLOURS, SHAPES, TEXTURES

    from itl.experiments.protocols.resolution import ResolutionConfig, make_stream
    from itl.grounding.fallback import SupportFallback, derive_seed
    from itl.interaction.agent import Agent
    from itl.interaction.env import make_env
    from itl.interaction.rollout import Episode
    from itl.interaction.teacher import SimulatedTeacher

    cfg = ResolutionConfig(objects=(n_objects, n_objects), seed=seed, scenes="sim", tasks=scenes * tasks_per_scene,
                           tasks_per_scene=tasks_per_scene)
    stream = make_stream(cfg, run)
    agent = Agent.make("sem", tau=cfg.tau, priors=cfg.priors, task_theory=cfg.task_theory, a_referent=cfg.a_referent,
                       fallback=SupportFallback(cfg.support_fallback, derive_seed(cfg.seed, run)),
                       new_symbol_label=cfg.new_symbol_label)
    env = make_env(stream, SimulatedTeacher())

    def play(positions: list[int]) -> None:
        for i in positions:
            Episode(agent, env, []).play(options={"task": i})

    by_scene: dict[int, list[int]] = {}
    for i, t in enumerate(stream.tasks):
        by_scene.setdefault(t.scene_id, []).append(i)
    symbols = len(COLOURS + SHAPES + TEXTURES)
    for scene_id, positions in sorted(by_scene.items()):
        kind = {i: stream.tasks[i].ref.quantifier for i in positions}
        the = [i for i in positions if kind[i].kind == "the"]
        the = [i for i in the if kind[i].n >= 2] or the  # counting beyond "the one" where the scene has it
        every = [i for i in positions if kind[i].kind == "every"]
        some = [i for i in positions if kind[i].kind == "a"]
        if agent.belief is not None and len(agent.belief.vocabulary) == symbols and the and every:
            chosen = sorted({the[0], every[0], *some[:1]})
            play(chosen)
            return agent.belief, {"scene": scene_id, "tasks": [stream.tasks[i].text for i in chosen]}
        play(positions)
    raise RuntimeError(f"no scene of the {scenes} of seed {seed} ({n_objects} objects) followed a complete "
                       "vocabulary with both a 'the <number>' and an 'every' task")


def belief_file_text(n_objects: int, seed: int = 0) -> str:
    belief, info = chapter4_belief(n_objects, seed)
    head = (f"% chapter-4 belief: resolution protocol, agent pi_sem, MuJoCo blocks scenes of {n_objects} objects, "
            f"seed {seed}; scene {info['scene']}: " + " / ".join(info["tasks"]) + "\n")
    return head + belief.to_problog()


def write_files(directory: str | Path, sizes: tuple[int, ...] = BELIEF_SIZES, seed: int = 0,
                classic: bool = True) -> list[tuple[str, Path]]:
    """Write the chapter-4 belief of each size and (``classic``) every classic program into ``directory``:
    [(label, path)] in that order."""
    out = []
    for n in sizes:
        p = Path(directory) / f"ch4_belief_{n}x{SYMBOLS}.pl"
        p.write_text(belief_file_text(n, seed), encoding="utf-8")
        out.append((f"ch4 {n}x{SYMBOLS}", p))
    if classic:
        for name, text in CLASSIC.items():
            p = Path(directory) / f"{name}.pl"
            p.write_text(text, encoding="utf-8")
            out.append((name, p))
    return out


if __name__ == "__main__":
    import sys

    for label, path in write_files(sys.argv[1] if len(sys.argv) > 1 else "."):
        print(f"{label}: {path}")
