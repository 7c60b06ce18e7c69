"""Scenario edits as pure functions: each takes a Scenario and returns the edited copy (no Qt).

The editor refers to scenario entries by key: ``("obstacle", i)``, ``("target", i)`` or ``("robot", i)``,
``i`` being the index in ``scenario.obstacles``, ``scenario.targets`` or ``scenario.robots`` (a robot entry is
either one ``RobotSpec`` or a whole ``RobotGroup``).
"""

from __future__ import annotations

import re
from dataclasses import replace

from robpath.errors import ScenarioError
from robpath.model.entities import RobotGroup, RobotSpec, Target
from robpath.model.obstacles import Obstacle, translated
from robpath.model.placement import expand_robots
from robpath.model.scenario import Scenario

OBSTACLE, TARGET, ROBOT = "obstacle", "target", "robot"
KINDS = (OBSTACLE, TARGET, ROBOT)

Key = tuple[str, int]


def _field_of(kind: str) -> str:
    return {OBSTACLE: "obstacles", TARGET: "targets", ROBOT: "robots"}[kind]


def entries(scenario: Scenario, kind: str) -> tuple:
    return getattr(scenario, _field_of(kind))


def entry(scenario: Scenario, key: Key):
    return entries(scenario, key[0])[key[1]]


def check_group_area(scenario: Scenario, key: Key):
    """Refuse a robot group's area as the file loader does (x0 < x1 and y0 < y1), with its message: a ScenarioError.
    Placing robots in an area typed upside down would fail with a bare ValueError."""
    from robpath.io.schema import Area
    from robpath.io.yamlnodes import LineMap, Source

    group = entry(scenario, key)
    Area().read([float(v) for v in group.area], f"{_field_of(key[0])}[{key[1]}].area", Source(None, LineMap()))


def group_robot_ids(scenario: Scenario) -> list[str]:
    """The ids every group will give its robots, computed without placing them."""
    ids, number = [], 0
    for robot in scenario.robots:
        if isinstance(robot, RobotGroup):
            number += 1
            prefix = robot.id_prefix if robot.id_prefix is not None else f"g{number}-"
            ids.extend(f"{prefix}{k}" for k in range(1, robot.count + 1))
    return ids


def next_ids(used, prefix: str, count: int = 1) -> list[str]:
    """``count`` fresh ids ``prefix<k>``, numbered after the highest ``prefix<k>`` already used."""
    pattern = re.compile(rf"^{re.escape(prefix)}(\d+)$")
    numbers = [int(m.group(1)) for u in used if (m := pattern.match(u or ""))]
    start = max(numbers, default=0) + 1
    return [f"{prefix}{k}" for k in range(start, start + count)]


def robot_ids_in_use(scenario: Scenario) -> list[str]:
    return [r.id for r in scenario.robots if isinstance(r, RobotSpec)] + group_robot_ids(scenario)


def add_obstacle(scenario: Scenario, obstacle: Obstacle) -> Scenario:
    """Append the obstacle, giving it a fresh ``o<k>`` id when it has none."""
    if not obstacle.id:
        obstacle = replace(obstacle, id=next_ids([o.id for o in scenario.obstacles], "o")[0])
    return scenario.with_(obstacles=scenario.obstacles + (obstacle,))


def add_robot(scenario: Scenario, x: float, y: float, heading: float = 0.0) -> Scenario:
    """Append one explicit robot at (x, y) [m], heading [deg], with a fresh ``r<k>`` id."""
    robot = RobotSpec(id=next_ids(robot_ids_in_use(scenario), "r")[0], position=(float(x), float(y)),
                      heading=float(heading))
    return scenario.with_(robots=scenario.robots + (robot,))


def add_robots_in_area(scenario: Scenario, kind: str, count: int, area, as_group: bool) -> Scenario:
    """``count`` robots in ``area = (x0, y0, x1, y1)`` [m], on a grid or at random, as one group or explicitly.

    The placement rules are those of ``expand_robots``: robots never overlap each other, an obstacle or the world
    border. Raises ScenarioError when the area cannot hold them.
    """
    x0, y0, x1, y1 = (float(v) for v in area)
    box = (min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1))
    group = RobotGroup(kind=kind, count=int(count), area=box)
    with_group = scenario.with_(robots=scenario.robots + (group,))
    expanded = expand_robots(with_group)          # raises when the area is too small
    if as_group:
        return with_group
    placed = expanded[-group.count:]              # the new group is the last entry, so its robots come last
    ids = next_ids(robot_ids_in_use(scenario), "r", len(placed))
    robots = tuple(RobotSpec(id=rid, position=r.position, heading=group.heading) for rid, r in zip(ids, placed))
    return scenario.with_(robots=scenario.robots + robots)


def add_target(scenario: Scenario, x: float, y: float, radius: float = 1.0) -> Scenario:
    target = Target(id=next_ids([t.id for t in scenario.targets], "t")[0], position=(float(x), float(y)),
                    radius=float(radius))
    return scenario.with_(targets=scenario.targets + (target,))


def _moved(item, dx: float, dy: float):
    if isinstance(item, (RobotSpec, Target)):
        return replace(item, position=(item.position[0] + dx, item.position[1] + dy))
    if isinstance(item, RobotGroup):
        x0, y0, x1, y1 = item.area
        return replace(item, area=(x0 + dx, y0 + dy, x1 + dx, y1 + dy))
    return translated(item, dx, dy)


def move(scenario: Scenario, keys, dx: float, dy: float) -> Scenario:
    """Every entry named by ``keys`` moved by (dx, dy) [m]."""
    changes = {}
    for kind in KINDS:
        indices = {i for k, i in keys if k == kind}
        if indices:
            items = entries(scenario, kind)
            changes[_field_of(kind)] = tuple(_moved(e, dx, dy) if i in indices else e for i, e in enumerate(items))
    return scenario.with_(**changes)


def delete(scenario: Scenario, keys) -> Scenario:
    """The scenario without the entries named by ``keys``; robots aimed at a deleted target go to the nearest."""
    changes = {}
    for kind in KINDS:
        indices = {i for k, i in keys if k == kind}
        if indices:
            changes[_field_of(kind)] = tuple(e for i, e in enumerate(entries(scenario, kind)) if i not in indices)
    result = scenario.with_(**changes)
    gone = {t.id for t in scenario.targets} - {t.id for t in result.targets}
    if gone:
        result = result.with_(robots=tuple(replace(r, target=None) if r.target in gone else r
                                           for r in result.robots))
    return result


def replace_entry(scenario: Scenario, key: Key, value) -> Scenario:
    kind, index = key
    items = list(entries(scenario, kind))
    items[index] = value
    return scenario.with_(**{_field_of(kind): tuple(items)})


def assign_target(scenario: Scenario, robot_indices, target_id: str | None) -> Scenario:
    """The robot entries at ``robot_indices`` aimed at ``target_id`` (None: the nearest target at start)."""
    if target_id is not None and target_id not in {t.id for t in scenario.targets}:
        raise ScenarioError(f"expected one of the target ids {[t.id for t in scenario.targets]}, got {target_id!r}")
    chosen = set(robot_indices)
    return scenario.with_(robots=tuple(replace(r, target=target_id) if i in chosen else r
                                       for i, r in enumerate(scenario.robots)))

