"""A slow, loop-based reference for the potential-field engine, written from ``docs/model.md`` §1–§3.

Everything here works on one point at a time with plain Python floats and ``math``; obstacle regions are shapely
geometries built from the model's parameters (the documented shapes, not the engine's edge arrays). Circles and
points use exact formulas. Nothing from ``robpath.engine`` is used to compute a reference value; the one engine
hook at the end (``ForceProbe``) only records what the engine itself computed, so tests can compare the two.

Conventions (``docs/model.md`` §1–§2.4):
- clearance ρ of a disc robot of radius r is d(q, O) − r; negative inside an obstacle;
- n_OR is the unit vector from the obstacle's nearest boundary point toward free space at q;
- k = 1/ρ_eff − 1/ρ0 for ρ ≤ ρ0 (ρ_eff = max(ρ, 0.01 ρ0)), else 0;
- one repulsive term per obstacle, from that obstacle's nearest boundary point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
from shapely import affinity
from shapely.geometry import LineString, Point, Polygon, box
from shapely.ops import nearest_points, unary_union

from robpath.model import (
    CircleObstacle,
    ConflictParams,
    FieldParams,
    LObstacle,
    PointObstacle,
    PolygonObstacle,
    RectObstacle,
    RobotSpec,
    Scenario,
    SimParams,
    Target,
    UObstacle,
    WallObstacle,
    World,
)

EPS_FRACTION = 0.01          # ε = 0.01 ρ0 (``docs/model.md`` §2.4)
WALL_MITRE_LIMIT = 4.0       # the scenario format's mitre limit for wall joins; test walls keep their joins blunt


# --------------------------------------------------------------------------- obstacles as shapely geometry
@dataclass
class RefObstacle:
    """One obstacle: kind is "point", "circle", "region" (a closed polygon) or "line" (a border segment)."""

    kind: str
    alpha: float
    geom: object = None                # shapely Polygon / LineString for "region" / "line"
    center: tuple[float, float] = (0.0, 0.0)
    radius: float = 0.0


def _rotate_about(x: float, y: float, cx: float, cy: float, angle_deg: float) -> tuple[float, float]:
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    return (cx + c * (x - cx) - s * (y - cy), cy + s * (x - cx) + c * (y - cy))


def _bars(center, angle, rects) -> Polygon:
    """The union of axis-aligned boxes (x0, y0, x1, y1), rotated about ``center`` by ``angle`` degrees."""
    region = unary_union([box(*r) for r in rects])
    if angle:
        region = affinity.rotate(region, angle, origin=tuple(center))
    return region


def ref_obstacle(obstacle, default_alpha: float) -> RefObstacle:
    """The reference form of a model obstacle, built from its documented parameters."""
    alpha = default_alpha if obstacle.alpha is None else float(obstacle.alpha)
    if isinstance(obstacle, PointObstacle):
        return RefObstacle("point", alpha, center=tuple(map(float, obstacle.position)))
    if isinstance(obstacle, CircleObstacle):
        return RefObstacle("circle", alpha, center=tuple(map(float, obstacle.center)), radius=float(obstacle.radius))
    if isinstance(obstacle, RectObstacle):
        (cx, cy), (w, h) = obstacle.center, obstacle.size
        corners = [_rotate_about(cx + sx * w / 2, cy + sy * h / 2, cx, cy, obstacle.angle)
                   for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
        return RefObstacle("region", alpha, geom=Polygon(corners))
    if isinstance(obstacle, PolygonObstacle):
        return RefObstacle("region", alpha, geom=Polygon(obstacle.points))
    if isinstance(obstacle, WallObstacle):
        geom = LineString(obstacle.points).buffer(obstacle.thickness / 2, cap_style="flat", join_style="mitre",
                                                  mitre_limit=WALL_MITRE_LIMIT)
        return RefObstacle("region", alpha, geom=geom)
    if isinstance(obstacle, UObstacle):
        (cx, cy), (w, h), t = obstacle.center, obstacle.size, obstacle.thickness
        x0, y0, x1, y1 = cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2
        # open toward +y: a left bar, a right bar and the bottom bar
        geom = _bars((cx, cy), obstacle.angle, [(x0, y0, x0 + t, y1), (x1 - t, y0, x1, y1), (x0, y0, x1, y0 + t)])
        return RefObstacle("region", alpha, geom=geom)
    if isinstance(obstacle, LObstacle):
        (cx, cy), (w, h), t = obstacle.center, obstacle.size, obstacle.thickness
        x0, y0, x1, y1 = cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2
        geom = _bars((cx, cy), obstacle.angle, [(x0, y0, x0 + t, y1), (x0, y0, x1, y0 + t)])
        return RefObstacle("region", alpha, geom=geom)
    raise TypeError(obstacle)


def ref_obstacles(obstacles, world, default_alpha: float) -> list[RefObstacle]:
    """The scenario's obstacles, then the four border segments when ``world.walls`` (each its own obstacle)."""
    out = [ref_obstacle(o, default_alpha) for o in obstacles]
    if world.walls:
        w, h = world.width, world.height
        for p, q in (((0, 0), (w, 0)), ((w, 0), (w, h)), ((w, h), (0, h)), ((0, h), (0, 0))):
            out.append(RefObstacle("line", default_alpha, geom=LineString([p, q])))
    return out


@dataclass
class Nearest:
    """Signed distance from q to the obstacle's boundary (negative inside), nearest boundary point, normal."""

    distance: float
    point: tuple[float, float]
    normal: tuple[float, float]     # unit, toward free space at q; (0, 0) where undefined
    inside: bool


def _unit(dx: float, dy: float) -> tuple[float, float]:
    length = math.hypot(dx, dy)
    if length == 0.0:
        return (0.0, 0.0)
    return (dx / length, dy / length)


def nearest(q: tuple[float, float], ob: RefObstacle) -> Nearest:
    """The obstacle's nearest boundary point to q (§2.4)."""
    x, y = float(q[0]), float(q[1])
    if ob.kind == "point":
        px, py = ob.center
        return Nearest(math.hypot(x - px, y - py), (px, py), _unit(x - px, y - py), False)
    if ob.kind == "circle":
        cx, cy = ob.center
        d = math.hypot(x - cx, y - cy)
        ux, uy = _unit(x - cx, y - cy)
        # p* = c + R (q − c)/|q − c|; the way out of a circle is radial, inside or outside
        return Nearest(d - ob.radius, (cx + ob.radius * ux, cy + ob.radius * uy), (ux, uy), d < ob.radius)
    pt = Point(x, y)
    boundary = ob.geom.boundary if ob.kind == "region" else ob.geom
    p_star = nearest_points(boundary, pt)[0]
    px, py = p_star.x, p_star.y
    d = boundary.distance(pt)
    inside = ob.kind == "region" and ob.geom.contains(pt)
    if inside:
        return Nearest(-d, (px, py), _unit(px - x, py - y), True)
    return Nearest(d, (px, py), _unit(x - px, y - py), False)


# --------------------------------------------------------------------------- potentials and forces
@dataclass(frozen=True)
class Field:
    """The field parameters of ``docs/model.md`` §1 (names as in the scenario's ``field:``); ``technique`` "classic"/"modified"."""

    delta: float = 1.0
    m: float = 2.0
    alpha: float = 1.0
    rho0: float = 2.0
    n: float = 2.0
    length_scale: float = 1.0
    robot_alpha: float = 1.0
    robot_rho0: float = 1.0
    technique: str = "modified"
    robot_vortex: float = 0.0

    @classmethod
    def of(cls, params, technique: str) -> "Field":
        return cls(params.delta, params.m, params.alpha, params.rho0, params.n, params.length_scale,
                   params.robot_alpha, params.robot_rho0, technique, params.robot_vortex)


def k_value(rho: float, rho0: float) -> float:
    """k = 1/ρ_eff − 1/ρ0 inside the influence radius, else 0; ρ_eff = max(ρ, ε)."""
    if rho > rho0:
        return 0.0
    return 1.0 / max(rho, EPS_FRACTION * rho0) - 1.0 / rho0


def u_att(q, goal, delta: float, m: float = 2.0) -> float:
    """U_att = ½ δ ρ_g^m (§2.1)."""
    return 0.5 * delta * math.hypot(goal[0] - q[0], goal[1] - q[1]) ** m


def f_att(q, goal, delta: float, m: float = 2.0) -> tuple[float, float]:
    """F_att = (m/2) δ ρ_g^(m−1) n_RG; δ (q_g − q) for m = 2; 0 at the goal."""
    dx, dy = goal[0] - q[0], goal[1] - q[1]
    rho_g = math.hypot(dx, dy)
    if rho_g == 0.0:
        return (0.0, 0.0)
    scale = 0.5 * m * delta * rho_g ** (m - 1)
    return (scale * dx / rho_g, scale * dy / rho_g)


def target_factor(rho_g: float, n: float, length_scale: float) -> float:
    return (rho_g / length_scale) ** n


def u_rep(rho: float, alpha: float, rho0: float, rho_g: float | None = None, n: float | None = None,
          length_scale: float = 1.0) -> float:
    """Classic ½ α k² (§2.2), or modified ½ α k² (ρ_g/L)^n (§2.3) when n is given."""
    k = k_value(rho, rho0)
    u = 0.5 * alpha * k * k
    if n is not None:
        u *= target_factor(rho_g, n, length_scale)
    return u


def f_rep(rho: float, normal, alpha: float, rho0: float, goal_unit=None, rho_g: float | None = None,
          n: float | None = None, length_scale: float = 1.0) -> tuple[float, float]:
    """Classic α k/ρ² n_OR, or modified F1 n_OR + F2 n_RG (§2.3); ρ is clipped at ε for the force."""
    f1, f2 = f_rep_split(rho, alpha, rho0, rho_g, n, length_scale)
    fx, fy = f1 * normal[0], f1 * normal[1]
    if n is not None:
        fx += f2 * goal_unit[0]
        fy += f2 * goal_unit[1]
    return (fx, fy)


def f_rep_split(rho: float, alpha: float, rho0: float, rho_g: float | None = None, n: float | None = None,
                length_scale: float = 1.0) -> tuple[float, float]:
    """(F1, F2): the push along n_OR and the pull along n_RG (F2 = 0 for the classic term and at the goal)."""
    k = k_value(rho, rho0)
    rho_eff = max(rho, EPS_FRACTION * rho0)
    if n is None:
        return (alpha * k / rho_eff ** 2, 0.0)
    f1 = alpha * k * target_factor(rho_g, n, length_scale) / rho_eff ** 2
    # −∂/∂ρ_g of (ρ_g/L)^n is −n ρ_g^(n−1)/L^n and ∇ρ_g = −n_RG
    f2 = 0.5 * n * alpha * k * k * rho_g ** (n - 1) / length_scale ** n if rho_g > 0 else 0.0
    return (f1, f2)


def _goal_terms(q, goal):
    dx, dy = goal[0] - q[0], goal[1] - q[1]
    rho_g = math.hypot(dx, dy)
    return rho_g, _unit(dx, dy)


def potential(q, goal, obstacles: list[RefObstacle], fld: Field, radius: float = 0.0) -> float:
    """U(q) = U_att + Σ_i U_rep,i for a disc robot of the given radius (clearance = distance − r)."""
    rho_g, _ = _goal_terms(q, goal)
    n = fld.n if fld.technique == "modified" else None
    u = u_att(q, goal, fld.delta, fld.m)
    for ob in obstacles:
        rho = nearest(q, ob).distance - radius
        u += u_rep(rho, ob.alpha, fld.rho0, rho_g, n, fld.length_scale)
    return u


def obstacle_force(q, goal, ob: RefObstacle, fld: Field, radius: float = 0.0) -> tuple[float, float]:
    """One obstacle's repulsive force on a disc robot at q, from that obstacle's nearest boundary point."""
    near = nearest(q, ob)
    rho_g, goal_unit = _goal_terms(q, goal)
    n = fld.n if fld.technique == "modified" else None
    return f_rep(near.distance - radius, near.normal, ob.alpha, fld.rho0, goal_unit, rho_g, n, fld.length_scale)


def total_force(q, goal, obstacles: list[RefObstacle], fld: Field, radius: float = 0.0) -> tuple[float, float]:
    """F = F_att + Σ_i F_rep,i, one term per obstacle."""
    fx, fy = f_att(q, goal, fld.delta, fld.m)
    for ob in obstacles:
        gx, gy = obstacle_force(q, goal, ob, fld, radius)
        fx += gx
        fy += gy
    return (fx, fy)


def robot_clearance(qi, ri: float, qj, rj: float) -> float:
    """Rim-to-rim gap |q_i − q_j| − r_i − r_j (§1)."""
    return math.hypot(qi[0] - qj[0], qi[1] - qj[1]) - ri - rj


def robot_potential(qi, ri, goal_i, qj, rj, fld: Field) -> float:
    """Robot j seen by robot i as a disc obstacle with α_r, ρ0,r."""
    rho_g, _ = _goal_terms(qi, goal_i)
    n = fld.n if fld.technique == "modified" else None
    return u_rep(robot_clearance(qi, ri, qj, rj), fld.robot_alpha, fld.robot_rho0, rho_g, n, fld.length_scale)


def robot_force(qi, ri, goal_i, qj, rj, fld: Field, goal_radius: float = 0.0) -> tuple[float, float]:
    """The repulsive force of robot j on robot i; with ``goal_radius`` R (robot j parked on robot i's own
    target), the modified form scales by the distance to the target's region, max(ρ_g − R, 0)."""
    rho_g, goal_unit = _goal_terms(qi, goal_i)
    rho_g = max(rho_g - goal_radius, 0.0)
    n = fld.n if fld.technique == "modified" else None
    normal = _unit(qi[0] - qj[0], qi[1] - qj[1])
    return f_rep(robot_clearance(qi, ri, qj, rj), normal, fld.robot_alpha, fld.robot_rho0, goal_unit, rho_g, n,
                 fld.length_scale)


# --------------------------------------------------------------------------- one step of many robots
@dataclass
class RefRobot:
    """A robot's state and limits; heading in radians, max_turn_rate in rad/s; goal None: no target."""

    pos: tuple[float, float]
    heading: float
    radius: float
    max_speed: float
    max_turn_rate: float
    sensor_range: float
    goal: tuple[float, float] | None
    goal_radius: float = 0.0
    parked: bool | None = None      # the engine's word, when it has one: a robot inside a target it shares goes on
                                    # toward the centre before it parks (docs/model.md §3.3)


@dataclass
class RefWorld:
    robots: list[RefRobot]
    obstacles: list[RefObstacle]
    fld: Field
    dt: float
    notes: list[str] = field(default_factory=list)


def wrap(theta: float) -> float:
    """θ wrapped to (−π, π]."""
    w = math.fmod(theta + math.pi, 2 * math.pi)
    if w <= 0.0:
        w += 2 * math.pi
    return w - math.pi


def arrived(robot: RefRobot) -> bool:
    if robot.goal is None:
        return True
    if robot.parked is not None:
        return robot.parked
    return math.hypot(robot.goal[0] - robot.pos[0], robot.goal[1] - robot.pos[1]) <= robot.goal_radius


def sensed_force(world: RefWorld, i: int) -> tuple[float, float]:
    """The total force on robot i: attraction, obstacles and robots within both ρ0 and the sensor range."""
    me = world.robots[i]
    fld = world.fld
    if me.goal is None:
        return (0.0, 0.0)
    fx, fy = f_att(me.pos, me.goal, fld.delta, fld.m)
    for ob in world.obstacles:
        rho = nearest(me.pos, ob).distance - me.radius
        if rho <= min(fld.rho0, me.sensor_range):
            gx, gy = obstacle_force(me.pos, me.goal, ob, fld, me.radius)
            fx, fy = fx + gx, fy + gy
    for j, other in enumerate(world.robots):
        if j == i:
            continue
        if robot_clearance(me.pos, me.radius, other.pos, other.radius) <= min(fld.robot_rho0, me.sensor_range):
            own = other.goal == me.goal and other.goal_radius == me.goal_radius and arrived(other)
            gx, gy = robot_force(me.pos, me.radius, me.goal, other.pos, other.radius, fld,
                                 me.goal_radius if own else 0.0)
            fx, fy = fx + gx, fy + gy
            if other.goal is None or not arrived(other):    # the rotational part: not round a robot home
                nx, ny = _unit(me.pos[0] - other.pos[0], me.pos[1] - other.pos[1])
                push = max(gx * nx + gy * ny, 0.0) * fld.robot_vortex
                fx, fy = fx - push * ny, fy + push * nx
    return (fx, fy)


def contacts(world: RefWorld, i: int) -> list[tuple[tuple[float, float], float]]:
    """(unit normal away from it, gap) of every obstacle and every other robot, as robot i sees them."""
    me = world.robots[i]
    out = []
    for ob in world.obstacles:
        near = nearest(me.pos, ob)
        out.append((near.normal, near.distance - me.radius))
    for j, other in enumerate(world.robots):
        if j != i:
            d = (me.pos[0] - other.pos[0], me.pos[1] - other.pos[1])
            out.append((_unit(*d), robot_clearance(me.pos, me.radius, other.pos, other.radius)))
    return out


CONTACT_FLOOR = 1e-6   # [m]


def steer_one(pos, heading: float, force, max_speed: float, max_turn_rate: float, rho_g: float,
              near: list[tuple[tuple[float, float], float]], dt: float, speed_gain: float = 1.0
              ) -> tuple[tuple[float, float], float, float]:
    """``docs/model.md`` §3 for one robot: (new position, new heading, speed). ``near``: (normal away, gap) of every contact."""
    fx, fy = force
    f_fr = fx * math.cos(heading) + fy * math.sin(heading)
    f_lr = -fx * math.sin(heading) + fy * math.cos(heading)
    want = math.atan2(f_lr, f_fr)
    limit = max_turn_rate * dt
    turn = min(max(want, -limit), limit)
    new_heading = wrap(heading + turn)
    residual = want - turn
    v = min(max_speed, speed_gain * math.hypot(fx, fy), rho_g / dt) * max(0.0, math.cos(residual))
    # the half-gap cap along the motion: closing speed toward each contact ≤ ½(gap − floor)/Δt
    h = (math.cos(new_heading), math.sin(new_heading))
    for (nx, ny), gap in near:
        toward = -(h[0] * nx + h[1] * ny)
        allow = max(0.5 * (gap - CONTACT_FLOOR) / dt, 0.0)
        if v * toward > allow:
            v = allow / toward
    new_pos = (pos[0] + v * dt * math.cos(new_heading), pos[1] + v * dt * math.sin(new_heading))
    return new_pos, new_heading, v


def step(world: RefWorld) -> list[tuple[tuple[float, float], float, float]]:
    """One synchronous step of every robot: (position, heading, speed) after it, robot by robot."""
    out = []
    for i, me in enumerate(world.robots):
        if arrived(me):
            out.append((me.pos, me.heading, 0.0))
            continue
        force = sensed_force(world, i)
        rho_g = math.hypot(me.goal[0] - me.pos[0], me.goal[1] - me.pos[1])
        out.append(steer_one(me.pos, me.heading, force, me.max_speed, me.max_turn_rate, rho_g,
                             contacts(world, i), world.dt))
    return out


def world_of(scenario) -> RefWorld:
    """The reference world of a scenario whose robots are explicit RobotSpecs with targets set."""
    d = scenario.robot_defaults
    targets = {t.id: t for t in scenario.targets}
    robots = []
    for spec in scenario.robots:
        t = targets.get(spec.target)
        robots.append(RefRobot(
            pos=tuple(map(float, spec.position)), heading=math.radians(spec.heading),
            radius=d.radius if spec.radius is None else spec.radius,
            max_speed=d.max_speed if spec.max_speed is None else spec.max_speed,
            max_turn_rate=math.radians(d.max_turn_rate if spec.max_turn_rate is None else spec.max_turn_rate),
            sensor_range=d.sensor_range if spec.sensor_range is None else spec.sensor_range,
            goal=None if t is None else tuple(map(float, t.position)), goal_radius=0.0 if t is None else t.radius))
    return RefWorld(robots, ref_obstacles(scenario.obstacles, scenario.world, scenario.field.alpha),
                    Field.of(scenario.field, scenario.technique), scenario.sim.dt)


# --------------------------------------------------------------------------- random test worlds
KINDS = ("point", "circle", "rect", "polygon", "wall", "u", "l")


def random_obstacle(rng: np.random.Generator, kind: str, center, name: str):
    """A random obstacle of one kind near ``center``; walls turn by at most 90° (blunt mitre joins)."""
    cx, cy = float(center[0]), float(center[1])
    angle = float(rng.uniform(-180, 180))
    if kind == "point":
        return PointObstacle(id=name, position=(cx, cy))
    if kind == "circle":
        return CircleObstacle(id=name, center=(cx, cy), radius=float(rng.uniform(0.2, 2.5)))
    if kind == "rect":
        return RectObstacle(id=name, center=(cx, cy), size=tuple(rng.uniform(0.3, 4.0, 2)), angle=angle)
    if kind == "polygon":
        return PolygonObstacle(id=name, points=star_polygon(rng, cx, cy, 0.5, 3.5))
    if kind == "wall":
        pts = [(cx, cy)]
        heading = math.radians(angle)
        for _ in range(int(rng.integers(1, 4))):
            length = float(rng.uniform(1.0, 3.0))
            pts.append((pts[-1][0] + length * math.cos(heading), pts[-1][1] + length * math.sin(heading)))
            heading += math.radians(float(rng.uniform(-90, 90)))
        return WallObstacle(id=name, points=tuple(pts), thickness=float(rng.uniform(0.1, 0.8)))
    w, h = rng.uniform(1.5, 5.0, 2)
    t = float(rng.uniform(0.15, min(w, h) / 3))
    cls = UObstacle if kind == "u" else LObstacle
    return cls(id=name, center=(cx, cy), size=(float(w), float(h)), thickness=t, angle=angle)


def star_polygon(rng, cx, cy, r_min, r_max, k=None):
    """A simple polygon, star-shaped about (cx, cy): sorted angles with every gap below π."""
    k = int(rng.integers(3, 10)) if k is None else k
    while True:
        ang = np.sort(rng.uniform(0, 2 * np.pi, k))
        gaps = np.diff(np.concatenate([ang, [ang[0] + 2 * np.pi]]))
        if gaps.max() < 0.9 * np.pi:
            break
    r = rng.uniform(r_min, r_max, k)
    return tuple((float(cx + ri * math.cos(a)), float(cy + ri * math.sin(a))) for a, ri in zip(ang, r))


def random_world(seed: int):
    """3–6 obstacles of mixed kinds, 2–8 robots clear of everything, 1–3 targets, random field parameters."""
    rng = np.random.default_rng([seed, 2024])
    world = World(16.0, 12.0, walls=bool(rng.integers(0, 2)))
    kinds = rng.choice(KINDS, size=int(rng.integers(3, 7)))
    obstacles = []
    for j, kind in enumerate(kinds):
        ob = random_obstacle(rng, str(kind), rng.uniform((3.0, 3.0), (13.0, 9.0)), f"o{j}")
        if rng.random() < 0.4:
            ob = replace(ob, alpha=float(rng.uniform(0.3, 2.5)))
        obstacles.append(ob)
    technique = str(rng.choice(["classic", "modified"]))
    fld = FieldParams(delta=float(rng.uniform(0.3, 2.0)), alpha=float(rng.uniform(0.5, 2.0)),
                      rho0=float(rng.uniform(1.0, 3.0)), n=float(rng.choice([0.5, 1.0, 2.0, 3.0])),
                      length_scale=float(rng.choice([1.0, 0.7, 2.0])), robot_alpha=float(rng.uniform(0.5, 2.0)),
                      robot_rho0=float(rng.uniform(0.5, 1.5)))
    refs = ref_obstacles(obstacles, world, fld.alpha)

    def free(p, r, taken, margin):
        if any(nearest(p, ob).distance - r < margin for ob in refs):
            return False
        return all(robot_clearance(p, r, q, s) >= margin for q, s in taken)

    targets = []
    n_targets = int(rng.integers(1, 4))
    while len(targets) < n_targets:
        p = tuple(map(float, rng.uniform(1.0, (15.0, 11.0))))
        if free(p, 0.0, [], 0.3):
            targets.append(Target(f"t{len(targets)}", p, radius=float(rng.uniform(0.1, 0.5))))
    sensor = max(fld.rho0, fld.robot_rho0) + 1.0
    robots, taken = [], []
    n_robots = int(rng.integers(2, 9))
    while len(robots) < n_robots:
        r = 0.0 if rng.random() < 0.2 else float(rng.uniform(0.1, 0.4))
        p = tuple(map(float, rng.uniform(1.0, (15.0, 11.0))))
        if not free(p, r, taken, 0.05):
            continue
        taken.append((p, r))
        robots.append(RobotSpec(f"r{len(robots)}", p, heading=float(rng.uniform(-180, 180)),
                                target=targets[int(rng.integers(len(targets)))].id, radius=r,
                                max_speed=float(rng.uniform(0.3, 2.0)), max_turn_rate=float(rng.uniform(30, 400)),
                                sensor_range=sensor))
    return Scenario(world=world, technique=technique, field=fld, sim=SimParams(dt=float(rng.uniform(0.02, 0.1))),
                    conflicts=ConflictParams(enabled=False), robots=tuple(robots), targets=tuple(targets),
                    obstacles=tuple(obstacles))


# --------------------------------------------------------------------------- the one engine hook
def force_probe(technique_name: str):
    """A technique instance that steers like ``technique_name`` and records the engine's total force.

    Install it with ``sim.technique = probe; probe.bind(sim)``; after ``sim.plan()`` or ``sim.step()``,
    ``probe.forces[-1]`` is the (N, 2) force of the technique protocol's StepContext.
    """
    from robpath.engine.techniques import make_technique

    base = type(make_technique(technique_name))

    class ForceProbe(base):
        def __init__(self):
            super().__init__()
            self.forces = []

        def steer_force(self, sim, ctx):
            self.forces.append(ctx.force.copy())
            return super().steer_force(sim, ctx)

    return ForceProbe()
