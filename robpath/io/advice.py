"""Warnings about a valid scenario: things the format accepts that will not go as the author likely means.

Unlike the checks (``checks.py``), nothing here refuses a file: ``robpath validate`` prints the warnings and still
exits 0, and the editor shows them beside the status bar.
"""

from __future__ import annotations

import os
from collections import defaultdict
from collections.abc import Sequence

from robpath.io.yamlnodes import LineMap, Source, child_path, compose, item_path
from robpath.model.entities import RobotGroup, RobotSpec
from robpath.model.parking import ROUND_OFF, room_capacity, room_radius
from robpath.model.scenario import Scenario


def scenario_warnings(scenario: Scenario, robots: Sequence[RobotSpec] | None = None,
                      src: Source | None = None) -> list[str]:
    """One line per warning (``[file:line: ]targets[0].radius: warning: ...``). ``robots``: the expanded robots,
    if the caller has them (``expand_robots(scenario)`` otherwise); ``src``: where the scenario was read from."""
    if not scenario.targets:
        return []
    src = src or Source("", LineMap())
    sent: dict[str, list[float]] = defaultdict(list)        # target id -> radii of the robots sent to it
    if robots is None and all(entry.target is not None for entry in scenario.robots):
        default = scenario.robot_defaults.radius             # every target named: no placement needed
        for entry in scenario.robots:
            radius = default if entry.radius is None else entry.radius
            sent[entry.target].extend([radius] * (entry.count if isinstance(entry, RobotGroup) else 1))
    else:
        if robots is None:
            from robpath.model.placement import expand_robots

            robots = expand_robots(scenario)
        for robot in robots:
            if robot.target is not None:
                sent[robot.target].append(robot.radius)
    found = []
    for index, target in enumerate(scenario.targets):
        radii = sent.get(target.id, [])
        needed = room_radius(radii)
        if needed > target.radius * (1 + ROUND_OFF):          # √(20 · 0.04 / 0.2) is 2.0000000000000004
            mean = sum(radii) / len(radii)
            err = src.error(child_path(item_path("targets", index), "radius"),
                            f"warning: target {target.id!r} (radius {target.radius:g} m) has room for about "
                            f"{room_capacity(target.radius, mean)} robots of radius {mean:g} m, and "
                            f"{len(radii)} are sent to it; the last may not get in. Make its radius at least "
                            f"{needed:.2f} m, or send some robots elsewhere")
            found.append(str(err))
    return found


def file_warnings(path: str | os.PathLike, scenario: Scenario) -> list[str]:
    """The warnings of the scenario loaded from ``path``, with the file and line of each."""
    warnings = scenario_warnings(scenario)
    if not warnings:
        return []
    filename = os.fspath(path)
    with open(filename, encoding="utf-8-sig") as handle:
        _, lines = compose(handle.read(), filename)
    return scenario_warnings(scenario, src=Source(filename, lines))
