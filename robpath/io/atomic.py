"""Atomic file replacement: the new content appears under the name completely, or the old file stays as it was."""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any


def atomic_write(path: str | os.PathLike, write: Callable[[IO[Any]], object], *, binary: bool = False,
                 encoding: str = "utf-8") -> None:
    """Call ``write(handle)`` on a temporary file in the same folder as ``path``, then rename it to ``path``.

    The temporary file is flushed and synced before ``os.replace``, so a crash leaves either the old file or the new
    one, never a truncated one. On any exception the temporary file is removed and the exception propagates.
    Text is written with ``\\n`` line ends. An existing file keeps its permission bits; a new one gets the usual
    ``0o666 & ~umask``.
    """
    target = Path(path)
    folder = target.parent
    mode = _mode_for(target)
    options: dict[str, Any] = {} if binary else {"encoding": encoding, "newline": "\n"}
    handle = tempfile.NamedTemporaryFile("wb" if binary else "w", dir=folder, prefix=f".{target.name}.",
                                         suffix=".tmp", delete=False, **options)
    try:
        with handle:
            write(handle)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(handle.name, mode)
        os.replace(handle.name, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(handle.name)
        raise
    _sync_folder(folder)


def atomic_write_text(path: str | os.PathLike, text: str, encoding: str = "utf-8") -> None:
    """Replace ``path`` by ``text`` atomically (see ``atomic_write``)."""
    atomic_write(path, lambda handle: handle.write(text), encoding=encoding)


def _mode_for(target: Path) -> int:
    try:
        return stat.S_IMODE(os.stat(target).st_mode)
    except FileNotFoundError:
        # NamedTemporaryFile creates 0o600; a saved file should be as readable as any other file the user makes
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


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
