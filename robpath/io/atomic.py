"""Atomic file replacement: the new content appears under the name completely, or the old file stays as it was."""

from __future__ import annotations

import contextlib
import errno
import os
import re
import stat
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

STALE_AFTER = 3600.0      # [s] a temporary file of ours older than this was left by a killed save


def atomic_write(path: str | os.PathLike, write: Callable[[IO[Any]], object], *, binary: bool = False,
                 encoding: str = "utf-8") -> None:
    """Call ``write(handle)`` on a temporary file in the same folder as ``path``, then rename it to ``path``.

    The temporary file is flushed and synced before ``os.replace``, so a crash leaves either the old file or the new
    one, never a truncated one. On any exception the temporary file is removed and the exception propagates.
    Text is written with ``\\n`` line ends. An existing file keeps its permission bits and, where the system
    allows, its owner and group; a new one gets the usual ``0o666 & ~umask``. A symbolic link is saved through:
    its target is replaced atomically and the link stays. A read-only file is refused (PermissionError) and left
    as it is. Temporary files of earlier saves of the same name that a kill left behind (older than an hour,
    and owned by this user) are removed.
    """
    target = Path(os.path.realpath(path)) if os.path.islink(path) else Path(path)
    problem = output_problem(target)
    if problem:
        raise PermissionError(errno.EACCES, problem, os.fspath(path))
    folder = target.parent
    previous = _stat_or_none(target)
    mode = _mode_for(previous)
    _remove_stale_temporaries(folder, target.name)
    options: dict[str, Any] = {} if binary else {"encoding": encoding, "newline": "\n"}
    handle = tempfile.NamedTemporaryFile("wb" if binary else "w", dir=folder, prefix=f".{target.name}.",
                                         suffix=".tmp", delete=False, **options)
    try:
        with handle:
            write(handle)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(handle.name, mode)
        _keep_owner(handle.name, previous)
        os.replace(handle.name, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(handle.name)
        raise
    _sync_folder(folder)


def atomic_write_text(path: str | os.PathLike, text: str, encoding: str = "utf-8") -> None:
    """Replace ``path`` by ``text`` atomically (see ``atomic_write``)."""
    atomic_write(path, lambda handle: handle.write(text), encoding=encoding)


def output_problem(path: str | os.PathLike) -> str:
    """Why ``path`` cannot be written by ``atomic_write``, in a few words ("" when it can): a missing folder, a
    folder this user cannot write in (or on a read-only file system), a folder in place of the file, or a
    read-only file. Checked before long work, so that its result is not lost at the end."""
    target = Path(os.path.realpath(path)) if os.path.islink(path) else Path(path)
    folder = target.parent
    if not folder.exists():
        return f"the folder {os.fspath(folder)!r} does not exist"
    if not folder.is_dir():
        return f"{os.fspath(folder)!r} is not a folder"
    if target.is_dir():
        return "is a folder, not a file"
    info = _stat_or_none(target)
    if info is not None and (not stat.S_IMODE(info.st_mode) & 0o222 or not os.access(target, os.W_OK)):
        return "the file is read-only; make it writable (chmod u+w) or save under another name"
    if not os.access(folder, os.W_OK | os.X_OK):
        try:
            read_only_fs = bool(os.statvfs(folder).f_flag & os.ST_RDONLY)
        except (OSError, AttributeError):
            read_only_fs = False
        where = "is on a read-only file system" if read_only_fs else "is not writable by this user"
        return f"the folder {os.fspath(folder)!r} {where}"
    return ""


def _stat_or_none(target: Path):
    try:
        return os.stat(target)
    except FileNotFoundError:
        return None


def _mode_for(previous) -> int:
    if previous is not None:
        return stat.S_IMODE(previous.st_mode)
    # NamedTemporaryFile creates 0o600; a saved file should be as readable as any other file the user makes
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def _keep_owner(name: str, previous) -> None:
    """Give the new file the old one's owner and group (saving as root must not take a user's file); where the
    system refuses (an ordinary user cannot give files away), the new file stays this user's."""
    if previous is None or not hasattr(os, "chown"):
        return
    info = os.stat(name)
    if (info.st_uid, info.st_gid) != (previous.st_uid, previous.st_gid):
        with contextlib.suppress(PermissionError):
            os.chown(name, previous.st_uid, previous.st_gid)


def _remove_stale_temporaries(folder: Path, name: str, now: float | None = None) -> None:
    """Remove the temporary files a killed save of ``name`` left in ``folder``: only names that NamedTemporaryFile
    makes for it, only regular files of this user, only those older than STALE_AFTER (a save running now in another
    process is younger)."""
    pattern = re.compile(rf"\.{re.escape(name)}\.[a-z0-9_]{{8}}\.tmp")
    now = time.time() if now is None else now
    uid = os.getuid() if hasattr(os, "getuid") else None
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return
    for entry in entries:
        if not pattern.fullmatch(entry.name):
            continue
        with contextlib.suppress(OSError):
            info = entry.stat(follow_symlinks=False)
            if (stat.S_ISREG(info.st_mode) and (uid is None or info.st_uid == uid)
                    and now - info.st_mtime > STALE_AFTER):
                os.unlink(entry.path)


def _sync_folder(folder: Path) -> None:
    """Make the rename itself durable where the platform allows syncing a directory (POSIX)."""
    if os.name != "posix":
        return
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
