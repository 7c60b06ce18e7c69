"""Crowd worlds and how a crowd run is measured: the numbers behind ``robpath bench --crowds``.

Every world is generated (no per-world tuning: one robot kind, the default field, technique and Petri net) and is
stepped by RobPath and, when the optional ``pyrvo`` package is installed, by ORCA (RVO2) on the same robots,
goals, obstacles and Δt. Both runs are measured the same way, from the positions recorded after every step:
robots home, the time of the last arrival, contact episodes and the deepest overlap, the path over the straight
line, and the milliseconds per step.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np
from scipy.spatial import cKDTree

from robpath.engine.geometry import TINY
from robpath.engine.metrics import CONTACT_TOLERANCE
from robpath.model import ConflictParams, RectObstacle, RobotSpec, Scenario, SimParams, Target, World
from robpath.model.params import RobotDefaults

# One robot kind for every world, after RVO2's Circle example: 1.5 m radius, 2 m/s, Δt 0.25 s. The sensor range
# is RVO2's neighbour distance there (15 m); the turn rate is generous (a quarter turn a step).
RADIUS = 1.5
CRUISE = 2.0
TURN_RATE = 360.0
SENSOR = 15.0
DT = 0.25
TARGET_RADIUS = 0.5            # [m] home: the centre within this distance of the goal
SPACING = 5.0                  # [m] between neighbouring robots at the start (a 2 m gap)
BUDGET_FACTOR = 10.0           # a run stops at this many times the longest straight-line time


@dataclass(frozen=True)
class CrowdWorld:
    name: str
    summary: str
    scenario: Scenario


def _robots_and_targets(start: np.ndarray, goal: np.ndarray, heading: np.ndarray | None = None):
    if heading is None:
        d = goal - start
        heading = np.degrees(np.arctan2(d[:, 1], d[:, 0]))
    robots = tuple(RobotSpec(id=f"r{i + 1}", position=(float(x), float(y)), heading=float(h), target=f"t{i + 1}")
                   for i, ((x, y), h) in enumerate(zip(start, heading)))
    targets = tuple(Target(id=f"t{i + 1}", position=(float(x), float(y)), radius=TARGET_RADIUS)
                    for i, (x, y) in enumerate(goal))
    return robots, targets


def _scenario(name: str, size: tuple[float, float], start, goal, obstacles=(), walls: bool = False,
              seed: int = 0) -> Scenario:
    robots, targets = _robots_and_targets(np.asarray(start, float), np.asarray(goal, float))
    straight = float(np.max(np.hypot(*(np.asarray(goal) - np.asarray(start)).T)))
    steps = int(math.ceil(BUDGET_FACTOR * straight / CRUISE / DT))
    return Scenario(name=name, world=World(size[0], size[1], walls), technique="modified-escape",
                    sim=SimParams(dt=DT, max_steps=steps, seed=seed), conflicts=ConflictParams(enabled=True),
                    robot_defaults=RobotDefaults(radius=RADIUS, max_speed=CRUISE, max_turn_rate=TURN_RATE,
                                                 sensor_range=SENSOR),
                    obstacles=tuple(obstacles), robots=robots, targets=targets)


def circle_world(n: int) -> CrowdWorld:
    """n robots evenly on a circle, SPACING apart along it, each to its antipode (RVO2's Circle: 250 on 200 m)."""
    r = n * SPACING / (2 * math.pi)
    margin = 4 * SPACING
    c = r + margin
    angle = 2 * math.pi * np.arange(n) / n
    start = c + r * np.column_stack([np.cos(angle), np.sin(angle)])
    goal = 2 * c - start
    return CrowdWorld(f"circle-{n}", f"{n} robots on a {2 * r:.0f} m circle, each to its antipode",
                      _scenario(f"crowd: circle of {n}", (2 * c, 2 * c), start, goal))


def blocks_world(per_group: int = 25) -> CrowdWorld:
    """Four groups in the corners cross to the opposite corners between four square blocks (RVO2's Blocks:
    agents 10 m apart in the corners of a 200 m square, blocks 30 m wide 10 m off the centre lines)."""
    side = int(round(math.sqrt(per_group)))
    c = 100.0
    cells = (55.0 + 10.0 * np.arange(side))
    grid = np.stack(np.meshgrid(cells, cells), axis=-1).reshape(-1, 2)
    starts = [grid * (sx, sy) for sx in (1, -1) for sy in (1, -1)]
    start = np.concatenate(starts)
    goal = -start
    blocks = [RectObstacle(id=f"b{k + 1}", center=(c + sx * 25.0, c + sy * 25.0), size=(30.0, 30.0))
              for k, (sx, sy) in enumerate(((1, 1), (-1, 1), (1, -1), (-1, -1)))]
    n = len(start)
    return CrowdWorld(f"blocks-{n}", f"{n} robots in four corner groups crossing between four 30 m blocks",
                      _scenario(f"crowd: blocks, {n} robots", (2 * c, 2 * c), start + c, goal + c, blocks))


def doorway_world(per_side: int = 12, door: float = 10.0, spacing: float = SPACING) -> CrowdWorld:
    """Two groups swap sides of a room through one door in the dividing wall (walls are explicit obstacles, so
    ORCA sees them too). The robots of a side start, and park, on a lattice ``spacing`` apart (the default leaves
    a 2 m gap between robots parked side by side, narrower than a robot)."""
    cols = 3
    rows = int(math.ceil(per_side / cols))
    height = max(40.0, rows * spacing + 2 * spacing)
    width = 2 * (cols * spacing + 3 * spacing) + 2.0
    mid = width / 2
    t = 1.0                                     # wall thickness [m]
    ys = height / 2 + spacing * (np.arange(rows) - (rows - 1) / 2)
    xs = mid - 2 * spacing - spacing * np.arange(cols)
    left = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)[:per_side]
    right = left * (-1, 1) + (width, 0)
    start = np.concatenate([left, right])
    goal = np.concatenate([right, left])
    wall_len = (height - door) / 2
    obstacles = [RectObstacle(id="south", center=(mid, -t / 2), size=(width + 2 * t, t)),
                 RectObstacle(id="north", center=(mid, height + t / 2), size=(width + 2 * t, t)),
                 RectObstacle(id="west", center=(-t / 2, height / 2), size=(t, height)),
                 RectObstacle(id="east", center=(width + t / 2, height / 2), size=(t, height)),
                 RectObstacle(id="wall-s", center=(mid, wall_len / 2), size=(t, wall_len)),
                 RectObstacle(id="wall-n", center=(mid, height - wall_len / 2), size=(t, wall_len))]
    n = len(start)
    return CrowdWorld(f"doorway-{n}", f"{n} robots, two groups swapping sides through a {door:.0f} m door",
                      _scenario(f"crowd: doorway, {n} robots", (width, height), start, goal, obstacles))


def random_swap_world(n: int = 100, seed: int = 1, spacing: float = 8.0) -> CrowdWorld:
    """n robots on a square lattice ``spacing`` apart, each to another robot's start at random.

    A robot home stands still (Task 1), so the lattice of the robots home must leave a way through: 8 m apart
    leaves a 5 m gap between two of them, room for one robot (3 m wide) with a metre each side.
    """
    rng = np.random.default_rng(seed)
    side = int(math.ceil(math.sqrt(n)))
    margin = 2 * spacing
    axis = margin + spacing * np.arange(side)
    cells = np.stack(np.meshgrid(axis, axis), axis=-1).reshape(-1, 2)
    start = cells[rng.permutation(len(cells))[:n]]
    goal = start[rng.permutation(n)]
    size = 2 * margin + spacing * (side - 1)
    return CrowdWorld(f"random-{n}", f"{n} robots on a {spacing:.0f} m lattice, each to a random other's start",
                      _scenario(f"crowd: random swaps, {n} robots", (size, size), start, goal, seed=seed))


def crowd_worlds(full: bool = True) -> list[CrowdWorld]:
    """The benchmark's worlds; ``full=False`` gives the quick ones."""
    worlds = [circle_world(50), circle_world(100), blocks_world(25), doorway_world(12), random_swap_world(100)]
    if full:
        worlds.insert(2, circle_world(250))
    return worlds


def crowd_variants() -> list[CrowdWorld]:
    """Neighbours of the random swaps and the doorway: other seeds, door widths and group sizes. One seed of one
    world says little about a rule (the doorway's outcome turns on which targets fill first), so a change is
    judged on these too (``bench_crowds.py --variants``)."""
    worlds = [replace(random_swap_world(100, seed=s), name=f"random-100-seed{s}") for s in range(2, 10)]
    worlds += [replace(doorway_world(12, door=d), name=f"doorway-24-door{d:.0f}") for d in (9.0, 11.0)]
    return worlds + [doorway_world(10), doorway_world(14)]


# ----------------------------------------------------------------------------- measuring
def first_home(track: np.ndarray, goal: np.ndarray, target_radius: np.ndarray) -> np.ndarray:
    """(N,) the first frame of ``track`` (T + 1, N, 2) at which each robot is within its target radius of its
    ``goal`` (N, 2), or −1 for a robot never home."""
    home = np.hypot(*(track - goal[None]).transpose(2, 0, 1)) <= target_radius[None]
    return np.where(home.any(axis=0), home.argmax(axis=0), -1)


def measure(track: np.ndarray, goal: np.ndarray, radius: np.ndarray, dt: float, target_radius: np.ndarray,
            obstacle_index=None) -> dict:
    """What a run achieved, from its positions alone.

    track : (T + 1, N, 2) positions at the start and after every step [m]; goal : (N, 2) [m]; radius (N,) [m];
    target_radius (N,) [m]; obstacle_index : a ``geometry.ObstacleIndex`` for robot–obstacle contacts, or None.
    A robot is home from the first recorded position within its target radius. A contact episode is a robot pair
    (or robot–obstacle pair) that starts to overlap by more than CONTACT_TOLERANCE. Path ratios are over the
    robots home: the path up to arrival over the straight start-to-goal distance.
    """
    frames, n = track.shape[0], track.shape[1]
    first = first_home(track, goal, target_radius)
    arrived = first >= 0
    steps = np.hypot(*np.diff(track, axis=0).transpose(2, 0, 1))          # (T, N)
    walked = np.concatenate([np.zeros((1, n)), np.cumsum(steps, axis=0)])
    straight = np.hypot(*(goal - track[0]).T)
    rows = np.flatnonzero(arrived & (straight > 0))
    ratio = walked[first[rows], rows] / straight[rows]
    r_max = float(radius.max(initial=0.0))
    episodes, deepest = 0, 0.0
    obstacle_episodes = 0
    known = set()
    known_obs = set()
    for f in range(frames):
        pos = track[f]
        pairs = cKDTree(pos).query_pairs(2 * r_max, output_type="ndarray")
        now = set()
        if len(pairs):
            i, j = pairs[:, 0], pairs[:, 1]
            gap = np.hypot(*(pos[i] - pos[j]).T) - radius[i] - radius[j]
            hit = gap < -CONTACT_TOLERANCE
            if hit.any():
                deepest = max(deepest, float(-gap[hit].min()))
                now = set(zip(i[hit].tolist(), j[hit].tolist()))
        episodes += len(now - known)
        known = now
        if obstacle_index is not None:
            obs = obstacle_index.pairs(pos, radius + 1e-6)
            clear = obs.distance - radius[obs.robot]
            hit = clear < -CONTACT_TOLERANCE
            now_obs = set()
            if hit.any():
                deepest = max(deepest, float(-clear[hit].min()))
                now_obs = set(zip(obs.robot[hit].tolist(), obs.obstacle[hit].tolist()))
            obstacle_episodes += len(now_obs - known_obs)
            known_obs = now_obs
    return {"robots": n, "arrived": int(arrived.sum()),
            "last_arrival_s": round(float(first[arrived].max() * dt), 2) if arrived.all() else None,
            "time_s": round((frames - 1) * dt, 2),
            "contacts": episodes + obstacle_episodes, "robot_contacts": episodes,
            "obstacle_contacts": obstacle_episodes, "deepest_overlap_m": round(deepest, 3),
            "path_ratio_mean": round(float(ratio.mean()), 3) if len(ratio) else None,
            "path_ratio_max": round(float(ratio.max()), 3) if len(ratio) else None}


def run_robpath(scenario: Scenario, max_steps: int | None = None, on_step=None) -> dict:
    """Step the scenario with RobPath until every robot is home or the budget ends; measure it."""
    from robpath.engine.simulation import Simulation

    sim = Simulation(scenario)
    budget = scenario.sim.max_steps if max_steps is None else max_steps
    track = [sim.pos.copy()]
    times = []
    for _ in range(budget):
        t = time.perf_counter()
        sim.step()
        times.append(time.perf_counter() - t)
        track.append(sim.pos.copy())
        if on_step is not None:
            on_step(sim)
        if sim.all_arrived:
            break
    goal = sim.target_pos[sim.target_index]
    out = measure(np.array(track), goal, sim.radius, sim.dt, sim.target_radius[sim.target_index], sim.index)
    out["ms_per_step"] = round(float(np.median(times)) * 1e3, 3)
    out["technique"] = sim.technique_name
    out["conflicts"] = sim.conflicts is not None
    out["engine_collisions"] = sim.metrics.robot_robot + sim.metrics.robot_obstacle
    out["_track"] = np.array(track)
    return out


def run_orca(scenario: Scenario, max_steps: int | None = None) -> dict:
    """Step the same world with ORCA (RVO2 through pyrvo); preferred velocity straight at the goal at cruise
    speed (no farther than the goal in one step). Measured like ``run_robpath``."""
    from robpath.engine.bench import _orca_world, require_pyrvo
    from robpath.engine.simulation import Simulation

    pyrvo = require_pyrvo()
    sim, goal, max_speed, _ = _orca_world(pyrvo, scenario)
    dt = float(scenario.sim.dt)
    n = sim.get_num_agents()
    ref = Simulation(scenario)          # the same obstacle geometry to measure contacts with
    radius = ref.radius
    target_radius = ref.target_radius[ref.target_index]
    budget = scenario.sim.max_steps if max_steps is None else max_steps

    def positions():
        return np.array([sim.get_agent_position(i).to_tuple() for i in range(n)], float).reshape(n, 2)

    pos = positions()
    track = [pos]
    times = []
    for _ in range(budget):
        t = time.perf_counter()
        to_goal = goal - pos
        dist = np.hypot(to_goal[:, 0], to_goal[:, 1])
        scale = np.where(dist > 0, np.minimum(max_speed, dist / dt) / np.maximum(dist, TINY), 0.0)
        for i, v in enumerate((to_goal * scale[:, None]).tolist()):
            sim.set_agent_pref_velocity(i, v)
        sim.do_step()
        pos = positions()
        times.append(time.perf_counter() - t)
        track.append(pos)
        if np.all(np.hypot(*(goal - pos).T) <= target_radius):
            break
    out = measure(np.array(track), goal, radius, dt, target_radius, ref.index)
    out["ms_per_step"] = round(float(np.median(times)) * 1e3, 3)
    out["technique"] = out["conflicts"] = None          # RobPath's settings: not ORCA's
    out["_track"] = np.array(track)
    return out


def run_crowds(names: list[str] | None = None, full: bool = True, orca: bool = True, progress=None,
               technique: str | None = None, conflicts: bool | None = None) -> list[dict]:
    """One row per (world, engine): the world's name, the engine ("robpath" or "orca"), ``measure``'s numbers
    and, for RobPath, the technique and whether the Petri net was on. ``names`` picks worlds (None: all of
    ``crowd_worlds(full)``), those of ``crowd_variants`` too; unknown names raise ValueError. ``technique`` and
    ``conflicts`` replace the worlds' own (modified-escape, the net on) in RobPath's runs."""
    worlds = crowd_worlds(full=True) if names else crowd_worlds(full)
    by_name = {w.name: w for w in worlds + (crowd_variants() if names else [])}
    if names:
        unknown = [x for x in names if x not in by_name]
        if unknown:
            raise ValueError(f"unknown crowd world(s) {', '.join(unknown)}; known: {', '.join(by_name)}")
        worlds = [by_name[x] for x in names]
    rows = []
    for w in worlds:
        ours = w.scenario
        if technique is not None:
            ours = replace(ours, technique=technique)
        if conflicts is not None:
            ours = replace(ours, conflicts=replace(ours.conflicts, enabled=conflicts))
        runs = [("robpath", run_robpath, ours)] + ([("orca", run_orca, w.scenario)] if orca else [])
        for engine, run, scenario in runs:
            if progress is not None:
                progress(f"{w.name}: {engine}")
            out = run(scenario)
            out.pop("_track")
            rows.append({"world": w.name, "engine": engine, **out})
    return rows


def crowd_table(rows: list[dict]) -> str:
    """The rows as a plain-text table."""
    w = max([12] + [len(r["world"]) for r in rows])
    t = max([9] + [len(r.get("technique") or "") for r in rows])
    head = (f"{'world':<{w}} {'engine':<8} {'technique':<{t}} {'net':<3} {'home':>9} {'last s':>8} {'contacts':>8} "
            f"{'deepest m':>9} {'path mean':>9} {'path max':>8} {'ms/step':>8}")
    lines = [head]
    for r in rows:
        last = "-" if r["last_arrival_s"] is None else f"{r['last_arrival_s']:.1f}"
        mean = "-" if r["path_ratio_mean"] is None else f"{r['path_ratio_mean']:.2f}"
        worst = "-" if r["path_ratio_max"] is None else f"{r['path_ratio_max']:.2f}"
        net = {True: "on", False: "off"}.get(r.get("conflicts"), "-")
        lines.append(f"{r['world']:<{w}} {r['engine']:<8} {r.get('technique') or '-':<{t}} {net:<3} "
                     f"{r['arrived']:>4}/{r['robots']:<4} {last:>8} {r['contacts']:>8} {r['deepest_overlap_m']:>9.3f} "
                     f"{mean:>9} {worst:>8} {r['ms_per_step']:>8.2f}")
    return "\n".join(lines)
