"""Which words of the instruction the learners' wrong choices fail, read from a results folder's traces.

A trace's scene line lists every object's labels (``o2 starry red cube``), the teacher's line the
instruction, the learner's line the objects it points at, and the teacher's answer the right ones.  For each
object pointed at wrongly, every concept word of the instruction the object lacks counts once for that word's
group (colour, shape, texture); an object that has every word was a counting mistake."""

from __future__ import annotations

import re
from collections import Counter
from pathlib import Path

import pandas as pd

COLUMNS = ["agent", "wrong objects", "fails colour", "fails shape", "fails texture", "fits every word",
           "missed objects"]


def _words() -> dict[str, tuple[str, str]]:
    """Every concept word, singular and plural, -> (concept, group)."""
    import inflect
    from itl_sims.concepts import CONCEPT_GROUPS

    plural = inflect.engine().plural
    return {w: (c, g) for g, cs in CONCEPT_GROUPS.items() for c in cs for w in (c, plural(c))}


def trace_confusions(traces: str | Path, from_task: int = 0) -> pd.DataFrame:
    """One row per agent: the tallies of :data:`COLUMNS` over the tasks numbered ``from_task`` on (0-based,
    per run)."""
    words = _words()
    tallies: dict[str, Counter] = {}
    agent, labels, task, instruction, pointed = "", {}, -1, [], None
    for line in Path(traces).read_text(encoding="utf-8").splitlines():
        if line.startswith("=== run"):
            found = re.search(r"agent π_(\w+)", line)
            agent, task = (found.group(1) if found else "?"), -1
        elif line.startswith("--- scene"):
            objects = line.split(":", 1)[1]
            labels = {o: set(d.split()) for o, d in re.findall(r"(o\d+) ([a-z_ ]+?)\s*(?=;|$)", objects)}
        elif line.startswith("Teacher: Show me"):
            task += 1
            instruction = [words[w] for w in re.findall(r"[a-z_]+", line.lower()) if w in words]
        elif line.startswith("Learner:") and "points to" in line:
            pointed = set(re.findall(r"o\d+", line.split("points to", 1)[1]))
        elif line.startswith("Teacher:") and pointed is not None:
            if task >= from_task:
                truth = pointed if "Correct" in line else set(re.findall(r"o\d+", line))
                c = tallies.setdefault(agent, Counter())
                for o in sorted(pointed - truth):
                    failed = {g for concept, g in instruction if concept not in labels.get(o, set())}
                    c["wrong objects"] += 1
                    c.update(f"fails {g}" for g in failed)
                    c["fits every word"] += not failed
                c["missed objects"] += len(truth - pointed)
            pointed = None
    rows = [{"agent": a, **{k: int(c[k]) for k in COLUMNS[1:]}} for a, c in tallies.items()]
    return pd.DataFrame(rows, columns=COLUMNS)
