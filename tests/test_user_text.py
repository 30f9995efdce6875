"""Text users read cites only what they have: no internal specification, and every citation of the
method page names one of its sections."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
METHOD = ROOT / "docs" / "method.md"
USER_TREES = ("itl", "sims", "kb", "notebooks", "docs")  # plus README.md
CITING_TREES = (*USER_TREES, "benchmarks", "tests")
SKIP_DIRS = {"__pycache__", ".ipynb_checkpoints", ".pytest_cache"}
# "docs/method.md, Update", "docs/method.md (Decisions and ties)", "[…](docs/method.md), "Readings""
CITATION = re.compile(r"docs/method\.md[`\]\)]*(?:,\s+|\s+\()[\"“]?")
SPEC = "DESIGN"


def _text_files(trees: tuple[str, ...]) -> list[tuple[Path, str]]:
    """(path, text) of every UTF-8 file under ``trees`` and README.md; binary files are skipped."""
    out = [(ROOT / "README.md", (ROOT / "README.md").read_text(encoding="utf-8"))]
    for tree in trees:
        for path in sorted((ROOT / tree).rglob("*")):
            if not path.is_file() or SKIP_DIRS & set(path.relative_to(ROOT).parts):
                continue
            try:
                out.append((path, path.read_text(encoding="utf-8")))
            except UnicodeDecodeError:
                continue
    return out


def method_sections(text: str) -> list[str]:
    """The section headings of the method page (``## Name``), longest first."""
    return sorted((m.group(1).strip() for m in re.finditer(r"^#{2,3}\s+(.+)$", text, re.M)), key=len, reverse=True)


def bad_citations(text: str, sections: list[str]) -> list[str]:
    """Each "docs/method.md, <Section>" / "docs/method.md (<Section>)" whose text after the separator does
    not begin with a section heading (whole words), as the 40 characters that follow it.  A citation may
    wrap over lines and comment markers."""
    flat = re.sub(r"\s*\n\s*(?:#\s*)?", " ", text)
    bad = []
    for m in CITATION.finditer(flat):
        rest = flat[m.end():]
        if not any(rest.startswith(s) and not rest[len(s):len(s) + 1].isalnum() for s in sections):
            bad.append(rest[:40])
    return bad


def test_no_user_text_cites_the_internal_specification():
    hits = [f"{path.relative_to(ROOT)}:{n}" for path, text in _text_files(USER_TREES)
            for n, line in enumerate(text.splitlines(), 1) if SPEC in line]
    assert not hits, f"{SPEC} mentioned in: {', '.join(hits)}"


def test_method_page_has_the_sections_the_code_cites():
    sections = method_sections(METHOD.read_text(encoding="utf-8"))
    assert {"Semantics", "Analyses", "Inference", "Update", "Dialogue", "Protocols", "Readings",
            "Decisions and ties"} <= set(sections)
    found, problems = 0, []
    for path, text in _text_files(CITING_TREES):
        if path == Path(__file__).resolve():
            continue
        found += len(CITATION.findall(re.sub(r"\s*\n\s*(?:#\s*)?", " ", text)))
        for rest in bad_citations(text, sections):
            problems.append(f"{path.relative_to(ROOT)}: docs/method.md, {rest!r}")
    assert found > 50  # the code does cite the page
    assert not problems, "citations of no section of docs/method.md: " + "; ".join(problems)


def test_citation_check_rejects_a_missing_section():
    sections = method_sections("# Method\n\n## Update\n\ntext\n\n## Decisions and ties\n")
    assert bad_citations("see docs/method.md, Update step 3", sections) == []
    assert bad_citations("tolerance of docs/method.md\n    # (Decisions and\n    # ties)) here", sections) == []
    assert bad_citations("(docs/method.md, Updates)", sections) == ["Updates)"]
    assert bad_citations("[`docs/method.md`](docs/method.md), \"Inference\"", sections) == ["Inference\""]
