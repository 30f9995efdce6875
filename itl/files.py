"""Crash-safe file writes shared by the memory (belief persistence) and the experiment outputs."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from itl.errors import ItlError


class NotRegularFile(ItlError, ValueError):
    """A write target that exists and is not a regular file."""


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _write_target(path: str | os.PathLike[str], name: str) -> Path:
    """The file a write of ``path`` replaces (a symlink's target); refuses one that exists and is not a
    regular file (a device node, a FIFO, a folder), naming it ``name``."""
    target = Path(path)
    if target.is_symlink():
        target = Path(os.path.realpath(target))
    if target.exists() and not target.is_file():
        kind = "a folder" if target.is_dir() else "not a regular file (a device, FIFO or socket)"
        raise NotRegularFile(f"cannot write {name}: it is {kind}")
    return target


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Replace ``path`` by ``text`` so that an interruption leaves the previous content intact.

    Written to a temporary file in the same folder, fsynced, renamed over the target, and the folder
    fsynced so the rename is durable.  The file gets the usual permissions (0666 less the umask),
    not the private mode of a temporary file.  A symlink is written through (its target is replaced,
    the link stays); a target that exists but is not a regular file (a device node, a FIFO, a folder) is
    refused rather than replaced.
    """
    target = _write_target(path, os.fspath(path))
    directory = target.parent if str(target.parent) else Path(".")
    directory.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    try:
        dfd = os.open(directory, os.O_RDONLY)
    except OSError:
        return target
    try:
        os.fsync(dfd)
    except OSError:
        pass
    finally:
        os.close(dfd)
    return target


class NotWritable(ItlError):
    """A write target in a folder where no file can be created."""


def check_writable(path: str | os.PathLike[str], what: str = "") -> None:
    """Refuse, before any work, a target :func:`atomic_write_text` could not write: one that exists and
    is not a regular file, or whose folder (the nearest existing one: the rest is created when
    writing) takes no new file; ``what`` names the file in the error ("memory file").  Probed by creating and removing a temporary file, since permission
    bits do not tell (root, read-only or virtual file systems such as /proc)."""
    name = f"the {what} {os.fspath(path)}" if what else os.fspath(path)
    target = _write_target(path, name)
    folder = target.parent if str(target.parent) else Path(".")
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    if not folder.is_dir():
        raise NotWritable(f"cannot write {name}: {folder} is not a folder")
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".probe", dir=folder)
    except OSError as exc:
        raise NotWritable(f"cannot write {name}: no file can be created in {folder} "
                          f"({exc.strerror or exc})") from None
    os.close(fd)
    Path(probe).unlink(missing_ok=True)


def check_output_folder(path: str | os.PathLike[str], option: str = "--out") -> Path:
    """Make sure ``path`` is a folder this process can write into, before any work is done.

    A command that computes for a while and only then finds its output folder unwritable has wasted
    that time; this creates the folder (and missing parents) and writes and removes a probe file in it,
    which also catches read-only file systems and pseudo file systems where permission bits lie (and
    a root user, for whom they are not checked).  Folders it created are removed again on failure.
    """
    text = os.fspath(path)
    if not text.strip():
        raise ItlError(f"{option} is empty: name an output folder")
    folder = Path(text)
    if folder.exists() and not folder.is_dir():
        raise ItlError(f"{option} {text}: exists and is not a folder")
    missing = []
    probe = folder
    while not probe.exists() and probe.parent != probe:
        missing.append(probe)
        probe = probe.parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".itl-write-check.", dir=folder)
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        for made in missing:  # deepest first
            try:
                made.rmdir()
            except OSError:
                pass
        raise ItlError(f"{option} {text}: cannot write there ({exc.strerror or exc})") from None
    return folder
