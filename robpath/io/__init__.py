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
from robpath.io.reading import read_text
from robpath.io.scenario_file import dump_scenario, rounded, scenario_from_data, scenario_to_dict
from robpath.io.yamlnodes import LineMap, NeedsFullRead, Source, compose, compose_fast, gc_paused
from robpath.model import Scenario

__all__ = ["load_scenario", "parse_scenario", "scenario_to_dict", "dump_scenario", "save_scenario",
           "as_written"]


def parse_scenario(text: str, filename: str = "<string>", known_techniques: Iterable[str] | None = None) -> Scenario:
    """The scenario that the YAML ``text`` describes, checked.

    Parameters
    ----------
    text : str
        YAML in the scenario format (``docs/scenario-format.md``).
    filename : str
        Only used in messages.
    known_techniques : iterable of str, optional
        The registered technique names; when given, ``technique`` must be one of them.

    Returns
    -------
    Scenario
        Checked in full: types and keys, then ids, overlaps and the placement of groups.

    Raises
    ------
    ScenarioError
        Naming the file, line and path of the first problem.

    Examples
    --------
    >>> parse_scenario("version: 1\\nworld: {width: 10, height: 5}\\n").world
    World(width=10.0, height=5.0, walls=True)
    >>> parse_scenario("version: 1\\nworld: {width: -1, height: 5}\\n", "bad.yaml")
    Traceback (most recent call last):
    ...
    robpath.errors.ScenarioError: bad.yaml:2: world.width: expected a number > 0, got -1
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


def _checked_parts(scenario: Scenario) -> tuple:
    """What the semantic checks read (``check_scenario`` without known techniques)."""
    return (scenario.robots, scenario.obstacles, scenario.targets, scenario.world, scenario.robot_defaults,
            scenario.sim)


def as_written(scenario: Scenario, known_techniques: Iterable[str] | None = None,
               checked: Scenario | None = None) -> Scenario:
    """A scenario made in memory (an editor's) as its file should hold it: its numbers rounded as a person would
    type them (to a micrometre), then read and checked by the loader; saving and loading it gives it back.

    Raises the loader's ScenarioError for anything a file could not hold, naming the path
    (``field.rho0: expected a number > 0, got 0``) without file or line.

    Parameters
    ----------
    scenario : Scenario
    known_techniques : iterable of str, optional
        As for ``parse_scenario``.
    checked : Scenario, optional
        A scenario that passed these checks before (the editor's previous state); when ``scenario`` differs from it
        only in what the semantic checks do not read (name, field parameters, ...), they are not run again, which
        spares the placement of every robot group on each such edit.

    Returns
    -------
    Scenario

    Examples
    --------
    >>> from robpath.model import World
    >>> as_written(Scenario(world=World(10.123456789, 5.0))).world.width
    10.123457
    """
    src = Source("", LineMap())
    src.loaded_maps.update({(o.file, o.cell_size, o.unknown): o.grid for o in scenario.obstacles
                            if o.type == "map" and o.grid is not None})
    written = scenario_from_data(rounded(scenario_to_dict(scenario)), src)
    if known_techniques is not None or checked is None or _checked_parts(written) != _checked_parts(checked):
        check_scenario(written, src, known_techniques)
    return written


def load_scenario(path: str | os.PathLike, known_techniques: Iterable[str] | None = None) -> Scenario:
    """The scenario in the file at ``path`` (UTF-8 YAML), checked like ``parse_scenario``.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    known_techniques : iterable of str, optional
        As for ``parse_scenario``.

    Returns
    -------
    Scenario
        As ``parse_scenario`` returns it.

    Raises
    ------
    ScenarioError
        When the file cannot be read, is not UTF-8, or is not a valid scenario.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "yard.yaml"
    >>> _ = path.write_text("{version: 1, name: A yard, world: {width: 10, height: 5}}", encoding="utf-8")
    >>> scenario = load_scenario(path)
    >>> scenario.name, len(scenario.robots), scenario.technique
    ('A yard', 0, 'modified-escape')
    """
    filename = os.fspath(path)
    return parse_scenario(read_text(filename), filename, known_techniques)


def save_scenario(scenario: Scenario, path: str | os.PathLike) -> None:
    """Write ``scenario`` to ``path`` atomically (a temporary file in the same folder, then a rename).

    The scenario is written as it is, without validation, so that an editor can save work in progress.

    Parameters
    ----------
    scenario : Scenario
    path : str or os.PathLike

    Raises
    ------
    RobpathError
        When the file cannot be written; the old file, if any, is then unchanged.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from robpath.model import Scenario, World
    >>> scenario = Scenario(world=World(10.0, 5.0), name="yard")
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     save_scenario(scenario, Path(folder) / "yard.yaml")
    ...     load_scenario(Path(folder) / "yard.yaml") == scenario
    True
    """
    if any(o.type == "map" for o in scenario.obstacles):
        from robpath.io.maps import relocate_maps  # a map's file is relative to the scenario's folder
        scenario = relocate_maps(scenario, path)
    text = dump_scenario(scenario)
    try:
        atomic_write_text(path, text)
    except OSError as err:
        raise RobpathError(f"{os.fspath(path)}: cannot save the scenario: {err.strerror or err}") from err
