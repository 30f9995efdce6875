"""The engines ``itl bench infer --peers`` sets beside ``itl infer``: ProbLog and aspmc.

Each engine is one small class: how to write its input from a ProbLog program text (:meth:`Engine.prepare`),
its whole-process command (:meth:`Engine.command`, run capped by :func:`~itl.benchmarking.sandbox.run_capped`),
how to read the marginals it prints (:meth:`Engine.parse`), and its pipeline in this process
(:meth:`Engine.solve`; :func:`run_in_process` times it in a capped child, imports excluded).  An engine that is
not installed is *absent*: :meth:`Engine.absent` says why, and its runs report the status ``absent``.

- ``itl``: ``itl infer FILE``; in process ``Theory.from_problog(text).marginals()``, as ``itl infer`` does.
- ``problog``: ``problog FILE``; in process ``get_evaluatable("sdd").create_from(..., sdd_auto_gc=True)``
  then ``evaluate()``, as ``itl bench engine`` runs it.
- ``aspmc`` (an algebraic answer-set counter, ``pip install aspmc==1.1.1``): ``aspmc -m problog -c FILE``
  on the text of :func:`aspmc_program`; in process the pipeline of its ``main`` with its defaults.
"""

from __future__ import annotations

import importlib.util
import json
import os
import re
import signal
import sys
import time
from decimal import Decimal
from pathlib import Path

from itl.benchmarking.sandbox import MEM_CAP_GIB, Capped, run_capped

NORMALISER = "itl_peer_true"  # the certain fact whose query gives P(evidence) in aspmc's input
_PRELUDE_MARK = "count_ge(_, _, K) :- K =< 0."  # the first clause of kb/counting.pl (itl.reasoning.render)
_COUNT_HEAD = re.compile(r"^count_(?:ge|le|eq)\(")
_COUNT_CALL = re.compile(r"\bcount_(ge|le|eq)\(\s*([a-z][A-Za-z0-9_]*)\s*,\s*(\d+)\s*,\s*(-?\d+)\s*\)")
_WEIGHT = re.compile(r"(?<![\w.])(\d+(?:\.\d*)?(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?)(?=\s*::)")
_RESULT = re.compile(r"^\[RESULT\] aspmc: (.*)$")
# Prolog built-ins aspmc's ProbLog reader has no counterpart for (it hands rule bodies to an ASP grounder)
_UNSUPPORTED = re.compile(r"(?<![\w'])is(?![\w'])|=<|\\==|\\=|=\.\.|\bfindall\(|\bcall\(|\bsubquery\(")


class PeerInputError(ValueError):
    """A program this engine's input cannot express (the engine's run reports ``unsupported``)."""


class PeerError(RuntimeError):
    """An engine ran but its answer cannot be read (no output for a query, evidence of probability 0)."""


# ---- ProbLog text, clause by clause ------------------------------------------------------------------

def clauses(text: str) -> list[str]:
    """The clauses of a Prolog text in order, comments removed, each without its final full stop and with
    its whitespace runs collapsed to one space (a full stop ends a clause when followed by white space,
    ``%`` or the end of the text, outside quotes and brackets)."""
    out: list[str] = []
    buf: list[str] = []
    depth, quote, i, n = 0, "", 0, len(text)
    while i < n:
        c = text[i]
        if quote:
            buf.append(c)
            if c == "\\" and i + 1 < n:
                buf.append(text[i + 1])
                i += 1
            elif c == quote:
                quote = ""
        elif c in "'\"":
            quote = c
            buf.append(c)
        elif c == "%":
            j = text.find("\n", i)
            i = n if j < 0 else j
            continue
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            i = n if j < 0 else j + 2
            continue
        elif c == "." and depth == 0 and (i + 1 == n or text[i + 1].isspace() or text[i + 1] == "%"):
            clause = " ".join("".join(buf).split())
            if clause:
                out.append(clause)
            buf = []
        else:
            depth += c in "([{"
            depth -= c in ")]}"
            buf.append(c)
        i += 1
    rest = " ".join("".join(buf).split())
    if rest:
        raise PeerInputError(f"text after the last full stop: {rest[:60]!r}")
    return out


def split_args(inner: str) -> list[str]:
    """``a(b, c), d`` -> ``["a(b, c)", "d"]``: the comma-separated arguments at bracket depth 0."""
    parts, depth, start, quote = [], 0, 0, ""
    for i, c in enumerate(inner):
        if quote:
            quote = "" if c == quote and inner[i - 1] != "\\" else quote
        elif c in "'\"":
            quote = c
        elif c in "([{":
            depth += 1
        elif c in ")]}":
            depth -= 1
        elif c == "," and depth == 0:
            parts.append(inner[start:i].strip())
            start = i + 1
    parts.append(inner[start:].strip())
    return parts


def _call_args(clause: str, functor: str) -> list[str] | None:
    """The arguments of ``clause`` if it is the fact ``functor(...)``, else None."""
    if not (clause.startswith(functor + "(") and clause.endswith(")")):
        return None
    inner = clause[len(functor) + 1:-1]
    return split_args(inner) if _balanced(inner) else None


def _balanced(s: str) -> bool:
    depth = 0
    for c in s:
        depth += c == "("
        depth -= c == ")"
        if depth < 0:
            return False
    return depth == 0


def ground_queries(text: str) -> list[str]:
    """The ground atoms of the program's ``query/1`` facts, in order (spaces removed, as engines print them)."""
    out = []
    for c in clauses(text):
        args = _call_args(c, "query")
        if args and len(args) == 1 and not re.search(r"(?<![\w'])[A-Z_]", args[0]):
            out.append(args[0].replace(" ", ""))
    return out


# ---- aspmc's input -----------------------------------------------------------------------------------

def _decimal(number: str) -> str:
    """A weight in the digits aspmc's reader accepts (``0.xxx``, ``1``, ``1.0``): the exact decimal
    expansion of the double, so it reads back to the same double."""
    d = format(Decimal(float(number)), "f")
    return d if "." in d else d + ".0"


def counting_clauses(calls: set[tuple[str, str, int, int]]) -> list[str]:
    """The ground instances of kb/counting.pl that the calls ``(op, id, n, k)`` reach (ProbLog's tabled
    grounding of the same predicates yields these clauses): ``count_ge(Id, I, K)`` holds iff at least K of
    ``count_arg(Id, 1..I)`` hold, by the recurrence ge(I, K) <- arg(I), ge(I-1, K-1); ge(I, K) <- ge(I-1, K)."""
    lines: list[str] = []
    need: list[tuple[str, int, int]] = []
    for op, ident, n, k in sorted(calls):
        if op == "eq":
            lines.append(f"count_eq({ident},{n},{k}) :- count_ge({ident},{n},{k}), \\+ count_ge({ident},{n},{k + 1})")
            need += [(ident, n, k), (ident, n, k + 1)]
        elif op == "le":
            lines.append(f"count_le({ident},{n},{k}) :- \\+ count_ge({ident},{n},{k + 1})")
            need.append((ident, n, k + 1))
        else:
            need.append((ident, n, k))
    seen: set[tuple[str, int, int]] = set()
    while need:
        ident, i, k = need.pop()
        if (ident, i, k) in seen:
            continue
        seen.add((ident, i, k))
        head = f"count_ge({ident},{i},{k})"
        if k <= 0:
            lines.append(head)
            continue
        if i >= k:
            lines.append(f"{head} :- count_arg({ident},{i}), count_ge({ident},{i - 1},{k - 1})")
            need.append((ident, i - 1, k - 1))
        if i > k:
            lines.append(f"{head} :- count_ge({ident},{i - 1},{k})")
            need.append((ident, i - 1, k))
    return lines


def _normaliser_name(text: str) -> str:
    name, i = NORMALISER, 1
    while re.search(rf"\b{name}\b", text):
        name, i = f"{NORMALISER}{i}", i + 1
    return name


def aspmc_program(text: str) -> tuple[str, str]:
    """aspmc's input for the ProbLog program ``text``, and the name of its normaliser atom.

    aspmc's ProbLog mode has no ``evidence/1``: it would ignore it.  So the evidence becomes
    constraints, and a normaliser query divides it back out:

    - ``evidence(A).`` and ``evidence(A, true).`` become the constraint ``:- \\+ A.``, ``evidence(A, false).``
      the constraint ``:- A.``; aspmc then counts only the models of the evidence, and the numbers it prints
      are P(q ∧ e) (unnormalised);
    - a certain fact ``itl_peer_true.`` with ``query(itl_peer_true).`` (another name if the program uses that
      one) makes it print P(e) as well; P(q | e) = P(q ∧ e) / P(e) (:func:`conditional`).

    Besides, each as its reader needs: comments are dropped and every clause is written on one line; a weight
    is written as the exact decimal digits of its double (the reader takes no exponent); the counting
    predicates of kb/counting.pl (Prolog arithmetic, which ProbLog's top-down grounder tables) are replaced
    by their ground instances for the calls the program makes (:func:`counting_clauses`), and ``true.`` is
    added if a body uses ``true``.  Other Prolog built-ins (``is``, ``=<``, ``\\=``, directives) raise
    :class:`PeerInputError`.
    """
    norm = _normaliser_name(text)
    prelude = _PRELUDE_MARK in text
    out: list[str] = []
    calls: set[tuple[str, str, int, int]] = set()
    for c in clauses(text):
        if prelude and _COUNT_HEAD.match(c):
            continue  # kb/counting.pl: its ground instances follow
        ev = _call_args(c, "evidence")
        if ev is not None and len(ev) in (1, 2):
            atom, value = ev[0], (ev[1] if len(ev) == 2 else "true")
            if value not in ("true", "false"):
                raise PeerInputError(f"evidence value {value!r} is neither true nor false")
            if atom.startswith("\\+"):
                atom, value = atom[2:].strip(), ("false" if value == "true" else "true")
            out.append(f":- \\+ {atom}" if value == "true" else f":- {atom}")
            continue
        if c.startswith(":-"):
            raise PeerInputError(f"directive {c[:60]!r}: aspmc reads no directives")
        if _UNSUPPORTED.search(re.sub(r"'(?:[^'\\]|\\.)*'", "''", c)):
            raise PeerInputError(f"clause {c[:60]!r} uses a Prolog built-in aspmc's reader does not take")
        if prelude:
            calls |= {(op, ident, int(n), int(k)) for op, ident, n, k in _COUNT_CALL.findall(c)}
        out.append(_WEIGHT.sub(lambda m: _decimal(m.group(1)), c))
    out += counting_clauses(calls)
    body_text = " ".join(c.partition(":-")[2] for c in out)
    if re.search(r"(?<![\w'])true(?![\w'(])", body_text):
        out.append("true")
    out += [norm, f"query({norm})"]
    return "".join(c + ".\n" for c in out), norm


def parse_aspmc(stderr: str) -> dict[str, float]:
    """``[RESULT] aspmc: ATOM:   VALUE`` lines (aspmc's log on stderr) as {atom: value}, full precision."""
    out: dict[str, float] = {}
    for line in stderr.splitlines():
        m = _RESULT.match(line.strip())
        if not m:
            continue
        atom, sep, value = m.group(1).rpartition(":")
        if not sep:
            continue
        try:
            out[atom.strip().replace('"', "'")] = float(value)
        except ValueError:
            continue
    return out


def conditional(raw: dict[str, float], norm: str, queries: list[str] | None = None) -> dict[str, float]:
    """P(q | e) = P(q ∧ e) / P(e) from aspmc's unnormalised answers (``norm``: the normaliser's name).

    ``queries``: the program's ground queries.  One aspmc does not print is one its grounder found
    underivable (false in every answer set): its probability is 0."""
    if norm not in raw:
        raise PeerError("aspmc printed no value for the normaliser query")
    pe = raw[norm]
    if not pe > 0:
        raise PeerError("the evidence has probability 0")
    out = {a: v / pe for a, v in raw.items() if a != norm}
    for q in queries or ():
        out.setdefault(q, 0.0)
    return out


# ---- the engines -------------------------------------------------------------------------------------

def _script(name: str) -> Path | None:
    exe = Path(sys.executable).with_name(name)
    return exe if exe.exists() else None


class Engine:
    """One engine: see the module docstring.  ``name`` is its column label."""

    name = ""
    module = ""  # what must be importable to run it in process
    script = ""  # the console script beside sys.executable that runs it whole

    def absent(self, in_process: bool) -> str | None:
        """Why the engine cannot run (None: it can), in process or as its command."""
        if importlib.util.find_spec(self.module) is None:
            return f"{self.module} is not importable"
        if not in_process and self.command_prefix() is None:
            return f"no {self.script!r} script beside {sys.executable}"
        return None

    def command_prefix(self) -> list[str] | None:
        exe = _script(self.script)
        return [str(exe)] if exe else None

    def prepare(self, text: str) -> str:
        """The engine's input file text for the ProbLog program ``text``."""
        return text

    def command(self, path: str | Path) -> list[str]:
        prefix = self.command_prefix()
        if prefix is None:
            raise FileNotFoundError(self.absent(False))
        return [*prefix, str(path)]

    def parse(self, stdout: str, stderr: str, prepared: str) -> dict[str, float]:
        """The marginals the command printed on the input ``prepared`` (:meth:`prepare`'s text)."""
        from itl.benchmarking.infer import parse_marginals

        return parse_marginals(stdout)

    def load(self) -> None:
        """Import what :meth:`solve` needs (done before its timing starts)."""
        __import__(self.module)

    def solve(self, text: str) -> dict[str, float]:
        """Marginals of the prepared input ``text``, computed in this process."""
        raise NotImplementedError


class ItlEngine(Engine):
    name, module, script = "itl", "itl.reasoning", "itl"

    def command_prefix(self) -> list[str] | None:
        exe = _script("itl")
        return [str(exe), "infer"] if exe else [sys.executable, "-m", "itl", "infer"]

    def solve(self, text: str) -> dict[str, float]:
        from itl.reasoning import Theory

        th = Theory.from_problog(text)
        marg = th.marginals()
        return {q: float(marg[q]) for q in th.queries}


class ProblogEngine(Engine):
    name, module, script = "problog", "problog", "problog"

    def command_prefix(self) -> list[str] | None:
        from itl.benchmarking.infer import problog_cmd

        return problog_cmd()

    def load(self) -> None:
        import problog.sdd_formula  # noqa: F401
        from problog import get_evaluatable

        get_evaluatable("sdd")

    def solve(self, text: str) -> dict[str, float]:
        from problog import get_evaluatable
        from problog.program import PrologString

        res = get_evaluatable("sdd").create_from(PrologString(text), sdd_auto_gc=True).evaluate()
        return {str(k): float(v) for k, v in res.items()}


class AspmcEngine(Engine):
    """aspmc 1.1.1 in its ProbLog mode; the input is :func:`aspmc_program`'s rewrite."""

    name, module, script = "aspmc", "aspmc", "aspmc"

    def prepare(self, text: str) -> str:
        return aspmc_program(text)[0]

    def command(self, path: str | Path) -> list[str]:
        return [*super().command(path)[:-1], "-m", "problog", "-c", str(path)]

    def parse(self, stdout: str, stderr: str, prepared: str) -> dict[str, float]:
        *queries, norm = ground_queries(prepared)
        return conditional(parse_aspmc(stderr), norm, queries)

    def load(self) -> None:
        # aspmc.compile.cnf installs SIGINT/SIGTERM handlers at import: keep ours
        saved = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
        try:
            import aspmc.compile.cnf  # noqa: F401
            import aspmc.programs.problogprogram  # noqa: F401
        finally:
            for s, h in saved.items():
                signal.signal(s, h)

    def solve(self, text: str) -> dict[str, float]:
        """aspmc's main pipeline with its defaults (guide ``both``, cycle breaking ``tp``, strategy
        ``flexible``, no preprocessing) on a prepared input; the conditional marginals."""
        import logging

        self.load()
        from aspmc.programs.problogprogram import ProblogProgram

        log = logging.getLogger("aspmc")
        level = log.level
        log.setLevel(logging.ERROR)
        try:
            program = ProblogProgram(text, [])
            program._decomposeGraph()
            program.tpUnfold()
            program.td_guided_both_clark_completion(adaptive=False, latest=False)
            cnf = program.get_cnf()
            results = cnf.evaluate(strategy="flexible", preprocessing=False)
            queries = program.get_queries()
        finally:
            log.setLevel(level)
        raw = {str(q).replace('"', "'"): float(results[i]) for i, q in enumerate(queries)}
        *asked, norm = ground_queries(text)  # aspmc_program puts the normaliser's query last
        return conditional(raw, norm, asked)


ENGINES: dict[str, type[Engine]] = {"itl": ItlEngine, "problog": ProblogEngine, "aspmc": AspmcEngine}
PEERS = ("problog", "aspmc")  # what --peers takes


def engine(name: str) -> Engine:
    return ENGINES[name]()


# ---- runs --------------------------------------------------------------------------------------------

_CHILD = "import sys; from itl.benchmarking.peers import child_main; sys.exit(child_main())"


def _arm_cap(cap: float, kill_children: bool) -> None:
    """SIGALRM at ``cap`` seconds ends this process (its exit status says "cap").  ``kill_children``: first
    kill the processes it started (aspmc runs its counter as a child), which the default action would orphan."""
    if kill_children:
        def on_alarm(signum, frame):  # noqa: ARG001
            try:
                import psutil

                for child in psutil.Process().children(recursive=True):
                    child.kill()
            except Exception:  # noqa: BLE001 -- dying of SIGALRM below matters more
                pass
            signal.signal(signal.SIGALRM, signal.SIG_DFL)
            os.kill(os.getpid(), signal.SIGALRM)

        signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, cap)


def child_main() -> int:
    """A capped child of :func:`run_in_process`: argv ENGINE CAP, the prepared input on stdin; prints
    ``{"seconds": pipeline time, "marginals": {...}}`` (imports excluded from the time)."""
    name, cap = sys.argv[1], float(sys.argv[2])
    text = sys.stdin.read()
    eng = engine(name)
    eng.load()
    _arm_cap(cap, kill_children=name == "aspmc")
    t = time.perf_counter()
    marg = eng.solve(text)
    dt = time.perf_counter() - t
    signal.setitimer(signal.ITIMER_REAL, 0)
    print(json.dumps({"seconds": dt, "marginals": marg}))
    return 0


def run_in_process(name: str, prepared: str, cap: float, mem_gib: float | None = MEM_CAP_GIB
                   ) -> tuple[Capped, float | None, dict[str, float] | None]:
    """Engine ``name``'s in-process pipeline on ``prepared`` in a capped child: (the run, pipeline seconds,
    marginals); the last two None unless it finished."""
    run = run_capped([sys.executable, "-c", _CHILD, name, str(cap)], cap, mem_gib, prepared, alarm_is_cap=True)
    if run.status != "ok":
        return run, None, None
    try:
        res = json.loads(run.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        run.status = "error"
        return run, None, None
    return run, float(res["seconds"]), {k: float(v) for k, v in res["marginals"].items()}


def run_whole(name: str, path: str | Path, prepared: str, cap: float, mem_gib: float | None = MEM_CAP_GIB
              ) -> tuple[Capped, dict[str, float] | None]:
    """Engine ``name``'s command on its input file ``path`` (whose text is ``prepared``), capped: (the run,
    the marginals it printed, None unless it finished and they could be read)."""
    eng = engine(name)
    run = run_capped(eng.command(path), cap, mem_gib)
    if run.status != "ok":
        return run, None
    try:
        return run, eng.parse(run.stdout, run.stderr, prepared)
    except (PeerError, ValueError):
        run.status = "error"
        return run, None
