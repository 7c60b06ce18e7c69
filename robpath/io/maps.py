"""Map obstacles in scenarios: finding and loading their files, moving their paths along when a scenario is saved
elsewhere, and the raster side of the checks (targets and robots clear of occupied cells)."""

from __future__ import annotations

import os
from dataclasses import replace

import numpy as np

from robpath.errors import ScenarioError
from robpath.io.occupancy import OccupancyGrid, load_map
from robpath.model.obstacles import MapObstacle


def resolve(file: str, scenario_file: str | None) -> str:
    """The map's path: ``file`` as it is when absolute, else relative to the scenario's folder (or the current
    folder for a scenario that is no file)."""
    if os.path.isabs(file):
        return file
    if scenario_file and not scenario_file.startswith("<"):
        return os.path.join(os.path.dirname(os.path.abspath(scenario_file)), file)
    return os.path.abspath(file)


def with_grid(obstacle: MapObstacle, scenario_file: str | None) -> MapObstacle:
    """The map obstacle with its grid loaded (ScenarioError naming the map file when it cannot be read)."""
    grid = load_map(resolve(obstacle.file, scenario_file), obstacle.cell_size, obstacle.unknown)
    return replace(obstacle, grid=grid)


def map_grid(obstacle: MapObstacle) -> OccupancyGrid:
    """The obstacle's grid: the one loaded with it, or read now from ``file`` (relative to the current folder)."""
    if obstacle.grid is not None:
        return obstacle.grid
    return load_map(resolve(obstacle.file, None), obstacle.cell_size, obstacle.unknown)


def relocate_maps(scenario, scenario_path: str | os.PathLike):
    """The scenario with every map's ``file`` written relative to the folder of ``scenario_path``, so that a
    scenario saved in another folder still finds its maps. Maps without a loaded grid are left as they are."""
    folder = os.path.dirname(os.path.abspath(os.fspath(scenario_path)))
    changed = False
    obstacles = []
    for obstacle in scenario.obstacles:
        if isinstance(obstacle, MapObstacle) and obstacle.grid is not None and obstacle.grid.source:
            source = obstacle.grid.source
            try:
                file = os.path.relpath(source, folder)
            except ValueError:          # another drive (Windows): keep it absolute
                file = source
            if file != obstacle.file:
                obstacle = replace(obstacle, file=file.replace(os.sep, "/"))
                changed = True
        obstacles.append(obstacle)
    return scenario.with_(obstacles=tuple(obstacles)) if changed else scenario


def map_obstacles(scenario) -> list[tuple[int, MapObstacle]]:
    return [(k, o) for k, o in enumerate(scenario.obstacles) if isinstance(o, MapObstacle)]


def blocked_by_maps(scenario, xy: np.ndarray, radius) -> np.ndarray:
    """(P, 2) centres, radius (P,) or scalar [m] → (P,) the index of the first map each disc touches, or −1.

    Touching counts, as for shapes: a disc is clear when its distance to every occupied cell exceeds its radius.
    """
    from robpath.engine.raster import RasterObstacle

    xy = np.asarray(xy, float).reshape(-1, 2)
    radius = np.broadcast_to(np.asarray(radius, float), (len(xy),))
    hit = np.full(len(xy), -1, np.intp)
    for k, obstacle in reversed(map_obstacles(scenario)):
        raster = RasterObstacle.of(obstacle)
        reach = radius + 1e-9
        rows, dist, _, _ = raster.query(xy, reach, float(radius.max(initial=0.0)) + raster.cell)
        touch = rows[dist <= radius[rows]]
        hit[touch] = k
    return hit


def check_maps(scenario, src) -> None:
    """A map does not move, and every target and explicit robot lies clear of every map's occupied cells."""
    from robpath.io.yamlnodes import child_path, item_path
    from robpath.model import RobotSpec

    maps = map_obstacles(scenario)
    if not maps:
        return
    for k, obstacle in maps:
        if obstacle.motion is not None:
            raise src.error(child_path(item_path("obstacles", k), "motion"), "expected a map without motion: "
                                                                             "a map does not move")
    if scenario.targets:
        xy = np.array([t.position for t in scenario.targets], float)
        hit = blocked_by_maps(scenario, xy, 0.0)
        if (hit >= 0).any():
            i = int(np.flatnonzero(hit >= 0)[0])
            raise src.error(child_path(item_path("targets", i), "position"),
                            f"expected a target on a free cell, got {list(xy[i])} on an occupied cell of map "
                            f"{scenario.obstacles[hit[i]].id!r} (obstacles[{hit[i]}])")
    specs = [(i, r) for i, r in enumerate(scenario.robots) if isinstance(r, RobotSpec)]
    if specs:
        default = scenario.robot_defaults.radius
        xy = np.array([r.position for _, r in specs], float)
        radii = np.array([default if r.radius is None else r.radius for _, r in specs], float)
        hit = blocked_by_maps(scenario, xy, radii)
        if (hit >= 0).any():
            j = int(np.flatnonzero(hit >= 0)[0])
            index, robot = specs[j]
            raise src.error(child_path(item_path("robots", index), "position"),
                            f"expected a robot clear of every obstacle, got robot {robot.id!r} (radius "
                            f"{radii[j]:g}) on or touching an occupied cell of map "
                            f"{scenario.obstacles[hit[j]].id!r} (obstacles[{hit[j]}])")


def clear_of_maps(scenario, xy: np.ndarray, radius) -> np.ndarray:
    """(P,) bool: which discs keep clear of every map (for placing groups)."""
    if not map_obstacles(scenario) or len(xy) == 0:
        return np.ones(len(xy), bool)
    return blocked_by_maps(scenario, xy, radius) < 0


def read_map_obstacle(obstacle: MapObstacle, path: str, src) -> MapObstacle:
    """The loader's step for a map entry: load its grid, or refuse the entry with the map file's own message."""
    from robpath.io.yamlnodes import child_path

    try:
        return with_grid(obstacle, src.filename)
    except ScenarioError as err:
        raise src.error(child_path(path, "file"), str(err)) from None
