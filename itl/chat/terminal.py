"""The terminal front end of :class:`itl.chat.Session`: an interactive loop or a script of lines.

Interactive: line editing and history from the standard library's ``readline`` (Tab completes the
``:commands`` and object ids); Ctrl-D, Ctrl-C, SIGTERM and SIGHUP leave cleanly, saving the memory
when a memory file was given (the save itself is not interruptible by a second Ctrl-C, and it is
atomic).  ``--script FILE``: the person's lines from a file, echoed after the prompt so the output
reads as the conversation; a refused line is reported
with its line number and makes the exit status 1 (the rest of the script still runs).  A line that
answers the wrong move (a question where the learner acted, a new task while it waits for a reply, …;
see :mod:`itl.chat.script`) stops the script there with the file, the line number and what the
learner had said: a script of fixed replies is written for ``--question-policy never``.  An empty line
is the person's silence when the learner has just picked or placed an object (a move task), and is
skipped otherwise; so is a ``#`` comment.  A line longer than the input limit is refused in one line.
"""

from __future__ import annotations

import os
import signal
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TextIO

from itl.chat.reply import Reply
from itl.chat.session import Session

PROMPT = "you> "
COMMANDS = (":belief", ":why", ":program", ":undo", ":scene", ":picture", ":save", ":quit", ":help")


def _print(lines: list[str], out: TextIO) -> None:
    for line in lines:
        print(line, file=out)
    out.flush()


@contextmanager
def _leave_on_signals() -> Iterator[None]:
    """SIGTERM / SIGHUP end the loop as Ctrl-C does; Ctrl-C works even when the chat was started with
    SIGINT ignored (a non-interactive shell does that to background jobs)."""
    def stop(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    old = {s: signal.signal(s, stop) for s in (signal.SIGTERM, signal.SIGHUP)}
    old[signal.SIGINT] = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


@contextmanager
def main_thread_signals() -> Iterator[None]:
    """Hold Ctrl-C, SIGTERM and SIGHUP back while the chat computes, and deliver them when it waits for
    input again.  Every thread started meanwhile (Mesa's llvmpipe workers, torch's pool) inherits the
    block, so these signals can only ever reach the main thread — the one waiting in ``input()``: a
    signal delivered to a worker would leave the prompt hanging.  A turn is never cut in half."""
    signals = {signal.SIGINT, signal.SIGTERM, signal.SIGHUP}
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, signals)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _echo(line: str, width: int = 200) -> str:
    """The script line as echoed after the prompt; a very long one is cut (its length said)."""
    text = line.strip()
    return text if len(text) <= width else f"{text[:width // 2]}… ({len(text):,} characters)"


def _say(session: Session, line: str) -> Reply:
    """The session's reply; an unexpected failure is one line and the chat goes on (the belief is
    never half-updated: updates swap in complete snapshots).  ITL_DEBUG=1 shows the traceback."""
    try:
        return session.say(line)
    except Exception as exc:  # noqa: BLE001 - a person at the keyboard gets one line, never a traceback
        if os.environ.get("ITL_DEBUG", "") not in ("", "0"):
            raise
        first = (str(exc).strip().splitlines() or [""])[0]
        return Reply([f"internal error: {type(exc).__name__}: {first} (ITL_DEBUG=1 shows the traceback)"],
                     accepted=False)


def _close(session: Session, out: TextIO) -> None:
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C must not cut the save short
    try:
        lines = session.close()
        _print(lines, sys.stderr if session.save_failed else out)
    finally:
        signal.signal(signal.SIGINT, previous)


def prepare_line_editing() -> None:
    """Load GNU readline before the renderer starts: Mesa's llvmpipe brings libLLVM, which links
    libedit, and a readline loaded after it loses its key bindings (Tab completion)."""
    try:
        import readline  # noqa: F401
    except ImportError:  # not on every platform; input() still works
        pass


def _readline(session: Session) -> None:
    try:
        import readline
    except ImportError:
        return

    def complete(text: str, state: int) -> str | None:
        words = list(COMMANDS) + list(session.objects)
        matches = [w for w in words if w.startswith(text)]
        return matches[state] if state < len(matches) else None

    readline.set_completer_delims(" \t\n")
    readline.set_completer(complete)
    readline.parse_and_bind("tab: complete")


def interactive(session: Session, out: TextIO | None = None) -> int:
    """Read–eval loop on the terminal until :quit, Ctrl-D or Ctrl-C."""
    out = out or sys.stdout
    _print(session.opening.lines + ["type :help for what you can say; Ctrl-D or :quit leaves"], out)
    _readline(session)
    try:
        with _leave_on_signals():
            while True:
                try:
                    line = input(PROMPT)
                except EOFError:
                    print(file=out)
                    break
                with main_thread_signals():
                    reply = _say(session, line)
                    _print([f"! {reply.text}"] if not reply.accepted else reply.lines, out)
                if reply.quit:
                    break
    except KeyboardInterrupt:
        print(file=out)
    _close(session, out)
    return 1 if session.save_failed else 0


def scripted(session: Session, path: str | Path, out: TextIO | None = None) -> int:
    """Play the person's lines from ``path``; 1 if any line was refused."""
    out = out or sys.stdout
    from itl.chat.script import out_of_step
    from itl.inputs import read_text

    lines = read_text(Path(path), "script").splitlines()
    _print(session.opening.lines, out)
    refused: list[int] = []
    stopped = left = False
    try:
        with _leave_on_signals():
            for number, line in enumerate(lines, start=1):
                if line.lstrip().startswith("#") or not line.strip() and not session.awaits_silence:
                    continue
                print(f"{PROMPT}{_echo(line)}", file=out)
                mismatch = out_of_step(session, line, f"script {path} line {number}")
                if mismatch is not None:
                    refused.append(number)
                    stopped = True
                    _print([f"! {mismatch}; the script stops here"], out)
                    break
                reply = _say(session, line)
                if not reply.accepted:
                    refused.append(number)
                    _print([f"! {path}:{number}: {reply.text}"], out)
                else:
                    _print(reply.lines, out)
                if reply.quit:
                    left = True
                    break
    except KeyboardInterrupt:
        print(file=out)
    else:
        waiting = dict(session.summary())["waiting for"]
        if not stopped and not left and (session.pending is not None or session.typo is not None):
            _print([f"(the script ends while the chat waits for {waiting})"], out)
    _close(session, out)
    if stopped:
        print(f"itl chat: {path} stopped at line {refused[-1]}: out of step with the learner (see the line above)",
              file=sys.stderr)
        return 1
    if session.save_failed:
        return 1
    if refused:
        where = ", ".join(map(str, refused))
        print(f"itl chat: {len(refused)} line{'s' if len(refused) > 1 else ''} of {path} refused "
              f"(line{'s' if len(refused) > 1 else ''} {where})", file=sys.stderr)
        return 1
    return 0
