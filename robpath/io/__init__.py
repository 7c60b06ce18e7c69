"""Scenario files: load (safe YAML, strict keys, ``file:line: path:`` errors), validate, dump and save atomically.

``load_scenario`` and ``parse_scenario`` return a fully checked Scenario or raise ScenarioError; they never return
a half-loaded one. ``dump_scenario`` writes the same format back so that parsing the text gives an equal Scenario.

A file is read twice only when it is refused: first without line marks (``compose_fast``, several times faster on a
big file), and on any problem again with them (``compose``), which gives the message its line. Both readings give
the same Scenario for every file that they accept.
"""

from __future__ import annotations

import os
from collections.abc import Iterable

from robpath.errors import RobpathError, ScenarioError
from robpath.io.atomic import atomic_write_text
from robpath.io.checks import check_scenario
from robpath.io.scenario_file import dump_scenario, scenario_from_data, scenario_to_dict
from robpath.io.yamlnodes import LineMap, NeedsFullRead, Source, compose, compose_fast, gc_paused
from robpath.model import Scenario

__all__ = ["load_scenario", "parse_scenario", "scenario_to_dict", "dump_scenario", "save_scenario"]


def parse_scenario(text: str, filename: str = "<string>", known_techniques: Iterable[str] | None = None) -> Scenario:
    """The scenario that the YAML ``text`` describes, checked; ``filename`` is only used in messages.

    known_techniques : the registered technique names; when given, ``technique`` must be one of them.
    Raises ScenarioError naming the file, line and path of the first problem.
    """
    known = None if known_techniques is None else tuple(known_techniques)    # read twice on a bad file
    with gc_paused():
        try:
            return _parse(text, filename, known, fast=True)
        except (NeedsFullRead, ScenarioError):
            # the fast reading keeps no lines: read again the line-keeping way, which raises the exact message
            return _parse(text, filename, known, fast=False)


def _parse(text: str, filename: str, known_techniques: tuple[str, ...] | None, *, fast: bool) -> Scenario:
    """fast: read without lines (raising NeedsFullRead or a ScenarioError without a line for any problem)."""
    if fast:
        data = compose_fast(text)
        # no lines, but the top-level keys present: the checks ask whether the file names a technique
        lines = LineMap(keys=dict.fromkeys(data, 0) if isinstance(data, dict) else {})
    else:
        data, lines = compose(text, filename)
    src = Source(filename, lines)
    scenario = scenario_from_data(data, src)
    check_scenario(scenario, src, known_techniques)
    return scenario


def load_scenario(path: str | os.PathLike, known_techniques: Iterable[str] | None = None) -> Scenario:
    """The scenario in the file at ``path`` (UTF-8 YAML), checked like ``parse_scenario``."""
    filename = os.fspath(path)
    try:
        with open(filename, "rb") as handle:
            raw = handle.read()
    except OSError as err:
        raise ScenarioError(f"cannot read the file: {err.strerror or err}", file=filename) from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = raw.count(b"\n", 0, err.start) + 1
        raise ScenarioError(f"expected UTF-8 text, got the byte 0x{raw[err.start]:02x} (save the file as UTF-8)",
                            file=filename, line=line) from None
    return parse_scenario(text, filename, known_techniques)


def save_scenario(scenario: Scenario, path: str | os.PathLike) -> None:
    """Write ``scenario`` to ``path`` atomically (a temporary file in the same folder, then a rename).

    The scenario is written as it is, without validation, so that an editor can save work in progress.
    Raises RobpathError when the file cannot be written; the old file, if any, is then unchanged.
    """
    if any(o.type == "map" for o in scenario.obstacles):
        from robpath.io.maps import relocate_maps     # a map's file is relative to the scenario's folder
        scenario = relocate_maps(scenario, path)
    text = dump_scenario(scenario)
    try:
        atomic_write_text(path, text)
    except OSError as err:
        raise RobpathError(f"{os.fspath(path)}: cannot save the scenario: {err.strerror or err}") from err
