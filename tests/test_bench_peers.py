"""``itl bench infer --peers``: aspmc's input (evidence as constraints + a normaliser query, ground counting),
its output parser, the absent-peer path, the agreement check, and real aspmc runs in process.

No timing is asserted.  The aspmc runs lower its tree-decomposition time budget (a search time, not a
precision: the answers are exact either way) to keep the file fast.
"""

from __future__ import annotations

import importlib.util
import re

import pytest

from itl.benchmarking import peer_bench, peer_workloads, peers
from itl.reasoning import Theory
from itl.reasoning.oracle import Oracle
from itl.reasoning.render import counting_prelude, formula_to_problog

HAS_ASPMC = importlib.util.find_spec("aspmc") is not None
needs_aspmc = pytest.mark.skipif(not HAS_ASPMC, reason="aspmc is not installed (pip install 'itl[peers]')")

EVIDENCE_BOTH = """\
0.3::a.
0.6::b.
0.45::c :- a.
0.2::c :- \\+ a, b.
d :- b, c.
evidence(c).
evidence(d, false).
query(a).
query(b).
query(c).
query(d).
"""

EVIDENCE_TRUE_AD = """\
% an annotated disjunction, evidence written with its value
0.2::x(1); 0.5::x(2); 0.3::x(3).
1e-05::rare.
0.7::y :- x(2).
0.4::y :- x(3).
z :- y, \\+ rare.
evidence(y, true).
query(x(1)).
query(x(2)).
query(x(3)).
query(rare).
query(z).
"""


def _counting_program() -> str:
    from itl.logic.formula import Atom, Const, Count

    atoms = [Atom("p", (Const(f"o{i}"),)) for i in range(1, 5)]
    weights = "".join(f"0.{3 + i}::p(o{i}).\n" for i in range(1, 5))
    return (weights + counting_prelude() + formula_to_problog(Count(tuple(atoms), "==", 2), "two")
            + formula_to_problog(Count(tuple(atoms[:3]), "<=", 1), "at_most_one", evidence=False)
            + "evidence(at_most_one, false).\n" + "".join(f"query(p(o{i})).\n" for i in range(1, 5)))


def _reference(text: str) -> dict[str, float]:
    th = Theory.from_problog(text)
    marg = th.marginals()
    return {q: marg[q] for q in th.queries}


def _oracle(text: str) -> dict[str, float]:
    o = Oracle(text)
    queries = [name for name, _ in o.program.queries]
    return {q: float(p) for q, p in o.marginals().items() if q in queries}


# ---- the rewrite -----------------------------------------------------------------------------------------

def test_rewrite_turns_evidence_into_constraints_and_adds_the_normaliser():
    prepared, norm = peers.aspmc_program(EVIDENCE_BOTH)
    lines = prepared.splitlines()
    assert norm == peers.NORMALISER
    assert ":- \\+ c." in lines and ":- d." in lines  # evidence(c) / evidence(d, false)
    assert "evidence(" not in prepared
    assert lines[-2:] == [f"{norm}.", f"query({norm})."]
    assert peers.ground_queries(prepared) == ["a", "b", "c", "d", norm]


def test_rewrite_weights_comments_and_a_taken_name():
    text = EVIDENCE_TRUE_AD + f"{peers.NORMALISER}.\n"  # the program uses the normaliser's name itself
    prepared, norm = peers.aspmc_program(text)
    assert norm != peers.NORMALISER and f"query({norm})." in prepared
    assert "%" not in prepared and "1e-05" not in prepared
    weights = re.findall(r"([0-9.]+)::", prepared)
    assert weights and all(re.fullmatch(r"1(\.0*)?|0\.[0-9]+", w) for w in weights)  # what aspmc's reader takes
    assert float(peers._decimal("1e-05")) == 1e-05 and peers._decimal("1") == "1.0"  # exact: the exact decimal expansion reads back to the same double
    assert ":- \\+ y." in prepared


def test_ground_counting_clauses_mean_what_kb_counting_means():
    """Put back into the program in place of kb/counting.pl, the ground instances give ProbLog's marginals."""
    text = _counting_program()
    prepared, _ = peers.aspmc_program(text)
    counting = [ln for ln in prepared.splitlines() if ln.startswith(("count_ge", "count_le", "count_eq"))]
    assert counting and not any("is" in ln.split() or "=<" in ln for ln in counting)
    ground = text.replace(counting_prelude(), "\n".join(counting) + "\n")
    assert peers._PRELUDE_MARK not in ground
    want, got = _reference(text), _reference(ground)
    assert got.keys() == want.keys() and max(abs(got[k] - want[k]) for k in want) < 1e-12


def test_unsupported_builtins_are_refused():
    with pytest.raises(peers.PeerInputError):
        peers.aspmc_program("0.5::a.\nb(X) :- a, X is 1 + 1.\nquery(a).\n")
    with pytest.raises(peers.PeerInputError):
        peers.aspmc_program(":- use_module(library(lists)).\n0.5::a.\nquery(a).\n")


def test_clauses_split_outside_quotes_and_brackets():
    text = "0.5::a. % a comment. with a full stop\nb('x. y') :- a.\n/* block. */ c :-\n    b('x. y').\n"
    assert peers.clauses(text) == ["0.5::a", "b('x. y') :- a", "c :- b('x. y')"]


# ---- the parser and the normalisation ---------------------------------------------------------------------

ASPMC_STDERR = """\
[INFO] aspmc:    Stats Original
[INFO] aspmc: ------------------------------------------------------------
[WARNING] aspmc: Query for atom itl_peer_true was proven true during grounding.
[INFO] aspmc: Counting time:         1.0042202472686768
[INFO] aspmc:    Results
[RESULT] aspmc: itl_peer_true:        0.01377244115079495
[RESULT] aspmc: blue(o4):             0.01377244115079495
[RESULT] aspmc: red(o4):              0.0
[RESULT] aspmc: blue(o1):             0.005593009304746894
[RESULT] aspmc: edge(a,"b c"):        0.002735464896090415
"""


def test_parse_aspmc_output_full_precision():
    raw = peers.parse_aspmc(ASPMC_STDERR)
    assert raw == {"itl_peer_true": 0.01377244115079495, "blue(o4)": 0.01377244115079495, "red(o4)": 0.0,  # exact: numbers parsed from fixed text
                   "blue(o1)": 0.005593009304746894, "edge(a,'b c')": 0.002735464896090415}
    cond = peers.conditional(raw, "itl_peer_true", ["blue(o1)", "blue(o4)", "red(o4)", "never(o9)"])
    assert cond["blue(o1)"] == 0.005593009304746894 / 0.01377244115079495  # 0.40610152..., as itl infer prints
    assert f"{cond['blue(o1)']:.8g}" == "0.40610152"
    assert cond["blue(o4)"] == 1.0 and cond["red(o4)"] == 0.0  # exact: parsed values: P(e) / P(e) and 0 / P(e)
    assert cond["never(o9)"] == 0.0  # exact: the literal 0 of a query aspmc's grounder dropped: false in every answer set
    assert "itl_peer_true" not in cond


def test_conditional_refuses_missing_or_impossible_evidence():
    with pytest.raises(peers.PeerError):
        peers.conditional({"a": 0.5}, "itl_peer_true")
    with pytest.raises(peers.PeerError):
        peers.conditional({"a": 0.0, "itl_peer_true": 0.0}, "itl_peer_true")


def test_compare_to_printed_precision_and_floats():
    ref = {"a": 0.40610152461, "b": 0.0}
    assert peer_bench.compare(ref, [({"a": 0.40610152, "b": 0.0}, True)])[0] == "yes"
    assert peer_bench.compare(ref, [({"a": 0.40610152, "b": 0.0}, False)])[0] == "yes"  # 4.6e-9 < 1e-8
    agree, diff, detail = peer_bench.compare(ref, [({"a": 0.4061016, "b": 0.0}, True)])
    assert agree == "NO" and diff == pytest.approx(7.539e-8, rel=1e-6) and detail.startswith("a:")
    assert peer_bench.compare(ref, [({"a": 0.40610152}, False)])[0] == "NO"  # a query missing
    assert peer_bench.compare(ref, [])[0] == "-"


# ---- absent ---------------------------------------------------------------------------------------------

def test_absent_peer_is_reported_not_raised(monkeypatch, tmp_path):
    monkeypatch.setattr(peers.AspmcEngine, "module", "itl_no_such_module")
    monkeypatch.setattr(peers.AspmcEngine, "script", "itl-no-such-script")
    eng = peers.engine("aspmc")
    assert "not importable" in eng.absent(True) and eng.absent(False)
    path = tmp_path / "p.pl"
    path.write_text(EVIDENCE_BOTH)
    row = peer_bench.bench_file("p", path, ["aspmc"], cap=60, repeats=1)
    a = row.peers["aspmc"]
    assert a.whole.status == a.in_process.status == "absent" and a.agree == "-" and a.ratio is None
    assert row.itl.whole.status == row.itl.in_process.status == "ok" and row.queries == 4
    last = peer_bench.format_peer_table([row], ["aspmc"], 60).splitlines()[-1]
    assert last.split()[-6:] == ["absent"] * 4 + ["absnt", "absent"]
    assert peer_bench.format_peer_summary(peer_bench.peer_summary([row], ["aspmc"])) == "aspmc: absent"


def test_peers_option_is_checked(capsys):
    from itl.cli import main

    assert main(["bench", "infer", "--peers", "problog,nosuch"]) == 1
    assert "--peers" in capsys.readouterr().err


# ---- real aspmc runs ---------------------------------------------------------------------------------------

@pytest.fixture
def quick_aspmc(monkeypatch):
    import aspmc.config

    monkeypatch.setitem(aspmc.config.config, "decot", "0.1")  # tree-decomposition search time, not precision
    return peers.engine("aspmc")


@needs_aspmc
@pytest.mark.parametrize("name", ["evidence_both", "evidence_true_ad", "counting"])
def test_aspmc_in_process_gives_the_conditional_marginals(quick_aspmc, name):
    text = {"evidence_both": EVIDENCE_BOTH, "evidence_true_ad": EVIDENCE_TRUE_AD, "counting": _counting_program()}[name]
    got = quick_aspmc.solve(quick_aspmc.prepare(text))
    want, oracle = _reference(text), _oracle(text)
    assert got.keys() == want.keys() == oracle.keys()
    assert max(abs(got[k] - want[k]) for k in want) < 1e-12
    assert max(abs(got[k] - oracle[k]) for k in want) < 1e-12


@needs_aspmc
def test_aspmc_on_a_classic_program(quick_aspmc):
    text = peer_workloads.CLASSIC["alarm"]
    got, want = quick_aspmc.solve(quick_aspmc.prepare(text)), _oracle(text)
    assert got.keys() == want.keys() and max(abs(got[k] - want[k]) for k in want) < 1e-12


# ---- the bench's 12- and 16-block scenes ---------------------------------------------------------------

def test_blocks_scenes_take_an_explicit_size_up_to_the_largest():
    from itl_sims.blocks import LARGEST_SCENE, MAX_OBJECTS, MIN_OBJECTS, sample_blocks_scene
    from itl_sims.errors import SceneError
    from itl_sims.scene import rng_for

    for seed in range(30):  # the random size is drawn as before, from 4-10
        want = int(rng_for(seed, 1).integers(MIN_OBJECTS, MAX_OBJECTS + 1))
        assert len(sample_blocks_scene(seed).objects) == want
    assert LARGEST_SCENE == 32
    for n in (12, 16, 32):
        assert len(sample_blocks_scene(3, n).objects) == n
    with pytest.raises(SceneError, match=r"\[4, 32\], got 33"):
        sample_blocks_scene(0, 33)
