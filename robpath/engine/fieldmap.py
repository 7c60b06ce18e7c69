"""The total potential field one robot sees, sampled anywhere: for plots, the GUI overlay and field analysis.

The values come from the engine's own kernels (``fields``, ``ObstacleIndex``) summed the way the simulation sums
them: the attractive term toward the robot's target plus one repulsive term per obstacle (the world's border
walls included when ``world.walls``), each at the clearance ρ = distance − robot radius, with the engine's
ε-clipping and the modified factor (ρ_g / L_g)^n. Unlike a running robot, the field here knows every obstacle
(no sensor range) and leaves other robots out, so it is the landscape that robots descend.

Points where the robot would touch or overlap an obstacle (clearance ≤ 0), and points outside a walled world, are
*blocked*: the potential there is ``u_max`` (or +inf), and ``potential_grid`` marks them NaN for plotting.
Nothing here raises for a point inside an obstacle.

Shapes: G sample points ``(G, 2)`` [m]; potentials ``(G,)`` in the field's own units (½δρ_g² with δ from the
scenario); forces are −∇U, ``(G, 2)`` [U/m]. NumPy and SciPy only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robpath.engine import fields
from robpath.engine.geometry import DTYPE, TINY, build_geometry
from robpath.engine.raster import obstacle_index
from robpath.errors import RobpathError
from robpath.model.scenario import Scenario

REPULSIONS = ("classic", "modified")
CHUNK_POINTS = 65536       # points per kernel call: bounds the (point, segment) candidate arrays to a few 10 MB
MAX_GRID_CELLS = 4_000_000  # a grid larger than 2000 × 2000 is refused: it is a typo, not a plot
STALL_STEP = 1e-9          # [m] a descent step shorter than this has come to rest at a critical point


# ----------------------------------------------------------------------------------------------- viewpoint
@dataclass(frozen=True)
class Viewpoint:
    """Whose field is drawn: a robot's target, radius and start, or a bare target with a mass point.

    robot_id : the robot's id, or None for "a mass point aimed at target_id"
    target_id : the target's id; target_xy : (2,) its position [m]
    radius : the robot's radius [m] (0 for a mass point); start_xy : (2,) the robot's start [m], or None
    """

    robot_id: str | None
    target_id: str
    target_xy: tuple[float, float]
    radius: float
    start_xy: tuple[float, float] | None


def viewpoint(scenario: Scenario, robot_id: str | None = None) -> Viewpoint:
    """The robot whose field is drawn: ``robot_id``, or by default the first robot, or else the first target.

    Raises RobpathError when the scenario has no target (there is no attractive term to draw) or when
    ``robot_id`` names no robot, or when that robot has no target.
    """
    from robpath.model.placement import expand_robots

    if not scenario.targets:
        raise RobpathError("expected a scenario with at least one target (the field is the potential toward a "
                           "target), got none; add a target to the scenario")
    robots = expand_robots(scenario)
    if robot_id is None:
        if not robots:
            t = scenario.targets[0]
            return Viewpoint(None, t.id, _pair(t.position), 0.0, None)
        robot = robots[0]
    else:
        found = [r for r in robots if r.id == robot_id]
        if not found:
            ids = [r.id for r in robots]
            listed = ", ".join(ids[:10]) + (f", ... ({len(ids)} robots)" if len(ids) > 10 else "")
            raise RobpathError(f"--robot: expected the id of a robot in the scenario ({listed or 'it has none'}), "
                               f"got {robot_id!r}")
        robot = found[0]
    if robot.target is None:
        raise RobpathError(f"robot {robot.id!r} has no target, so it feels no field; give it a target")
    t = scenario.target_by_id(robot.target)
    return Viewpoint(robot.id, t.id, _pair(t.position), float(robot.radius), _pair(robot.position))


def _pair(p) -> tuple[float, float]:
    return (float(p[0]), float(p[1]))


def check_repulsion(technique_repulsion: str) -> str:
    """"classic" or "modified"; a technique name (e.g. "modified-escape") is taken as its repulsion.

    Raises RobpathError listing the valid choices for anything else.
    """
    if technique_repulsion in REPULSIONS:
        return technique_repulsion
    from robpath.engine.techniques import make_technique
    try:
        return make_technique(technique_repulsion).repulsion
    except RobpathError:
        raise RobpathError(f"expected a repulsion, one of {', '.join(REPULSIONS)} (or a technique name), "
                           f"got {technique_repulsion!r}") from None


# ------------------------------------------------------------------------------------------------ the map
@dataclass
class FieldSample:
    """The field at G points.

    potential : (G,) total U, +inf where blocked; force : (G, 2) −∇U, the force the engine would apply (finite
    everywhere: inside an obstacle it is the ε-clipped push toward the way out); blocked : (G,) bool;
    clearance : (G,) smallest clearance to any obstacle [m] (inf when none is within ρ0 + radius)
    """

    potential: np.ndarray
    force: np.ndarray
    blocked: np.ndarray
    clearance: np.ndarray


class FieldMap:
    """The total field one robot sees in a scenario; build once, sample many times.

    scenario : the scenario (its obstacles, world and ``field`` parameters are used)
    technique_repulsion : "classic" or "modified" (or a technique name)
    robot_radius : [m], the robot's radius (0: the paper's mass point)
    target_xy : (2,) the robot's target [m]; None takes the default viewpoint's target (see ``viewpoint``)
    """

    def __init__(self, scenario: Scenario, technique_repulsion: str, robot_radius: float = 0.0,
                 target_xy=None):
        self.scenario = scenario
        self.repulsion = check_repulsion(technique_repulsion)
        self.radius = float(robot_radius)
        if self.radius < 0 or not np.isfinite(self.radius):
            raise RobpathError(f"expected a robot radius >= 0 [m], got {robot_radius!r}")
        if target_xy is None:
            target_xy = viewpoint(scenario).target_xy
        self.target = np.asarray(target_xy, dtype=DTYPE).reshape(2)
        f = scenario.field
        self.params = f
        self.n_exponent = f.n if self.repulsion == "modified" else None
        self.geometry = build_geometry(scenario.obstacles, scenario.world, f.alpha)
        self.reach = f.rho0 + self.radius + 1e-9
        self.index = obstacle_index(self.geometry, self.reach, self.radius + 1e-6) \
            if self.geometry.n_obstacles else None

    def sample(self, points) -> FieldSample:
        """Potential, force, blocked mask and clearance at points (G, 2) [m]."""
        pts = np.ascontiguousarray(np.asarray(points, dtype=DTYPE).reshape(-1, 2))
        g = len(pts)
        out = FieldSample(np.empty(g), np.empty((g, 2)), np.empty(g, bool), np.empty(g))
        for lo in range(0, g, CHUNK_POINTS):
            hi = min(lo + CHUNK_POINTS, g)
            u, force, blocked, clearance = self._evaluate(pts[lo:hi])
            out.potential[lo:hi], out.force[lo:hi], out.blocked[lo:hi], out.clearance[lo:hi] = \
                u, force, blocked, clearance
        return out

    def potential(self, points, u_max: float | None = None) -> np.ndarray:
        """(G,) total potential at points (G, 2) [m]; capped at ``u_max`` when given; blocked: u_max or +inf."""
        s = self.sample(points)
        u = s.potential
        if u_max is not None:
            u = np.minimum(u, u_max)
        return u

    def force(self, points) -> np.ndarray:
        """(G, 2) total force −∇U at points (G, 2) [m], exactly as the engine computes it."""
        return self.sample(points).force

    def _evaluate(self, pts: np.ndarray):
        f = self.params
        n = len(pts)
        to_goal = self.target[None, :] - pts
        rho_g = np.hypot(to_goal[:, 0], to_goal[:, 1])
        goal_unit = np.divide(to_goal, rho_g[:, None], out=np.zeros_like(to_goal), where=rho_g[:, None] > TINY)
        u = fields.attractive_potential(rho_g, f.delta, f.m)
        force = fields.attractive_force(to_goal, f.delta, f.m)
        blocked = np.zeros(n, bool)
        clearance = np.full(n, np.inf)
        if self.index is not None:
            pairs = self.index.pairs(pts, self.reach)
            clear = pairs.distance - self.radius
            np.minimum.at(clearance, pairs.robot, clear)
            blocked[pairs.robot[clear <= 0]] = True
            use = clear <= f.rho0
            r = pairs.robot[use]
            alpha = self.geometry.alpha[pairs.obstacle[use]]
            u_rep = fields.repulsive_potential(clear[use], f.rho0, alpha, rho_g=rho_g[r], n=self.n_exponent,
                                               length_scale=f.length_scale)
            u = u + np.bincount(r, weights=u_rep, minlength=n)
            force += fields.repulsion_sum(r, clear[use], pairs.normal[use], f.rho0, alpha, n, rho_g=rho_g[r],
                                          goal_unit=goal_unit[r], n=self.n_exponent, length_scale=f.length_scale)
        world = self.scenario.world
        if world.walls:
            blocked |= ((pts[:, 0] < self.radius) | (pts[:, 1] < self.radius)
                        | (pts[:, 0] > world.width - self.radius) | (pts[:, 1] > world.height - self.radius))
        u = np.where(blocked, np.inf, u)
        return u, force, blocked, clearance


def total_potential(points, scenario: Scenario, technique_repulsion: str, robot_radius: float = 0.0,
                    target_xy=None, u_max: float | None = None) -> np.ndarray:
    """Total potential U = U_att + Σ_obstacles U_rep that one robot sees at each point.

    points : (G, 2) [m]; technique_repulsion : "classic" | "modified"; robot_radius : [m];
    target_xy : (2,) [m] or None (the first robot's target, else the first target); u_max : cap, or None.
    Returns (G,): finite where the robot is free; u_max (or +inf without a cap) where it would touch or overlap
    an obstacle or leave a walled world. Never raises for such points.
    """
    return FieldMap(scenario, technique_repulsion, robot_radius, target_xy).potential(points, u_max)


def total_force(points, scenario: Scenario, technique_repulsion: str, robot_radius: float = 0.0,
                target_xy=None) -> np.ndarray:
    """Total force F = −∇U that one robot sees at each point: the vector the engine steers it by.

    points : (G, 2) [m] → (G, 2). Same arguments as ``total_potential``. Finite everywhere (the engine's
    ε-clipping); inside an obstacle it is the clipped push toward the way out plus the attraction.
    """
    return FieldMap(scenario, technique_repulsion, robot_radius, target_xy).force(points)


# ------------------------------------------------------------------------------------------------- grids
def world_bounds(scenario: Scenario) -> tuple[float, float, float, float]:
    """(xmin, ymin, xmax, ymax) of the world [m]."""
    return (0.0, 0.0, float(scenario.world.width), float(scenario.world.height))


def potential_grid(scenario: Scenario, technique_repulsion: str, resolution, bounds=None,
                   robot_radius: float = 0.0, target_xy=None, u_max: float | None = None):
    """The total potential on a regular grid, for contour and surface plots and the GUI's field overlay.

    resolution : int (nx = ny) or (nx, ny), samples per axis, ≥ 2; bounds : (xmin, ymin, xmax, ymax) [m],
    default the world. Returns X, Y, U, each (ny, nx): X[i, j], Y[i, j] the sample point [m] (``meshgrid`` in
    "xy" order, so row i is y), U the potential, capped at ``u_max`` when given, NaN where blocked (inside or
    touching an obstacle, outside a walled world). 400 × 400 takes a fraction of a second.
    """
    nx, ny = _resolution(resolution)
    x0, y0, x1, y1 = world_bounds(scenario) if bounds is None else (float(b) for b in bounds)
    if not (x1 > x0 and y1 > y0):
        raise RobpathError(f"expected bounds (xmin, ymin, xmax, ymax) with xmax > xmin and ymax > ymin, "
                           f"got {tuple(bounds)}")
    X, Y = np.meshgrid(np.linspace(x0, x1, nx), np.linspace(y0, y1, ny), indexing="xy")
    fm = FieldMap(scenario, technique_repulsion, robot_radius, target_xy)
    s = fm.sample(np.column_stack([X.ravel(), Y.ravel()]))
    u = s.potential if u_max is None else np.minimum(s.potential, u_max)
    u = np.where(s.blocked, np.nan, u)
    return X, Y, u.reshape(ny, nx)


def _resolution(resolution) -> tuple[int, int]:
    try:
        nx, ny = (resolution, resolution) if np.isscalar(resolution) else tuple(resolution)
        nx, ny = int(nx), int(ny)
    except (TypeError, ValueError):
        raise RobpathError(f"expected a resolution n or (nx, ny) of integers >= 2, got {resolution!r}") from None
    if nx < 2 or ny < 2 or nx * ny > MAX_GRID_CELLS:
        raise RobpathError(f"expected a resolution with 2 <= nx, ny and nx·ny <= {MAX_GRID_CELLS}, "
                           f"got ({nx}, {ny})")
    return nx, ny


def grid_local_minima(X: np.ndarray, Y: np.ndarray, U: np.ndarray) -> np.ndarray:
    """Grid points whose U is below all 8 neighbours: (K, 2) [m], sorted by U.

    X, Y, U : (ny, nx) as from ``potential_grid``; NaN (blocked) cells count as +inf, and the outermost rows and
    columns are never reported (they lack neighbours). Each true local minimum of a smooth U shows up as one
    (or a few adjacent) grid points once the grid resolves its basin.
    """
    v = np.where(np.isnan(U), np.inf, U)
    centre = v[1:-1, 1:-1]
    is_min = np.isfinite(centre)
    ny, nx = v.shape
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di == 0 and dj == 0:
                continue
            is_min &= centre < v[1 + di:ny - 1 + di, 1 + dj:nx - 1 + dj]
    i, j = np.nonzero(is_min)
    order = np.argsort(centre[i, j])
    i, j = i[order] + 1, j[order] + 1
    return np.column_stack([X[i, j], Y[i, j]])


def refine_minima(points, scenario: Scenario, technique_repulsion: str, robot_radius: float = 0.0,
                  target_xy=None, tolerance: float = 1e-10) -> np.ndarray:
    """Polish approximate minima (K, 2) [m] (e.g. from ``grid_local_minima``) into local minima of U, (K, 2) [m].

    Each point starts a quasi-Newton minimisation (scipy's L-BFGS-B) with the exact gradient −F; ``tolerance``
    bounds the final gradient norm. A point that cannot be improved is returned as it is.
    """
    from scipy.optimize import minimize

    fm = FieldMap(scenario, technique_repulsion, robot_radius, target_xy)

    def value_and_gradient(p):
        s = fm.sample(p[None, :])
        return float(s.potential[0]), -s.force[0]

    pts = np.asarray(points, dtype=DTYPE).reshape(-1, 2)
    out = pts.copy()
    for k, p in enumerate(pts):
        res = minimize(value_and_gradient, p, jac=True, method="L-BFGS-B",
                       options={"gtol": tolerance, "ftol": 1e-15, "maxiter": 500})
        if np.all(np.isfinite(res.x)) and res.fun <= value_and_gradient(p)[0]:
            out[k] = res.x
    return out


# ---------------------------------------------------------------------------------------- along a line
@dataclass(frozen=True)
class LineMinimum:
    """A local minimum of U restricted to a line q(t) = origin + t·direction.

    t : the parameter [m] (direction is a unit vector); point : (2,) [m]; potential : U there;
    gradient : (2,) ∇U there (its component along the line is ~0; the normal one says whether it is a 2-D
    critical point)
    """

    t: float
    point: tuple[float, float]
    potential: float
    gradient: tuple[float, float]


def minima_along_line(scenario: Scenario, technique_repulsion: str, span: tuple[float, float],
                      direction=(1.0, 0.0), origin=None, robot_radius: float = 0.0, target_xy=None,
                      samples: int = 4001, tolerance: float = 1e-10) -> list[LineMinimum]:
    """Local minima of U along the line origin + t·direction, t in span [m], sorted by t.

    origin : (2,) [m], default the target (the paper's Fig. 2 is U along the x axis through the target);
    direction : (2,) normalised here. The line is sampled at ``samples`` points, every interior sample lower
    than its neighbours is refined by a bounded 1-D minimiser (scipy's ``minimize_scalar``) to ``tolerance`` [m].
    Blocked samples (on an obstacle) separate basins and are never minima.
    """
    from scipy.optimize import minimize_scalar

    fm = FieldMap(scenario, technique_repulsion, robot_radius, target_xy)
    o = fm.target if origin is None else np.asarray(origin, dtype=DTYPE).reshape(2)
    d = np.asarray(direction, dtype=DTYPE).reshape(2)
    d = d / np.hypot(*d)
    t = np.linspace(float(span[0]), float(span[1]), int(samples))
    u = fm.potential(o[None, :] + t[:, None] * d[None, :])
    inner = (u[1:-1] < u[:-2]) & (u[1:-1] <= u[2:]) & np.isfinite(u[1:-1])
    found = []
    for k in np.flatnonzero(inner) + 1:
        res = minimize_scalar(lambda s: float(fm.potential((o + s * d)[None, :])[0]), bounds=(t[k - 1], t[k + 1]),
                              method="bounded", options={"xatol": tolerance})
        p = o + res.x * d
        grad = -fm.force(p[None, :])[0]
        found.append(LineMinimum(float(res.x), _pair(p), float(res.fun), _pair(grad)))
    return found


# ------------------------------------------------------------------------------------------------ descent
@dataclass
class Descent:
    """Where normalised gradient flow from K start points comes to rest.

    end : (K, 2) final points [m]; steps : (K,) steps taken; arrived : (K,) bool, within ``arrive_radius`` of
    the target; stalled : (K,) bool, at rest elsewhere (a local minimum or, rarely, a saddle)
    """

    end: np.ndarray
    steps: np.ndarray
    arrived: np.ndarray
    stalled: np.ndarray


def descend(starts, scenario: Scenario, technique_repulsion: str, robot_radius: float = 0.0, target_xy=None,
            dt: float = 0.05, max_speed: float = 1.0, max_steps: int = 4000,
            arrive_radius: float = 1e-3) -> Descent:
    """Follow the force direction like the engine's steering with unlimited turn rate.

    starts : (K, 2) [m]. Each step moves along F/|F| by v·dt with the engine's speed law
    v = min(max_speed, k_v|F|, ρ_g/dt, ½·clearance/dt) [m/s], so motion is constant-speed far away and slows
    to rest at critical points of U, as robots do. Stops when within ``arrive_radius`` [m] of the target or when
    the step falls below STALL_STEP.
    """
    from robpath.engine.simulation import SAFETY_FRACTION, SPEED_GAIN

    fm = FieldMap(scenario, technique_repulsion, robot_radius, target_xy)
    pos = np.array(starts, dtype=DTYPE).reshape(-1, 2)
    k = len(pos)
    steps = np.zeros(k, np.int64)
    arrived = np.zeros(k, bool)
    stalled = np.zeros(k, bool)
    for _ in range(int(max_steps)):
        live = ~arrived & ~stalled
        if not live.any():
            break
        p = pos[live]
        s = fm.sample(p)
        mag = np.hypot(s.force[:, 0], s.force[:, 1])
        rho_g = np.hypot(*(fm.target[None, :] - p).T)
        clear_cap = np.where(s.clearance > 0, SAFETY_FRACTION * s.clearance, np.inf)
        step = np.minimum.reduce([np.full(len(p), max_speed * dt), SPEED_GAIN * mag * dt, rho_g, clear_cap])
        unit = np.divide(s.force, mag[:, None], out=np.zeros_like(s.force), where=mag[:, None] > TINY)
        pos[live] = p + step[:, None] * unit
        steps[live] += 1
        idx = np.flatnonzero(live)
        arrived[idx] = np.hypot(*(fm.target[None, :] - pos[live]).T) <= arrive_radius
        stalled[idx] = ~arrived[idx] & (step < STALL_STEP)
    return Descent(pos, steps, arrived, stalled)
