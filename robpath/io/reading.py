"""Reading a user's file: one place for the errors every reader gives (no file, no permission, not UTF-8 text).

Every error is a ScenarioError naming the file, and for text that is not UTF-8 the line of the first bad byte, so
that a scenario, a map, a ``.scen`` file and a sweep file all say the same thing about the same mistake.
"""

from __future__ import annotations

import os

from robpath.errors import ScenarioError


def read_bytes(path: str | os.PathLike, what: str = "the file") -> bytes:
    """The whole content of ``path``; ``what`` names it in the error (``"the image"``, ``"the map"``).

    Examples
    --------
    >>> read_bytes("/nowhere/a.pgm", "the image")
    Traceback (most recent call last):
    ...
    robpath.errors.ScenarioError: /nowhere/a.pgm: cannot read the image: No such file or directory
    """
    filename = os.fspath(path)
    try:
        with open(filename, "rb") as handle:
            return handle.read()
    except OSError as err:
        raise ScenarioError(f"cannot read {what}: {err.strerror or err}", file=filename) from None


def read_text(path: str | os.PathLike, what: str = "the file") -> str:
    """The content of ``path`` as UTF-8 text (a byte-order mark dropped).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "latin1.yaml"
    >>> _ = path.write_bytes(b"name: ok\\nnote: caf\\xe9\\n")
    >>> read_text(path)
    Traceback (most recent call last):
    ...
    robpath.errors.ScenarioError: ...latin1.yaml:2: expected UTF-8 text, got the byte 0xe9 (save the file as UTF-8)
    """
    raw = read_bytes(path, what)
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        raise ScenarioError(f"expected UTF-8 text, got the byte 0x{raw[err.start]:02x} (save the file as UTF-8)",
                            file=os.fspath(path), line=raw.count(b"\n", 0, err.start) + 1) from None
