"""``itl infer --mpe`` is ProbLog's MPE: over the relevant ground program (what the queries and
evidence depend on), showing the queries' truth values.  The numbers are checked against a
brute-force enumeration of the relevant program (:meth:`Oracle.relevant_mpe`), and what is printed
against ProbLog's own ``mpe`` task where that task answers and agrees with the enumeration
(ProbLog 2.3.0's ``mpe`` crashes on some programs and is wrong on a few)."""

from __future__ import annotations

import random
from collections.abc import Callable, Iterator
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from problog.formula import LogicDAG
from problog.program import PrologString
from problog.tasks.mpe import mpe_maxsat

from itl.cli import main
from itl.cli.infer_cmd import mpe_report
from itl.errors import ItlError
from itl.reasoning.oracle import Oracle
from tests.problog_programs import program

PRELUDE = ":- unknown(fail).\n"
RTOL = 1e-9


def problog_mpe_answer(text: str) -> tuple[float, list] | None:
    """``problog mpe``'s own answer (probability, literals), as its pipeline computes it; None when it fails."""
    try:
        dag = LogicDAG.createFrom(PrologString(text), avoid_name_clash=True, label_all=True, labels=[("output", 1)])
        prob, facts = mpe_maxsat(dag)
    except Exception:  # noqa: BLE001 - ProbLog 2.3.0's mpe raises assorted errors on valid programs
        return None
    return None if facts is None else (prob, facts)


def problog_mpe(text: str) -> tuple[dict[str, bool], float] | None:
    """What ``problog mpe`` prints (atom -> truth, probability); None when it fails."""
    answer = problog_mpe_answer(text)
    if answer is None:
        return None
    prob, facts = answer
    return {str(-f) if f.is_negated() else str(f): not f.is_negated() for f in facts}, prob


def check_against_oracle(text: str) -> tuple[dict[str, bool], float, list[dict[str, bool]]] | None:
    """itl's MPE is a maximal world of the relevant program with the oracle's joint probability."""
    try:
        oracle = Oracle(text, relevant_only=True)
        best, worlds = oracle.relevant_mpe()
    except (ItlError, ValueError):
        with pytest.raises(ItlError):
            mpe_report(text)
        return None
    shown, joint, conditional = mpe_report(text)
    assert joint == pytest.approx(float(best), rel=RTOL, abs=1e-15), text
    queries = [name for name, key in oracle.program.queries if key not in (0, None)]  # certain ones: not shown
    if oracle.program.queries:
        assert set(shown) == set(queries), text
    assert any(all(w.get(k) == v for k, v in shown.items()) for w in worlds), f"{shown} not maximal\n{text}"
    assert all(k in worlds[0] for k in shown), text
    return shown, joint, worlds


# the brief's cases and shapes `problog mpe` answers correctly (queries, evidence, ADs, rules)
PROGRAMS = [
    "0.3::f. 0.6::g. query(g).",  # f is irrelevant: 0.6, not 0.42
    "0.6::a. 0.9::d :- a. 0.7::b.",  # nothing is relevant: probability 1
    "0.6::a. 0.9::d :- a. 0.7::b. c :- a, b. e :- \\+a. query(c). query(e). 0.4::x.",
    "0.6::a. 0.3::b. c :- a; b. evidence(c). 0.5::h(1);0.3::h(2). k :- h(X). query(k).",
    "0.6::a. 0.9::d :- a. 0.7::b. 0.3::h(1);0.5::h(2). e :- d, h(X). evidence(e). query(a). query(h(1)). query(d).",
    "0.3::e. 0.4::k. c :- e; k. evidence(c). 0.6::g. query(g).",
    "0.3::e. 0.4::k. c :- e, k. evidence(c). 0.6::g. query(g). query(c).",
    "0.2::p(k1). 0.7::p(k2). q(X) :- p(X). query(q(X)). evidence(p(k1), false).",
    "a. 0.4::b. c :- a, b. query(a). query(b). query(c).",  # a is certain: not printed
]


@pytest.mark.parametrize("text", PROGRAMS)
def test_mpe_matches_problog_mpe_and_brute_force(text: str) -> None:
    shown, joint, worlds = check_against_oracle(text)
    assert all(w.get(k) == worlds[0].get(k) for w in worlds for k in shown), "precondition: a unique answer"
    ref = problog_mpe(text)
    assert ref is not None, "precondition: problog mpe answers"
    ref_shown, ref_prob = ref
    assert shown == dict(sorted(ref_shown.items())) and joint == pytest.approx(ref_prob, rel=RTOL)


def test_cli_mpe_prints_queries_not_internal_choices(tmp_path, capsys) -> None:
    prog = tmp_path / "p.pl"
    prog.write_text("0.7::p(o1). 0.5::p(o2). 0.6::r(X) :- p(X). s :- r(o1). query(s). 0.3::f.\n")
    assert main(["infer", str(prog), "--mpe"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "s:\ttrue" and len(lines) == 3 and "choice(" not in "".join(lines)
    best, _ = Oracle(prog.read_text(), relevant_only=True).relevant_mpe()
    assert float(lines[1].split("\t")[1]) == pytest.approx(float(best), rel=RTOL)  # 0.7 * 0.6: p(o2) and f irrelevant


@settings(max_examples=150, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(program())
def test_random_programs_mpe_is_the_relevant_programs(text: str) -> None:
    check_against_oracle(PRELUDE + text)


def _seeded_program(rng: random.Random) -> str:
    """A small random program: facts, ADs, (probabilistic) rules with negation, queries, evidence."""
    atoms = ["a", "b", "c", "d", "e", "p(k1)", "p(k2)"]
    probs = [0.1, 0.2, 0.3, 0.45, 0.6, 0.7, 0.85]
    lines = []
    for _ in range(rng.randint(2, 6)):
        kind = rng.choice(["fact", "fact", "ad", "rule", "prule"])
        if kind == "fact":
            lines.append(f"{rng.choice(probs)}::{rng.choice(atoms)}.")
        elif kind == "ad":
            a, b = rng.sample(atoms, 2)
            lines.append(f"{rng.choice(probs[:4])}::{a}; {rng.choice(probs[:4])}::{b}.")
        else:
            body = ", ".join(("\\+" if rng.random() < 0.2 else "") + rng.choice(atoms) for _ in range(rng.randint(1, 2)))
            prefix = f"{rng.choice(probs)}::" if kind == "prule" else ""
            lines.append(f"{prefix}{rng.choice(atoms)} :- {body}.")
    lines += [f"query({q})." for q in rng.sample(atoms, rng.randint(1, 3))]
    if rng.random() < 0.6:
        lines.append(f"evidence({rng.choice(atoms)}, {rng.choice(['true', 'false'])}).")
    return "\n".join(lines) + "\n"


def decided_cases(seed: int, count: int, reference: Callable[[str], tuple[Any, float] | None]
                  ) -> Iterator[tuple[str, dict, tuple[Any, float]]]:
    """Of ``count`` seeded random programs, those where ``reference`` answers (its answer, its probability),
    brute force's MPE is unique on the atoms shown and the reference's probability is the right one:
    (program, the oracle's shown atoms, the reference's answer).  Elsewhere several answers are right, or
    ProbLog's mpe is wrong, and there is nothing to compare."""
    rng = random.Random(seed)
    for _ in range(count):
        text = PRELUDE + _seeded_program(rng)
        got = check_against_oracle(text)
        ref = reference(text)
        if got is None or ref is None:
            continue
        shown, joint, worlds = got
        unique = all(w.get(k) == worlds[0].get(k) for w in worlds for k in shown)
        if unique and ref[1] == pytest.approx(joint, rel=RTOL):
            yield text, shown, ref


def test_seeded_random_programs_print_what_problog_mpe_prints() -> None:
    """On random programs where ``problog mpe`` answers, agrees with brute force and the answer is
    unique, itl prints the same atoms with the same values and probability."""
    compared = 0
    for text, shown, ref in decided_cases(7, 150, problog_mpe):
        assert shown == dict(sorted(ref[0].items())), text
        compared += 1
    assert compared >= 40
