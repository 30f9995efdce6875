"""The wheel holds itl, itl_sims and itl_kb (the repository's sims/ and kb/ under names of this project) and
nothing a run leaves beside them (itl-demo/, itl-chat/, ...); the package list in pyproject.toml is the folders'."""

from __future__ import annotations

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("itl", "sims", "kb")  # copied into the build
PACKAGES = ("itl", "itl_sims", "itl_kb")  # what the wheel installs
# folders the commands write by default, and look-alikes a prefix pattern would match
OUTPUT_FOLDERS = ("itl-demo", "itl-chat", "itl_runs", "sims-out", "kb_backup")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> zipfile.ZipFile:
    """Build the wheel offline from a copy of the project with output folders lying in it."""
    src = tmp_path_factory.mktemp("src")
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info")
    for name in FOLDERS:
        shutil.copytree(ROOT / name, src / name, ignore=ignore)
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy2(ROOT / name, src / name)
    for name in OUTPUT_FOLDERS:  # what a user's runs leave in the project folder, some with Python files
        (src / name).mkdir()
        (src / name / "results.csv").write_text("run,agent\n")
        (src / name / "notes.json").write_text("{}\n")
    (src / "itl-chat" / "__init__.py").write_text("")
    out = tmp_path_factory.mktemp("wheel")
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--no-index",
                           "--quiet", "-w", str(out), str(src)], capture_output=True, text=True, timeout=240)
    assert proc.returncode == 0, proc.stderr[-2000:]
    (path,) = out.glob("itl-*.whl")
    with zipfile.ZipFile(path) as zf:
        yield zf


def _dist_info(zf: zipfile.ZipFile, name: str) -> str:
    (member,) = [n for n in zf.namelist() if n.endswith(f".dist-info/{name}")]
    return zf.read(member).decode()


def test_top_level_lists_exactly_the_packages(wheel):
    assert sorted(_dist_info(wheel, "top_level.txt").split()) == sorted(PACKAGES)


def test_wheel_holds_only_the_packages_and_its_metadata(wheel):
    tops = {n.split("/")[0] for n in wheel.namelist()}
    dist_info = {t for t in tops if t.endswith(".dist-info")}
    assert tops - dist_info == set(PACKAGES)
    assert not [n for n in wheel.namelist() if n.split("/")[0] in OUTPUT_FOLDERS]
    for data in ("itl_kb/counting.pl", "itl_kb/lexicon_blocks.pl", "itl/__init__.py", "itl_sims/scene.py",
                 "itl/grounding/encoder/weights.pt", "itl/grounding/encoder/MODEL_CARD.md"):
        assert data in wheel.namelist()


def test_wheel_carries_the_licence(wheel):
    (lic,) = [n for n in wheel.namelist() if n.endswith("LICENSE")]
    text = wheel.read(lic).decode()
    assert text.startswith("MIT License") and "Copyright (c) 2026 the itl authors" in text
    assert "License: MIT" in _dist_info(wheel, "METADATA")


def test_default_output_folders_are_ignored_by_git():
    ignored = (ROOT / ".gitignore").read_text().split()
    assert {"itl-demo/", "itl-chat/"} <= set(ignored)


def test_the_package_list_is_the_folders():
    """pyproject.toml lists every package (a new subpackage of itl left out would be missing from the wheel)."""
    import tomllib

    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    folders = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "itl").rglob("__init__.py")}
    assert listed == folders | {"itl_sims", "itl_kb"}


def test_the_wheel_does_not_claim_the_generic_names(wheel):
    tops = {n.split("/")[0] for n in wheel.namelist()}
    assert not {"sims", "kb"} & tops
