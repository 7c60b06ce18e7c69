"""Engine throughput on generated worlds: the numbers behind ``robpath bench``."""

from __future__ import annotations

import gc
import time
import tracemalloc
from importlib import import_module
from importlib.metadata import PackageNotFoundError, version

import numpy as np

from robpath.engine.benchworld import bench_scenario
from robpath.engine.geometry import TINY
from robpath.engine.simulation import Simulation

WARMUP_STEPS = 3


def bench_engine(n_robots: int, steps: int, technique: str = "modified-escape", conflicts: bool = True,
                 seed: int = 0) -> dict:
    """Build the world, then time ``steps`` engine steps. Returns milliseconds per step (median and mean), the
    build time [s] and the engine state's memory per robot [bytes] (what the Simulation keeps after building)."""
    scenario = bench_scenario(n_robots, seed=seed, technique=technique, conflicts=conflicts)
    import_module("robpath.engine.conflicts")     # loaded before measuring: module code is not engine state
    gc.collect()
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    t0 = time.perf_counter()
    sim = Simulation(scenario)
    build = time.perf_counter() - t0
    for _ in range(WARMUP_STEPS):
        sim.step()
    gc.collect()
    state_bytes = tracemalloc.get_traced_memory()[0] - before
    tracemalloc.stop()
    times = []
    for _ in range(steps):
        t = time.perf_counter()
        sim.step()
        times.append(time.perf_counter() - t)
    ms = np.array(times) * 1e3
    return {"robots": n_robots, "technique": technique, "conflicts": conflicts, "steps": steps,
            "ms_per_step_median": round(float(np.median(ms)), 3), "ms_per_step_mean": round(float(ms.mean()), 3),
            "build_s": round(build, 3), "state_bytes_per_robot": round(state_bytes / n_robots, 1),
            "real_time_factor": round(sim.dt / (float(np.median(ms)) / 1e3), 1)}


# ORCA (RVO2 through the optional ``pyrvo`` package) on the same world. The parameters follow from the robots':
#   neighbour distance = the robot's sensor range (3 m in the benchmark worlds: what a RobPath robot sees);
#   max neighbours     = 10, the RVO2 examples' value (within 3 m on the 2 m lattice stand at most 8 other robots);
#   time horizon       = neighbour distance / (2 · max speed) = 1.5 s: a neighbour at the edge of that range,
#                        closing head-on at the top relative speed, is inside the horizon;
#   obstacle horizon   = (sensor range − radius) / max speed = 2.75 s: RVO2 looks for obstacles within
#                        horizon · max speed + radius, which is then the sensor range too.
ORCA_MAX_NEIGHBORS = 10


def orca_parameters(sensor_range: float, radius: float, max_speed: float) -> dict:
    """The RVO2 agent parameters used for a robot with these values (see the comment above)."""
    return {"neighbor_dist": float(sensor_range), "max_neighbors": ORCA_MAX_NEIGHBORS,
            "time_horizon": float(sensor_range) / (2.0 * float(max_speed)),
            "time_horizon_obst": max(float(sensor_range) - float(radius), 0.0) / float(max_speed),
            "radius": float(radius), "max_speed": float(max_speed)}


def require_pyrvo():
    try:
        import pyrvo
    except ImportError:
        from robpath.errors import RobpathError

        raise RobpathError("the ORCA comparison needs the pyrvo package: pip install robpath[orca]") from None
    return pyrvo


def _orca_world(pyrvo, scenario):
    """An RVO2 simulator holding the scenario's robots (one agent each, in order) and polygon obstacles."""
    from shapely.geometry import Polygon
    from shapely.geometry.polygon import orient

    from robpath.model.placement import expand_robots
    from robpath.model.shapes import obstacle_region

    robots = expand_robots(scenario)
    dt = float(scenario.sim.dt)
    sim = pyrvo.RVOSimulator()
    sim.set_time_step(dt)
    params = [orca_parameters(r.sensor_range, r.radius, r.max_speed) for r in robots]
    for r, p in zip(robots, params):
        sim.add_agent((float(r.position[0]), float(r.position[1])), p["neighbor_dist"], p["max_neighbors"],
                      p["time_horizon"], p["time_horizon_obst"], p["radius"], p["max_speed"])
    for obstacle in scenario.obstacles:
        region = obstacle_region(obstacle)
        if not isinstance(region, Polygon):
            raise ValueError(f"ORCA comparison: obstacle '{obstacle.id}' is not a simple polygon")
        ring = list(orient(region, sign=1.0).exterior.coords)[:-1]      # RVO2 wants counterclockwise vertices
        sim.add_obstacle([(float(x), float(y)) for x, y in ring])
    sim.process_obstacles()
    target_of = {t.id: t.position for t in scenario.targets}
    goal = np.array([target_of.get(r.target, r.position) for r in robots], float).reshape(-1, 2)
    max_speed = np.array([r.max_speed for r in robots], float)
    return sim, goal, max_speed, params


def bench_orca(n_robots: int, steps: int, seed: int = 0) -> dict:
    """ORCA (RVO2, through pyrvo) on the world ``bench_scenario(n_robots, seed)`` builds: the same robots, targets,
    obstacles, dt, radius and max speed. Each step reads every agent's position, sets its preferred velocity
    straight at its own target (at most max speed, and no farther than the target in one step), then calls
    ``do_step``. Returns the milliseconds of ``do_step`` per step (median and mean) and, separately, of the Python
    calls around it (reading positions, setting preferred velocities), plus the parameters used."""
    pyrvo = require_pyrvo()
    scenario = bench_scenario(n_robots, seed=seed)
    gc.collect()
    t0 = time.perf_counter()
    sim, goal, max_speed, params = _orca_world(pyrvo, scenario)
    build = time.perf_counter() - t0
    dt = float(scenario.sim.dt)
    n = sim.get_num_agents()

    def read_positions():
        return np.array([sim.get_agent_position(i).to_tuple() for i in range(n)], float).reshape(n, 2)

    def set_preferred(pos):
        to_goal = goal - pos
        dist = np.hypot(to_goal[:, 0], to_goal[:, 1])
        scale = np.where(dist > 0, np.minimum(max_speed, dist / dt) / np.maximum(dist, TINY), 0.0)
        for i, v in enumerate((to_goal * scale[:, None]).tolist()):
            sim.set_agent_pref_velocity(i, v)

    for _ in range(WARMUP_STEPS):
        set_preferred(read_positions())
        sim.do_step()
    read_t, set_t, step_t = [], [], []
    for _ in range(steps):
        t = time.perf_counter()
        pos = read_positions()
        t1 = time.perf_counter()
        set_preferred(pos)
        t2 = time.perf_counter()
        sim.do_step()
        t3 = time.perf_counter()
        read_t.append(t1 - t)
        set_t.append(t2 - t1)
        step_t.append(t3 - t2)
    read_ms, set_ms, step_ms = (np.array(x) * 1e3 for x in (read_t, set_t, step_t))
    python_ms = read_ms + set_ms
    final = read_positions()
    moved = float(np.median(np.hypot(*(final - np.array([r.position for r in scenario.robots])).T)))
    try:
        pyrvo_version = version("pyrvo")
    except PackageNotFoundError:
        pyrvo_version = "unknown"
    uniform = {k: (params[0][k] if all(p[k] == params[0][k] for p in params) else
                   [min(p[k] for p in params), max(p[k] for p in params)]) for k in params[0]} if params else {}
    return {"robots": n_robots, "agents": n, "obstacles": len(scenario.obstacles),
            "obstacle_vertices": sim.get_num_obstacle_vertices(), "steps": steps, "dt": dt,
            "params": uniform, "pyrvo": pyrvo_version,
            "ms_per_step_median": round(float(np.median(step_ms)), 3),
            "ms_per_step_mean": round(float(step_ms.mean()), 3),
            "python_ms_per_step_median": round(float(np.median(python_ms)), 3),
            "python_read_ms_median": round(float(np.median(read_ms)), 3),
            "python_set_ms_median": round(float(np.median(set_ms)), 3),
            "total_ms_per_step_median": round(float(np.median(step_ms + python_ms)), 3),
            "median_moved_m": round(moved, 3), "build_s": round(build, 3)}
