"""Semantic validation of a scenario that has the right keys and types: shapes, ids, references and placement.

Each check names the entry at fault by its path, so the message lands on the line the user has to change. When two
entries clash (duplicate ids, overlapping robots), the later one in the file is reported and the earlier one named.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import NamedTuple

import numpy as np
import shapely
from shapely.geometry import box

from robpath.errors import ScenarioError
from robpath.io.schema import did_you_mean
from robpath.io.yamlnodes import LineMap, Source, child_path, describe, item_path
from robpath.model import RobotGroup, RobotSpec, Scenario
from robpath.model.placement import room_refusal
from robpath.model.shapes import obstacle_region

MAX_GROUP_COUNT = 1_000_000    # robots in one group; beyond this, placement alone would exhaust memory
# Grid placement refines its grid until the robots fit or the cells get smaller than a robot; for tiny (or zero)
# radii in a crowded area that grid would exhaust memory, so it is refused beforehand above this many cells.
MAX_GRID_CELLS = 4_000_000


def check_scenario(scenario: Scenario, src: Source | None = None,
                   known_techniques: Iterable[str] | None = None) -> None:
    """Raise ScenarioError for the first thing in ``scenario`` that the format refuses; return None if it is valid.

    src : where the scenario was read from, for lines in messages; None for a scenario made in memory (an editor's),
    whose messages then name only the path.
    """
    if src is None:
        src = Source("", LineMap())
    # only a technique the file names is checked: the default one is the program's business, not the file's
    if known_techniques is not None and ("technique" in src.lines.keys or not src.filename):
        _check_technique(scenario.technique, tuple(known_techniques), src)
    regions = _check_obstacles(scenario, src)
    tree = shapely.STRtree(regions)
    _check_targets(scenario, src, tree)
    _check_robots(scenario, src, tree)
    if any(o.type == "map" for o in scenario.obstacles):
        from robpath.io.maps import check_maps  # the raster side: SciPy only for scenarios with maps
        check_maps(scenario, src)


def _check_technique(technique: str, known: Sequence[str], src: Source) -> None:
    if technique not in known:
        raise src.error("technique", f"expected a known technique ({' | '.join(known)}), got {technique!r}"
                                     f"{did_you_mean(technique, known)}")


def _id_path(entry_path: str, src: Source) -> str:
    """Where an entry's id is written; for a defaulted id, the entry itself."""
    return entry_path if entry_path in src.defaulted_ids else child_path(entry_path, "id")


def _duplicate_message(kind: str, ident: str, first_path: str, later_path: str, src: Source) -> str:
    chosen = " (chosen by default, as the entry has no 'id')" if later_path in src.defaulted_ids else ""
    return f"expected a unique {kind} id, got {ident!r}{chosen} again, first used by {first_path}"


def _check_obstacles(scenario: Scenario, src: Source) -> list:
    seen: dict[str, str] = {}
    regions = []
    for index, obstacle in enumerate(scenario.obstacles):
        path = item_path("obstacles", index)
        problem = obstacle.problem()       # each kind's own checks (a polygon's crossing edges, ...)
        if problem is not None:
            raise src.error(child_path(path, problem.key), problem.message)
        regions.append(obstacle_region(obstacle))
        if obstacle.id in seen:
            raise src.error(_id_path(path, src),
                            _duplicate_message("obstacle", obstacle.id, seen[obstacle.id], path, src))
        seen[obstacle.id] = path
    return regions


def _first_repeat(ids: list[str]) -> tuple[int, int] | None:
    """(its index, the index of its first use) of the first id in ``ids`` that is used before, or None."""
    if len(set(ids)) == len(ids):
        return None                 # every id once: the common case, found in one C loop
    first: dict[str, int] = {}
    for index, ident in enumerate(ids):
        if first.setdefault(ident, index) != index:
            break
    return index, first[ident]


def _obstacle_name(scenario: Scenario, index: int) -> str:
    return f"obstacle {scenario.obstacles[index].id!r} (obstacles[{index}])"


def _check_targets(scenario: Scenario, src: Source, tree: shapely.STRtree) -> None:
    targets = scenario.targets
    if not targets:
        return
    width, height = scenario.world.width, scenario.world.height
    # Each check runs over all targets at once; the first target with a problem is reported, with its first
    # problem in this order: a repeated id, a position outside the world, a position inside an obstacle.
    problems: list[tuple[int, int]] = []          # (target index, problem)
    repeated = _first_repeat([t.id for t in targets])
    if repeated:
        problems.append((repeated[0], 0))
    xy = np.array([t.position for t in targets], dtype=float).reshape(-1, 2)
    x, y = xy[:, 0], xy[:, 1]
    outside = np.flatnonzero(~((0 <= x) & (x <= width) & (0 <= y) & (y <= height)))
    if len(outside):
        problems.append((int(outside[0]), 1))
    target_index, obstacle_index = tree.query(shapely.points(xy), predicate="intersects")
    if len(target_index):
        problems.append((int(target_index.min()), 2))
    if not problems:
        return
    index, problem = min(problems)
    path, target = item_path("targets", index), targets[index]
    if problem == 0:
        first = item_path("targets", repeated[1])
        raise src.error(_id_path(path, src), _duplicate_message("target", target.id, first, path, src))
    if problem == 1:
        raise src.error(child_path(path, "position"),
                        f"expected a position inside the world (x in [0, {width:g}], y in [0, {height:g}]), "
                        f"got {describe(list(target.position))}")
    inside = int(obstacle_index[target_index == index].min())
    raise src.error(child_path(path, "position"),
                    f"expected a target outside every obstacle, got a position inside "
                    f"{_obstacle_name(scenario, inside)}")


def _check_robots(scenario: Scenario, src: Source, tree: shapely.STRtree) -> None:
    robots = scenario.robots
    target_ids = [t.id for t in scenario.targets]
    known_targets = set(target_ids)
    # Each check runs over all entries at once (a file may hold 100,000 robots); the first entry with a problem is
    # reported, with its first problem in this order: an unknown target, too many robots in a group, a repeated
    # id, a position outside the world.
    problems: list[tuple[int, int]] = []          # (entry index, problem)
    unknown = {entry.target for entry in robots} - known_targets - {None}
    if unknown:
        problems.append((next(i for i, entry in enumerate(robots) if entry.target in unknown), 0))
    for index, entry in enumerate(robots):
        if isinstance(entry, RobotGroup) and entry.count > MAX_GROUP_COUNT:
            problems.append((index, 1))
            break
    specs = [(i, e) for i, e in enumerate(robots) if isinstance(e, RobotSpec)]
    repeated = _first_repeat([robot.id for _, robot in specs])
    first_use = None                              # the entry that first has the repeated id
    if repeated:
        problems.append((specs[repeated[0]][0], 2))
        first_use = specs[repeated[1]][0]
    default = scenario.robot_defaults.radius
    placed = _Placed.of([r for _, r in specs], [default if r.radius is None else r.radius for _, r in specs],
                        np.array([i for i, _ in specs], dtype=int))
    (x, y), radii = placed.xy.T, placed.radii
    width, height = scenario.world.width, scenario.world.height
    outside = np.flatnonzero(~((radii <= x) & (x <= width - radii) & (radii <= y) & (y <= height - radii)))
    if len(outside):
        problems.append((int(placed.owners[outside[0]]), 3))
    if problems:
        _refuse_robot(scenario, *min(problems), target_ids, first_use, src)
    if specs:
        _check_clear_of_obstacles(scenario, specs, placed, tree, src)
    if len(specs) < len(robots):
        placed = _expanded(scenario, src)
        _check_generated_ids(scenario, placed, src)      # explicit ids alone were checked above
    _check_robot_overlaps(scenario, placed, src)


def _refuse_robot(scenario: Scenario, index: int, problem: int, target_ids: list[str], first_use: int | None,
                  src: Source) -> None:
    """Raise the error of ``_check_robots``'s ``problem`` at entry ``index``; first_use : for a repeated id, the
    entry that has it first."""
    path, entry = item_path("robots", index), scenario.robots[index]
    if problem == 0:
        known = f"one of {', '.join(map(repr, target_ids))}" if target_ids else "none: the file has no targets"
        raise src.error(child_path(path, "target"), f"expected a target id ({known}), got {entry.target!r}"
                                                     f"{did_you_mean(entry.target, target_ids)}")
    if problem == 1:
        raise src.error(child_path(path, "count"),
                        f"expected at most {MAX_GROUP_COUNT} robots in one group, got {entry.count}")
    if problem == 2:
        first = item_path("robots", first_use)
        raise src.error(child_path(path, "id"), _duplicate_message("robot", entry.id, first, path, src))
    radius = scenario.robot_defaults.radius if entry.radius is None else entry.radius
    width, height = scenario.world.width, scenario.world.height
    x, y = entry.position
    raise src.error(child_path(path, "position"),
                    f"expected a position inside the world for a robot of radius {radius:g} "
                    f"(x in [{radius:g}, {width - radius:g}], y in [{radius:g}, {height - radius:g}]), "
                    f"got {describe([x, y])}")


def _check_clear_of_obstacles(scenario: Scenario, specs: list[tuple[int, RobotSpec]], placed: "_Placed",
                              tree: shapely.STRtree, src: Source) -> None:
    """specs : (entry index, robot) of every explicit robot; placed : their centres and radii."""
    radii = placed.radii
    robot_index, obstacle_index = tree.query(placed.points, predicate="dwithin", distance=radii)
    if len(robot_index) == 0:
        return
    first = int(np.lexsort((obstacle_index, robot_index))[0])
    index, robot = specs[int(robot_index[first])]
    obstacle = _obstacle_name(scenario, int(obstacle_index[first]))
    raise src.error(child_path(item_path("robots", index), "position"),
                    f"expected a robot clear of every obstacle, got robot {robot.id!r} (radius "
                    f"{radii[robot_index[first]]:g}) overlapping {obstacle}")


class _Placed(NamedTuple):
    """Robots' ids, centres and radii (defaults filled in), and the index of the file entry that made each.

    points : the centres as shapely points, made once for all the queries (making them costs more than a query)
    """

    ids: list[str]
    xy: np.ndarray
    radii: np.ndarray
    owners: np.ndarray
    points: np.ndarray

    @classmethod
    def of(cls, robots: Sequence[RobotSpec], radii: Sequence[float], owners: np.ndarray) -> "_Placed":
        xy = np.array([r.position for r in robots], dtype=float).reshape(-1, 2)
        return cls([r.id for r in robots], xy, np.array(radii, dtype=float), owners, shapely.points(xy))


def _expanded(scenario: Scenario, src: Source) -> _Placed:
    """Every robot of a scenario with groups, placed."""
    # placement needs SciPy, whose import costs more than the rest of loading: only when there is a group
    from robpath.model.placement import SPACING_SLACK, expand_robots
    for index, entry in enumerate(scenario.robots):
        if isinstance(entry, RobotGroup) and entry.kind == "grid":
            _check_grid_room(scenario, index, entry, SPACING_SLACK, src)
    try:
        robots = expand_robots(scenario)
    except ScenarioError as err:
        raise src.error(err.path or "robots", err.message, at_key=True) from None
    counts = [e.count if isinstance(e, RobotGroup) else 1 for e in scenario.robots]
    return _Placed.of(robots, [r.radius for r in robots], np.repeat(np.arange(len(scenario.robots)), counts))


def _check_grid_room(scenario: Scenario, index: int, group: RobotGroup, slack: float, src: Source) -> None:
    """Refuse a grid group whose placement would need more than MAX_GRID_CELLS cells to find out it cannot fit.

    slack : placement's minimum cell spacing in robot diameters
    """
    radius = scenario.robot_defaults.radius if group.radius is None else group.radius
    x0, y0, x1, y1 = group.area
    spacing = max(2 * radius * slack, 1e-6)          # the same floor as placement's
    if (x1 - x0) / spacing * (y1 - y0) / spacing <= MAX_GRID_CELLS:
        return                      # even the finest grid placement may try is affordable
    width, height = scenario.world.width, scenario.world.height
    room = box(x0, y0, x1, y1).intersection(box(radius, radius, width - radius, height - radius))
    if scenario.obstacles and not room.is_empty:
        blocked = shapely.union_all([obstacle_region(o) for o in scenario.obstacles])
        room = room.difference(blocked.buffer(radius) if radius > 0 else blocked)
    free = room.area / ((x1 - x0) * (y1 - y0))
    if free == 0 or group.count / free > MAX_GRID_CELLS:
        raise src.error(item_path("robots", index),
                        room_refusal(group, radius, f"found {room.area:.3g} m² of free room in it"),
                        at_key=True)


def _entry_name(owner: int, scenario: Scenario) -> str:
    return f"the group robots[{owner}]" if isinstance(scenario.robots[owner], RobotGroup) else f"robots[{owner}]"


def _check_generated_ids(scenario: Scenario, placed: _Placed, src: Source) -> None:
    seen: dict[str, int] = {}
    for ident, owner in zip(placed.ids, placed.owners.tolist()):
        if ident in seen and seen[ident] != owner:
            first = seen[ident]
            entry = scenario.robots[owner]
            if isinstance(entry, RobotGroup):
                where = child_path(item_path("robots", owner), "id_prefix") if entry.id_prefix is not None \
                    else item_path("robots", owner)
                raise src.error(where, f"expected unique robot ids, got {ident!r} generated by this group "
                                       f"and also used by {_entry_name(first, scenario)}; set another id_prefix")
            raise src.error(child_path(item_path("robots", owner), "id"),
                            f"expected a unique robot id, got {ident!r}, also generated by "
                            f"{_entry_name(first, scenario)}")
        seen.setdefault(ident, owner)


def _check_robot_overlaps(scenario: Scenario, placed: _Placed, src: Source) -> None:
    ids, xy, radii, owners, points = placed
    if len(ids) < 2:
        return
    # candidates within the largest possible reach; then the exact test, where touching counts as overlapping
    # (placement keeps discs strictly apart, and so does this check)
    first, second = shapely.STRtree(points).query(points, predicate="dwithin", distance=radii + radii.max())
    keep = first < second
    first, second = first[keep], second[keep]
    gap = np.hypot(*(xy[first] - xy[second]).T)
    clash = gap <= radii[first] + radii[second]
    if not clash.any():
        return
    first, second, gap = first[clash], second[clash], gap[clash]
    worst = int(np.lexsort((first, second))[0])          # the clash whose later robot comes first in the file
    a, b = int(first[worst]), int(second[worst])
    owner = int(owners[b])
    entry = scenario.robots[owner]
    where = item_path("robots", owner) if isinstance(entry, RobotGroup) else \
        child_path(item_path("robots", owner), "position")
    other = repr(ids[a]) if owners[a] == owner else f"{ids[a]!r} ({_entry_name(int(owners[a]), scenario)})"
    raise src.error(where, f"expected robots apart, got robot {ids[b]!r} overlapping robot {other}: centres "
                           f"{gap[worst]:.3g} m apart, radii {radii[a]:g} + {radii[b]:g}")
