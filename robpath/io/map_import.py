"""``robpath import``: a scenario around a map file, with a MovingAI scenario's agents as robots and targets.

The world is the map's extent with the map's bottom-left corner at the origin; the scenario refers to the map
by a path relative to the scenario file. Field parameters suit a map: the influence distance ρ0 is MAP_RHO0 (or
less, for a fine map), and the modified repulsion's length scale L_g is the world's diagonal, so its target
factor (ρ_g / L_g)^n stays at most 1 anywhere and the repulsion stays a local affair even far from the target.
"""

from __future__ import annotations

import math
import os

from robpath.errors import RobpathError
from robpath.io.occupancy import load_map, read_movingai_scen
from robpath.model import FieldParams, MapObstacle, RobotDefaults, RobotSpec, Scenario, Target, World

DEFAULT_RADIUS = 0.3        # [m] robot radius unless --robot-radius says otherwise
MAP_RHO0 = 0.5              # [m] obstacle influence distance in an imported map
TARGET_SHARE = 0.1          # a target's radius as a share of a cell: a robot parked anywhere in it keeps clear of
                            # robots arriving at the next cell (a MovingAI goal is one cell)
MIN_TARGET_RADIUS = 0.05    # [m]
IMPORT_TECHNIQUE = "wavefront"


def import_map(map_path: str, out_path: str, scen: str | None = None, agents: int | None = None,
               cell_size: float | None = None, robot_radius: float | None = None,
               unknown: str = "occupied") -> Scenario:
    """The scenario ``robpath import`` writes to ``out_path`` (not yet written: see ``save_scenario``)."""
    if agents is not None and scen is None:
        raise RobpathError("--agents: expected --scen FILE too (the agents come from a MovingAI .scen file)")
    if agents is not None and agents < 1:
        raise RobpathError(f"--agents: expected a positive number, got {agents}")
    if cell_size is not None and not (math.isfinite(cell_size) and cell_size > 0):
        raise RobpathError(f"--cell-size: expected a number > 0 [m], got {cell_size:g}")
    radius = DEFAULT_RADIUS if robot_radius is None else robot_radius
    if not (math.isfinite(radius) and radius >= 0):
        raise RobpathError(f"--robot-radius: expected a number >= 0 [m], got {radius:g}")
    is_movingai = map_path.lower().endswith(".map")
    if is_movingai and cell_size is None:
        cell_size = 1.0                      # MovingAI cells have no size of their own: one metre by default
    grid = load_map(map_path, cell_size, unknown)
    width, height = grid.size
    folder = os.path.dirname(os.path.abspath(out_path))
    file = os.path.relpath(os.path.abspath(map_path), folder).replace(os.sep, "/")
    obstacle = MapObstacle(id="map", file=file, cell_size=cell_size if (is_movingai or cell_size) else None,
                           unknown=unknown, grid=grid)
    robots: list[RobotSpec] = []
    targets: list[Target] = []
    if scen is not None:
        c = grid.cell_size
        target_radius = max(TARGET_SHARE * c, MIN_TARGET_RADIUS)
        for k, entry in enumerate(read_movingai_scen(scen, grid, agents), start=1):
            (sx, sy), (gx, gy) = entry.start, entry.goal
            start = ((sx + 0.5) * c, (grid.rows - 1 - sy + 0.5) * c)
            goal = ((gx + 0.5) * c, (grid.rows - 1 - gy + 0.5) * c)
            robots.append(RobotSpec(id=f"a{k}", position=start, target=f"g{k}"))
            targets.append(Target(id=f"g{k}", position=goal, radius=target_radius))
    rho0 = min(MAP_RHO0, max(2 * radius, 4 * grid.cell_size))
    name = os.path.splitext(os.path.basename(map_path))[0]
    return Scenario(
        world=World(width=width, height=height, walls=True), name=name,
        description=f"Imported from {os.path.basename(map_path)}"
                    + (f" with {len(robots)} agents of {os.path.basename(scen)}" if scen else ""),
        technique=IMPORT_TECHNIQUE,
        field=FieldParams(rho0=rho0, length_scale=round(math.hypot(width, height), 3)),
        robot_defaults=RobotDefaults(radius=radius),
        obstacles=(obstacle,), robots=tuple(robots), targets=tuple(targets))


def write_import(scenario: Scenario, out_path: str) -> None:
    """Check the imported scenario as ``robpath run`` will read it, then write it atomically."""
    from robpath.engine.techniques import technique_names
    from robpath.io import dump_scenario, parse_scenario, save_scenario

    parse_scenario(dump_scenario(scenario), os.fspath(out_path), known_techniques=technique_names())
    save_scenario(scenario, out_path)
