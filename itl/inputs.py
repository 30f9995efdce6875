"""Reading user input within limits: size, encoding and nesting depth, each refused with one clear line.

Every command reads files through :func:`read_text` (never more than :data:`MAX_INPUT_BYTES`, so
``--scene /dev/zero`` stops at once) and parses JSON through :func:`load_json`.  Parsers check
nesting with :func:`check_nesting` before they recurse, so deep input is an error naming the column,
not a RecursionError.
"""

from __future__ import annotations

import json
import os
import unicodedata
from typing import Any

from itl.errors import ItlError, ParseError

MAX_INPUT_BYTES = 64 * 1024 * 1024  # any one input file (scene, program, memory, rules)
MAX_NESTING = 100  # brackets and negations inside one LF / English expression / JSON document
MAX_EXPRESSION_CHARS = 100_000  # one LF or English expression
MAX_RUNS = 10_000  # runs of one experiment (each is a job: --runs 1e8 would build 1e8 jobs before any work)
MAX_TASKS = 100_000  # tasks (evaluation or training) of one run
MAX_SCENE_OBJECTS = 256  # objects of one scene file: relations are computed over every pair (a relational
# expression is answered in a few seconds at 256; 1,000 objects take about a minute)
MAX_EXPERIMENT_OBJECTS = 32  # objects per scene of an experiment (--objects); exact inference grows fast past that
SIM_OBJECTS = (4, 32)  # what the MuJoCo blocks scenes (--scenes sim) hold (itl_sims.blocks.LARGEST_SCENE)


class InputError(ItlError, ValueError):
    """An input file that is too large, not UTF-8 text, or nested too deeply."""


def check_counts(config: Any) -> None:
    """Refuse an experiment config whose runs, tasks or objects per scene exceed the limits, naming the setting."""
    for name, limit in (("runs", MAX_RUNS), ("tasks", MAX_TASKS), ("train_tasks", MAX_TASKS)):
        value = getattr(config, name, None)
        if isinstance(value, int) and value > limit:
            raise InputError(f"--{name.replace('_', '-')} {value} is above the limit of {limit:,}")
    objects = getattr(config, "objects", None)
    if isinstance(objects, tuple) and len(objects) == 2:
        lo, hi = objects
        given = f"--objects {lo}" if lo == hi else f"--objects {lo}-{hi}"
        if hi > MAX_EXPERIMENT_OBJECTS:
            raise InputError(f"{given} is above the limit of {MAX_EXPERIMENT_OBJECTS} objects per scene")
        if getattr(config, "scenes", None) == "sim" and not SIM_OBJECTS[0] <= lo <= hi <= SIM_OBJECTS[1]:
            raise InputError(f"{given}: the MuJoCo scenes hold {SIM_OBJECTS[0]} to {SIM_OBJECTS[1]} "
                             f"blocks (--scenes synthetic takes up to {MAX_EXPERIMENT_OBJECTS})")


def check_scene_size(count: int) -> None:
    """Refuse a scene of more than :data:`MAX_SCENE_OBJECTS` objects before any relation is computed."""
    if count > MAX_SCENE_OBJECTS:
        raise InputError(f"'objects' lists {count:,} objects, above the limit of {MAX_SCENE_OBJECTS} per scene")


def read_bytes(path: str | os.PathLike[str], what: str = "input", limit: int = MAX_INPUT_BYTES) -> bytes:
    """At most ``limit`` bytes of ``path``; larger (or endless, like /dev/zero) input is refused."""
    with open(path, "rb") as fh:
        data = fh.read(limit + 1)
    if len(data) > limit:
        raise InputError(f"{what} {os.fspath(path)}: larger than the input limit of {limit // (1024 * 1024)} MiB")
    return data


def decode(data: bytes, where: str) -> str:
    """UTF-8 text of ``data``; otherwise an error naming the first bad byte's line and column."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        col = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise InputError(f"{where}: not UTF-8 text (byte 0x{data[exc.start]:02x} at line {line}, column {col})") from None


def read_text(path: str | os.PathLike[str], what: str = "input", limit: int = MAX_INPUT_BYTES) -> str:
    """UTF-8 text of a file, within the size limit."""
    return decode(read_bytes(path, what, limit), f"{what} {os.fspath(path)}")


def _json_depth_column(text: str, limit: int) -> int | None:
    """1-based column (offset) where JSON nesting first exceeds ``limit``, ignoring brackets in strings."""
    depth, in_str, esc = 0, False, False
    for i, ch in enumerate(text):
        if in_str:
            if esc:
                esc = False
            elif ch == "\\":
                esc = True
            elif ch == '"':
                in_str = False
        elif ch == '"':
            in_str = True
        elif ch in "[{":
            depth += 1
            if depth > limit:
                return i + 1
        elif ch in "]}":
            depth -= 1
    return None


def load_json(text: str, where: str, limit: int = MAX_NESTING, **kwargs: Any) -> Any:
    """``json.loads`` with a nesting limit (checked first: the decoder recurses per level)."""
    if text.count("[") + text.count("{") > limit:
        pos = _json_depth_column(text, limit)
        if pos is not None:
            line = text.count("\n", 0, pos - 1) + 1
            col = pos - (text.rfind("\n", 0, pos - 1) + 1)
            raise InputError(f"{where}: JSON nested more than {limit} levels deep at line {line}, column {col}")
    try:
        return json.loads(text, **kwargs)
    except RecursionError:
        raise InputError(f"{where}: JSON nested too deeply") from None


def check_length(text: str) -> None:
    """Refuse an expression (LF, English, a chat message) longer than :data:`MAX_EXPRESSION_CHARS`."""
    if len(text) > MAX_EXPRESSION_CHARS:
        raise ParseError(f"expression of {len(text):,} characters is longer than the limit of "
                         f"{MAX_EXPRESSION_CHARS:,}", text, MAX_EXPRESSION_CHARS + 1)


def describe_char(ch: str) -> str:
    """A character as an error shows it: ``','``, or for anything outside ASCII its code point and
    name too, ``'е' (U+0435 CYRILLIC SMALL LETTER IE)``, since a look-alike is otherwise invisible."""
    if ch.isascii() and ch.isprintable():
        return repr(ch)
    return f"{ch!r} (U+{ord(ch):04X}{' ' + unicodedata.name(ch) if unicodedata.name(ch, '') else ''})"


def check_nesting(text: str, opening: str = "(", closing: str = ")", prefix: str = "~¬",
                  limit: int = MAX_NESTING) -> None:
    """Refuse an expression longer than :data:`MAX_EXPRESSION_CHARS` or nested more than ``limit``
    deep (open brackets plus stacked prefix operators such as ``~``), naming the column."""
    check_length(text)
    depth = 0
    run = 0  # consecutive prefix operators (each is one level of the parser's recursion)
    for i, ch in enumerate(text):
        if ch in opening:
            depth += 1
        elif ch in closing:
            depth = max(0, depth - 1)
        if ch in prefix:
            run += 1
        elif not ch.isspace():
            run = 0 if ch not in opening else run
        if depth + run > limit:
            raise ParseError(f"expression nested more than {limit} levels deep", text, i + 1)
