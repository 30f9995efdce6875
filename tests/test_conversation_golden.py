"""Every protocol's results, turns and traces, and two scripted chats, byte for byte as the fixtures in
tests/data/golden (written before the conversation layer was renovated; see tests/golden.py)."""

from __future__ import annotations

import pytest

from tests.golden import CHATS, EXPERIMENTS, HERE, outputs


@pytest.mark.parametrize("name", [*EXPERIMENTS, *CHATS])
def test_outputs_are_byte_identical_to_the_fixtures(name, tmp_path, monkeypatch):
    monkeypatch.setenv("COLUMNS", "120")
    expected = {p.name: p.read_text() for p in sorted((HERE / name).iterdir())}
    assert expected, f"no fixtures for {name}"
    got = outputs(name, tmp_path / name)
    assert sorted(got) == sorted(expected)
    for file, text in expected.items():
        assert got[file] == text, f"{name}/{file} differs from its fixture"
