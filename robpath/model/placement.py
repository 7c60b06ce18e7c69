"""Turn a scenario's robot entries into concrete robots: groups expanded, defaults filled, targets assigned."""

from __future__ import annotations

import math

import numpy as np

from robpath.errors import ScenarioError
from robpath.model.entities import RobotGroup, RobotSpec
from robpath.model.scenario import Scenario
from robpath.model.shapes import clear_discs, obstacle_region

RANDOM_BATCH = 4096          # candidates drawn per round of dart throwing
RANDOM_MAX_ROUNDS = 200      # rounds of dart throwing at most
RANDOM_IDLE_ROUNDS = 3       # rounds in a row that place nothing: the area is full, "cannot fit"
GRID_MAX_CELLS = 64          # cells per robot at most while refining a grid around obstacles
SPACING_SLACK = 1.05         # grid cells are at least this many diameters apart


def expand_robots(scenario: Scenario) -> tuple[RobotSpec, ...]:
    """Every robot of the scenario, in file order, with every parameter set (no ``None``) and a target id.

    Groups become robots named ``prefix + k``. A robot without a target gets the nearest one (straight-line
    distance at start); without any target in the scenario its target stays None (it stands still).

    Parameters
    ----------
    scenario : Scenario

    Returns
    -------
    tuple of RobotSpec

    Raises
    ------
    ScenarioError
        With the path ``robots[i]``, when a group cannot be placed.

    Examples
    --------
    >>> from robpath.model import RobotGroup, RobotSpec, Scenario, Target, World
    >>> group = RobotGroup(count=3, area=(2.0, 2.0, 8.0, 4.0), kind="grid")
    >>> scenario = Scenario(world=World(10.0, 10.0), robots=(RobotSpec("a", (1.0, 1.0)), group),
    ...                     targets=(Target("t", (9.0, 9.0)),))
    >>> [(r.id, r.position, r.target) for r in expand_robots(scenario)]
    [('a', (1.0, 1.0), 't'), ('g1-1', (3.0, 3.0), 't'), ('g1-2', (5.0, 3.0), 't'), ('g1-3', (7.0, 3.0), 't')]
    """
    regions = [obstacle_region(o) for o in scenario.obstacles]
    placed: list[RobotSpec] = []
    # explicit robots are where the file says, so every group keeps clear of all of them, wherever they are listed
    explicit = [_with_defaults(e, scenario) for e in scenario.robots if isinstance(e, RobotSpec)]
    taken_xy: list[np.ndarray] = [np.asarray(r.position, dtype=float) for r in explicit]
    taken_r: list[float] = [r.radius for r in explicit]
    explicit_iter = iter(explicit)
    group_number = 0
    for index, entry in enumerate(scenario.robots):
        if isinstance(entry, RobotSpec):
            placed.append(next(explicit_iter))
            continue
        group_number += 1
        prefix = entry.id_prefix if entry.id_prefix is not None else f"g{group_number}-"
        template = _with_defaults(RobotSpec(id="", position=(0.0, 0.0), heading=entry.heading, target=entry.target,
                                            radius=entry.radius, max_speed=entry.max_speed,
                                            max_turn_rate=entry.max_turn_rate, sensor_range=entry.sensor_range),
                                  scenario)
        existing = (np.array(taken_xy).reshape(-1, 2), np.array(taken_r))
        if entry.kind == "grid":
            xy = _grid_positions(entry, template.radius, regions, scenario, existing)
        else:
            rng = np.random.default_rng([scenario.sim.seed, index])
            xy = _random_positions(entry, template.radius, regions, scenario, existing, rng)
        if len(xy) < entry.count:
            raise ScenarioError(
                f"expected room for {entry.count} robots of radius {template.radius:g} in area "
                f"{list(entry.area)}, found room for {len(xy)}; enlarge the area or lower the count",
                path=f"robots[{index}]")
        for k, (x, y) in enumerate(xy[: entry.count], start=1):
            placed.append(RobotSpec(id=f"{prefix}{k}", position=(float(x), float(y)), heading=template.heading,
                                    target=template.target, radius=template.radius, max_speed=template.max_speed,
                                    max_turn_rate=template.max_turn_rate, sensor_range=template.sensor_range))
        taken_xy.extend(xy[: entry.count])
        taken_r.extend([template.radius] * entry.count)
    return tuple(_assign_targets(placed, scenario))


def _with_defaults(robot: RobotSpec, scenario: Scenario) -> RobotSpec:
    d = scenario.robot_defaults
    return RobotSpec(
        id=robot.id, position=robot.position, heading=robot.heading, target=robot.target,
        radius=d.radius if robot.radius is None else robot.radius,
        max_speed=d.max_speed if robot.max_speed is None else robot.max_speed,
        max_turn_rate=d.max_turn_rate if robot.max_turn_rate is None else robot.max_turn_rate,
        sensor_range=d.sensor_range if robot.sensor_range is None else robot.sensor_range)


def _assign_targets(robots: list[RobotSpec], scenario: Scenario) -> list[RobotSpec]:
    if not scenario.targets:
        return robots
    unassigned = [i for i, r in enumerate(robots) if r.target is None]
    if not unassigned:
        return robots
    target_xy = np.array([t.position for t in scenario.targets], dtype=float)
    robot_xy = np.array([robots[i].position for i in unassigned], dtype=float)
    nearest = np.argmin(((robot_xy[:, None, :] - target_xy[None, :, :]) ** 2).sum(-1), axis=1)
    out = list(robots)
    for i, t in zip(unassigned, nearest):
        r = out[i]
        out[i] = RobotSpec(r.id, r.position, r.heading, scenario.targets[int(t)].id, r.radius, r.max_speed,
                           r.max_turn_rate, r.sensor_range)
    return out


def _inside_world(xy: np.ndarray, radius: float, scenario: Scenario) -> np.ndarray:
    w, h = scenario.world.width, scenario.world.height
    return ((xy[:, 0] >= radius) & (xy[:, 0] <= w - radius) & (xy[:, 1] >= radius) & (xy[:, 1] <= h - radius))


def _clear_of_robots(xy: np.ndarray, radius: float, existing: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    from scipy.spatial import cKDTree     # only groups need it; plain files validate without SciPy

    ex_xy, ex_r = existing
    if len(ex_xy) == 0 or len(xy) == 0:
        return np.ones(len(xy), dtype=bool)
    tree = cKDTree(ex_xy)
    if ex_r.min() == ex_r.max():
        return tree.query(xy, k=1)[0] > radius + ex_r[0]
    # mixed radii: every placed robot within reach of the largest must be clear by its own radius
    found = cKDTree(xy).sparse_distance_matrix(tree, radius + ex_r.max(), output_type="ndarray")
    hit = found["v"] <= radius + ex_r[found["j"]]
    ok = np.ones(len(xy), dtype=bool)
    ok[found["i"][hit]] = False
    return ok


def _usable(xy, radius, regions, scenario, existing) -> np.ndarray:
    ok = _inside_world(xy, radius, scenario)
    ok[ok] = clear_discs(regions, xy[ok], radius)
    ok[ok] = _clear_of_robots(xy[ok], radius, existing)
    if any(o.type == "map" for o in scenario.obstacles):
        from robpath.io.maps import clear_of_maps     # maps are rasters, not regions
        ok[ok] = clear_of_maps(scenario, xy[ok], radius)
    return ok


def _grid_positions(group: RobotGroup, radius, regions, scenario, existing) -> np.ndarray:
    """Cell centres filled row by row (bottom row first, left to right), skipping cells that overlap anything."""
    x0, y0, x1, y1 = group.area
    w, h = x1 - x0, y1 - y0
    min_spacing = max(2 * radius * SPACING_SLACK, 1e-6)
    cols = max(1, math.ceil(math.sqrt(group.count * w / h)))
    best = np.empty((0, 2))
    while True:
        spacing = w / cols
        if spacing < min_spacing or cols * max(1, math.floor(h / spacing)) > GRID_MAX_CELLS * group.count:
            return best
        rows = max(1, math.floor(h / spacing + 1e-9))
        cx = x0 + (np.arange(cols) + 0.5) * spacing
        cy = y0 + (np.arange(rows) + 0.5) * (h / rows)
        xy = np.stack(np.meshgrid(cx, cy, indexing="xy"), axis=-1).reshape(-1, 2)
        if rows * cols >= group.count:
            xy = xy[_usable(xy, radius, regions, scenario, existing)]
            if len(xy) >= group.count:
                return xy[: group.count]
            best = xy if len(xy) > len(best) else best
        cols += max(1, cols // 8)


def _random_positions(group: RobotGroup, radius, regions, scenario, existing, rng) -> np.ndarray:
    """Dart throwing in rounds: draw a batch, drop darts that overlap anything placed or an earlier dart."""
    from scipy.spatial import cKDTree

    x0, y0, x1, y1 = group.area
    accepted = np.empty((0, 2))
    batch = max(RANDOM_BATCH, 2 * group.count)
    idle = 0
    for _ in range(RANDOM_MAX_ROUNDS):
        need = group.count - len(accepted)
        if need <= 0 or idle >= RANDOM_IDLE_ROUNDS:
            break
        darts = np.column_stack([rng.uniform(x0, x1, batch), rng.uniform(y0, y1, batch)])
        ok = _usable(darts, radius, regions, scenario, existing)
        if len(accepted):
            ok &= cKDTree(accepted).query(darts, k=1)[0] > 2 * radius
        darts = darts[ok]
        if len(darts) > 1 and radius > 0:
            pairs = cKDTree(darts).query_pairs(2 * radius, output_type="ndarray")
            keep = np.ones(len(darts), dtype=bool)
            keep[pairs.max(axis=1)] = False
            darts = darts[keep]
        idle = idle + 1 if len(darts) == 0 else 0
        accepted = np.vstack([accepted, darts[:need]])
    return accepted
