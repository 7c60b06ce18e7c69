"""Generated benchmark worlds: robots about 2 m apart among polygon obstacles, each robot with its own target."""

from __future__ import annotations

import math

import numpy as np

from robpath.model import (
    CircleObstacle,
    ConflictParams,
    PolygonObstacle,
    RectObstacle,
    RobotGroup,
    RobotSpec,
    Scenario,
    SimParams,
    Target,
    World,
)
from robpath.model.shapes import clear_discs, obstacle_region

SPACING = 2.0          # [m] between neighbouring robots at the start
OBSTACLES = 20


def bench_scenario(n_robots: int, seed: int = 0, technique: str = "modified-escape",
                   conflicts: bool = True) -> Scenario:
    """A square world holding n_robots on a 2 m lattice around 20 random convex polygons.

    Targets are the start cells shuffled, so every robot crosses the crowd to a free cell of its own.
    """
    rng = np.random.default_rng(seed)
    cells_needed = int(n_robots * 1.25) + 16        # room for the cells the obstacles cover
    side = math.ceil(math.sqrt(cells_needed)) * SPACING + 2 * SPACING
    obstacles = []
    for k in range(OBSTACLES):
        centre = rng.uniform(0.15 * side, 0.85 * side, 2)
        count = int(rng.integers(4, 8))
        angles = np.sort(rng.uniform(0, 2 * np.pi, count))
        radii = rng.uniform(0.4, 1.0, count) * min(6.0, 0.05 * side)
        pts = centre + np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])
        hull = obstacle_region(PolygonObstacle(points=tuple(map(tuple, pts)))).convex_hull
        coords = tuple((float(x), float(y)) for x, y in list(hull.exterior.coords)[:-1])
        obstacles.append(PolygonObstacle(id=f"o{k + 1}", points=coords))
    axis = np.arange(SPACING, side - SPACING / 2, SPACING)
    cells = np.stack(np.meshgrid(axis, axis), axis=-1).reshape(-1, 2)
    regions = [obstacle_region(o) for o in obstacles]
    cells = cells[clear_discs(regions, cells, 0.6)]
    if len(cells) < n_robots:
        raise ValueError(f"benchmark world too small: {len(cells)} cells for {n_robots} robots")
    start = cells[rng.permutation(len(cells))[:n_robots]]
    goal = start[rng.permutation(n_robots)]
    robots = tuple(RobotSpec(id=f"r{i + 1}", position=(float(x), float(y)), heading=float(rng.uniform(-180, 180)),
                             target=f"t{i + 1}") for i, (x, y) in enumerate(start))
    targets = tuple(Target(id=f"t{i + 1}", position=(float(x), float(y)), radius=0.5) for i, (x, y) in enumerate(goal))
    return Scenario(name=f"benchmark, {n_robots} robots", world=World(side, side, True), technique=technique,
                    sim=SimParams(dt=0.05, max_steps=1000, seed=seed), conflicts=ConflictParams(enabled=conflicts),
                    obstacles=tuple(obstacles), robots=robots, targets=targets)


def crowd_scenario(n_robots: int = 1000, seed: int = 3) -> Scenario:
    """The Petri net's S5 world: n robots placed at random in 80 × 80 m with four obstacles; each takes the
    nearest of nine targets, so the streams converge and cross."""
    obstacles = (CircleObstacle(id="c1", center=(20.0, 20.0), radius=3.0),
                 CircleObstacle(id="c2", center=(60.0, 60.0), radius=3.0),
                 RectObstacle(id="r1", center=(60.0, 20.0), size=(8.0, 2.0)),
                 RectObstacle(id="r2", center=(20.0, 60.0), size=(2.0, 8.0), angle=30.0))
    spots = [(x, y) for x in (10.0, 40.0, 70.0) for y in (10.0, 40.0, 70.0)]
    targets = tuple(Target(f"t{k}", p, radius=2.0) for k, p in enumerate(spots))
    return Scenario(world=World(80.0, 80.0), name=f"S5, {n_robots} robots", sim=SimParams(seed=seed),
                    conflicts=ConflictParams(enabled=True), obstacles=obstacles, targets=targets,
                    robots=(RobotGroup("random", n_robots, (1.0, 1.0, 79.0, 79.0)),))
