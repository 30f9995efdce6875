"""Every protocol's results, turns and traces, and three scripted chats, as the fixtures in tests/data/golden
(written before the conversation layer was renovated; see tests/golden.py), judged under the reproducibility
contract (docs/method.md, "Reproducibility"): text, decisions and integers identical, floats within the tie
rule's tolerance.

Each case runs twice: on this machine's arithmetic, and on an emulated other CPU (tests/other_cpu.py: the
results of the operations whose rounding depends on the hardware, libm's exp and log, BLAS's matmul and
torch's kernels, perturbed by up to 1e-14 relative, deterministically).  The fixtures were written on another
machine, so the first run is a cross-CPU check too; the second one holds on any machine.  Under the
emulation the float bytes of several files change (theta.csv, turns.csv, memory.json): a byte comparison
fails there, while every decision and text line must stay the same.
"""

from __future__ import annotations

import contextlib

import pytest

from itl.experiments.report.equivalence import compare_text_files
from tests.golden import CHATS, EXPERIMENTS, HERE, outputs
from tests.other_cpu import SITES, other_cpu


@pytest.mark.parametrize("arithmetic", ["native", "other-cpu"])
@pytest.mark.parametrize("name", [*EXPERIMENTS, *CHATS])
def test_outputs_are_equivalent_to_the_fixtures(name, arithmetic, tmp_path, monkeypatch):
    monkeypatch.setenv("COLUMNS", "120")
    expected = {p.name: p.read_text() for p in sorted((HERE / name).iterdir())}
    assert expected, f"no fixtures for {name}"
    emulation = other_cpu(seed=11) if arithmetic == "other-cpu" else contextlib.nullcontext()
    with emulation as cpu:
        got = outputs(name, tmp_path / name)
    if cpu is not None:  # the emulation reached every hardware-dependent site this run computes with
        assert all(cpu.hits.get(site, 0) > 0 for site in SITES), cpu.hits
    assert sorted(got) == sorted(expected)
    verdicts = [compare_text_files(f"{name}/{file}", text, got[file]) for file, text in expected.items()]
    assert all(v.ok for v in verdicts), "\n".join(v.line() for v in verdicts if not v.ok)
