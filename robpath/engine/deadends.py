"""Seeded random U-shaped dead ends, and the shortest collision-free path length to compare a run against.

``dead_end(seed)`` builds one scene: a U obstacle with a random cavity width and depth, a random bar thickness
and rotation, one robot starting inside the cavity and its target behind the back wall, with a fixed step budget.
With the field alone the robot comes to rest inside the cavity (``docs/model.md`` §4.5, "How escape is
measured"). ``shortest_path_length`` is the length of the shortest path for a disc robot (a visibility graph over
the obstacles grown by the robot radius), the yardstick for the path-length ratios the benchmark reports.

Units: metres, degrees in the scenario (as in the file format).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import shapely
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from shapely.geometry import LineString, Point, box

from robpath.model.entities import RobotSpec, Target
from robpath.model.obstacles import UObstacle
from robpath.model.params import ConflictParams, SimParams, World
from robpath.model.scenario import Scenario
from robpath.model.shapes import obstacle_region

WORLD_SIZE = 40.0               # [m] square world; the dead end sits in the middle, far from the border walls
CAVITY_WIDTH = (2.5, 5.0)       # [m] inner width of the U (wall to wall)
CAVITY_DEPTH = (2.5, 5.0)       # [m] inner depth of the U (mouth to back wall)
THICKNESS = (0.3, 0.6)          # [m] bar thickness
TARGET_GAP = (1.5, 4.0)         # [m] from the outer face of the back wall to the target
TARGET_RADIUS = 0.5             # [m] arrival radius
STEP_BUDGET = 4000              # steps of Δt = 0.05 s: 200 s, several times the escape route at 1 m/s
PATH_CLEARANCE = 0.02           # [m] extra growth of the obstacles for the shortest path, so it keeps off contact


@dataclass(frozen=True)
class DeadEnd:
    """One generated scene: the scenario and the numbers it was drawn from (lengths [m], angle [deg])."""

    scenario: Scenario
    seed: int
    cavity_width: float
    cavity_depth: float
    thickness: float
    angle: float
    max_steps: int


def dead_end(seed: int, technique: str = "modified-escape", max_steps: int = STEP_BUDGET) -> DeadEnd:
    """A random U-shaped dead end drawn from ``seed`` (the same seed gives the same scene).

    The U opens away from the target: the robot starts in the inner half of the cavity, off-centre and with a
    random heading, and the target lies behind the back wall, within the U's width, so the straight line to it
    crosses the back wall. The scenario's ``sim.seed`` is the scene seed, so escape coin flips are seeded too.
    """
    rng = np.random.default_rng([seed, 0x0DE4D])
    width = float(rng.uniform(*CAVITY_WIDTH))
    depth = float(rng.uniform(*CAVITY_DEPTH))
    t = float(rng.uniform(*THICKNESS))
    angle = float(rng.uniform(0.0, 360.0))
    radius = 0.25
    # local frame of the U at angle 0: open toward +y, the back bar along y ∈ [y0, y0 + t]
    outer_w, outer_h = width + 2 * t, depth + t
    y0 = -outer_h / 2
    inner_half = width / 2 - radius - 0.3
    start_local = (rng.uniform(-0.5, 0.5) * inner_half, y0 + t + rng.uniform(0.2, 0.6) * depth)
    gap = float(rng.uniform(*TARGET_GAP))
    target_local = (rng.uniform(-0.3, 0.3) * width, y0 - gap)
    centre = np.array([WORLD_SIZE / 2, WORLD_SIZE / 2])
    c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))

    def to_world(p) -> tuple[float, float]:
        x, y = p
        return (float(centre[0] + c * x - s * y), float(centre[1] + s * x + c * y))

    u = UObstacle(id="u1", center=to_world((0.0, 0.0)), size=(outer_w, outer_h), thickness=t, angle=angle)
    scenario = Scenario(
        world=World(WORLD_SIZE, WORLD_SIZE),
        name=f"dead end {seed}",
        technique=technique,
        sim=SimParams(max_steps=max_steps, seed=int(seed)),
        conflicts=ConflictParams(enabled=False),
        obstacles=(u,),
        robots=(RobotSpec("r1", to_world(start_local), heading=float(rng.uniform(0.0, 360.0)), target="t1"),),
        targets=(Target("t1", to_world(target_local), radius=TARGET_RADIUS),),
    )
    return DeadEnd(scenario, int(seed), width, depth, t, angle, max_steps)


def shortest_path_length(scenario: Scenario, start, goal, radius: float, goal_radius: float = 0.0) -> float:
    """Length [m] of the shortest path of a disc of ``radius`` [m] from ``start`` to within ``goal_radius`` of
    ``goal`` (both (x, y) [m]) among the scenario's static obstacles and inside its world.

    The obstacles are grown by the radius with mitred corners, so the exact shortest path runs along straight
    lines between their corners (a visibility graph, solved with Dijkstra); the mitre makes it an upper bound
    by at most a few centimetres per corner against a round-cornered growth. Returns inf when no path exists.
    """
    grow = radius + PATH_CLEARANCE
    regions = [obstacle_region(o).buffer(grow, join_style="mitre", mitre_limit=2.0) for o in scenario.obstacles]
    blocked = shapely.union_all(regions) if regions else shapely.Polygon()
    w, h = scenario.world.width, scenario.world.height
    free_box = box(grow, grow, w - grow, h - grow) if scenario.world.walls else box(-1e9, -1e9, 1e9, 1e9)
    free = free_box.difference(blocked)
    polys = list(free.geoms) if hasattr(free, "geoms") else [free]
    corners = [np.asarray(ring.coords)[:-1] for p in polys
               for ring in (p.exterior, *p.interiors)]
    points = np.vstack([np.asarray(start, float)[None], np.asarray(goal, float)[None], *corners])
    n = len(points)
    i, j = np.triu_indices(n, k=1)
    lines = shapely.linestrings(np.stack([points[i], points[j]], axis=1))
    # a segment is usable when it stays in the closed free region (it may run along its boundary)
    usable = shapely.covers(free.buffer(1e-7), lines)
    length = np.hypot(*(points[i] - points[j]).T)
    # the target is an arrival disc: any free point within goal_radius of it ends the path
    weights = csr_matrix((length[usable], (i[usable], j[usable])), shape=(n, n))
    dist = dijkstra(weights, directed=False, indices=0)
    if goal_radius <= 0:
        return float(dist[1])
    reach_goal = np.hypot(*(points - np.asarray(goal, float)).T)
    to_disc = np.maximum(reach_goal - goal_radius, 0.0)
    direct = shapely.covers(free.buffer(1e-7), [LineString([p, goal]) if not np.allclose(p, goal) else Point(p)
                                                for p in points])
    total = np.where(direct, dist + to_disc, np.inf)
    return float(np.min(total))


def packed(scenes: list[DeadEnd], technique: str, spacing: float = WORLD_SIZE) -> Scenario:
    """Many scenes side by side in one world, one robot each, to run them in one vectorised simulation.

    Scene k is translated to its own ``spacing`` × ``spacing`` cell; its robot is ``s<k>`` and its target
    ``t<k>``. The cells are far apart compared with the sensor range, so the robots never sense each other or
    another cell's obstacles; only the scene's own border walls are missing (they are ≥ 10 m from any dead end).
    Robot k of the packed simulation is scene k.
    """
    from robpath.model.obstacles import translated

    cols = max(1, math.ceil(math.sqrt(len(scenes))))
    rows = max(1, math.ceil(len(scenes) / cols))
    obstacles, robots, targets = [], [], []
    for k, scene in enumerate(scenes):
        dx, dy = (k % cols) * spacing, (k // cols) * spacing
        sc = scene.scenario
        for o in sc.obstacles:
            obstacles.append(replace(translated(o, dx, dy), id=f"s{k}-{o.id}"))
        (r,), (t,) = sc.robots, sc.targets
        robots.append(replace(r, id=f"s{k}", position=(r.position[0] + dx, r.position[1] + dy), target=f"t{k}"))
        targets.append(replace(t, id=f"t{k}", position=(t.position[0] + dx, t.position[1] + dy)))
    first = scenes[0].scenario
    return first.with_(world=World(cols * spacing, rows * spacing), name=f"{len(scenes)} dead ends",
                       technique=technique, obstacles=tuple(obstacles), robots=tuple(robots),
                       targets=tuple(targets))
