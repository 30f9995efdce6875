"""The README and the reference pages in docs/: their commands and code run as shown, their links resolve,
and they speak to users (no development history)."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from itl.cli import main

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
PAGES = [README, *sorted((ROOT / "docs").glob("*.md")), ROOT / "docs" / "results" / "README.md"]
FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)


def _blocks(path: Path, lang: str | None = None) -> list[str]:
    return [body for tag, body in FENCE.findall(path.read_text(encoding="utf-8")) if lang is None or tag == lang]


def test_readme_opens_with_what_it_is_then_the_two_commands():
    text = README.read_text(encoding="utf-8")
    intro = text.split("```", 1)[0]
    assert "itl is a Python library" in intro and "researchers" in intro
    setup, tests = _blocks(README)[:2]
    assert setup.strip() == "python3 -m venv .venv && . .venv/bin/activate && pip install -e . && itl demo"
    assert tests.strip() == ('python3 -m venv .venv && . .venv/bin/activate && pip install -e ".[dev]" '
                             "&& python -m pytest -q")
    assert "python -m pytest -q" in (ROOT / ".ci" / "run").read_text()
    assert len(text.splitlines()) < 300


def _python_blocks() -> list[tuple[str, int, str]]:
    return [(p.relative_to(ROOT).as_posix(), i, body) for p in PAGES for i, body in enumerate(_blocks(p, "python"))]


@pytest.mark.parametrize(("page", "index", "code"), _python_blocks(), ids=lambda v: str(v)[:30])
def test_python_examples_run(page, index, code, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # examples write memory.json, belief.pl, itl-chat/
    exec(compile(code, f"{page} block {index}", "exec"), {"__name__": "__readme__"})


def _shell_examples() -> list[tuple[str, str, str]]:
    """``$ itl ...`` lines in unlabelled blocks, with the lines printed after them."""
    out = []
    for page in PAGES:
        for body in _blocks(page, ""):
            for chunk in re.split(r"^(?=\$ itl )", body, flags=re.M):
                if chunk.startswith("$ itl "):
                    command, _, printed = chunk.partition("\n")
                    out.append((page.relative_to(ROOT).as_posix(), command[2:], printed.rstrip("\n")))
    return out


@pytest.mark.parametrize(("page", "command", "printed"), _shell_examples(), ids=lambda v: str(v)[:40])
def test_shell_examples_print_what_is_shown(page, command, printed, capsys):
    main(shlex.split(command)[1:])
    captured = capsys.readouterr()
    assert (captured.out + captured.err).rstrip("\n") == printed


LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_relative_links_resolve(page):
    targets = [t for t in LINK.findall(page.read_text(encoding="utf-8")) if "://" not in t]
    missing = [t for t in targets if not (page.parent / t).exists()]
    assert not missing
    if page == README:
        assert len(targets) >= 10


ANCHORED = re.compile(r"\]\(([^)#\s]*)#([^)\s]+)\)")
HEADING = re.compile(r"^#{1,6}\s+(.+?)\s*$", re.M)


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, code ticks and punctuation dropped, spaces as hyphens."""
    text = heading.replace("`", "").strip().lower()
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def _anchors(path: Path) -> set[str]:
    body = FENCE.sub("", path.read_text(encoding="utf-8"))  # a "# comment" in a code block is no heading
    return {slug(h) for h in HEADING.findall(body)}


def test_slugs_are_githubs() -> None:
    assert slug("Peers in `itl bench infer`") == "peers-in-itl-bench-infer"
    assert slug("Beyond the thesis: larger scenes") == "beyond-the-thesis-larger-scenes"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_link_anchors_name_a_heading(page):
    """``[x](page.md#part)`` and ``[x](#part)``: the part is a heading of that page."""
    broken = []
    for target, anchor in ANCHORED.findall(page.read_text(encoding="utf-8")):
        if "://" in target or (target and not target.endswith(".md")):
            continue
        where = page.parent / target if target else page
        if anchor not in _anchors(where):
            broken.append(f"{target}#{anchor}")
    assert not broken


HISTORY = re.compile(r"\bissue\s*#?\d+|this session|before issue|DESIGN\s*§|\bcommit\s+`?[0-9a-f]{7}", re.I)


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_no_development_history(page):
    text = page.read_text(encoding="utf-8")
    if page.parent.name == "results":  # it may say which commit wrote a folder, nothing else of the history
        text = re.sub(r"\b(?:at|commit)\s+`?[0-9a-f]{7}\b`?", "", text)
    assert not HISTORY.findall(text)
    assert "session's" not in text and "before this" not in text


def test_the_folder_table_names_every_package_and_room():
    """The README's table of folders describes the tree as it is: every package of itl, every room of
    itl/experiments, sims/ and kb/."""
    table = README.read_text(encoding="utf-8").split("| folder | what it holds |", 1)[1].split("\n\n", 1)[0]
    packages = {f"itl/{p.name}/" for p in (ROOT / "itl").iterdir() if (p / "__init__.py").is_file()}
    rooms = {f"`{p.name}/`" for p in (ROOT / "itl" / "experiments").iterdir() if (p / "__init__.py").is_file()}
    missing = sorted(n for n in packages | {"sims/", "kb/"} if f"`{n}`" not in table)
    missing += sorted(r for r in rooms if r not in table)
    assert missing == [] and len(rooms) == 4
