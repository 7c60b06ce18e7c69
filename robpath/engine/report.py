"""Run a simulation to the end and report it as the ``robpath run --json`` metrics object."""

from __future__ import annotations

import math
import time
from typing import Callable

import numpy as np

from robpath.engine.simulation import Simulation


def run_to_end(sim: Simulation, max_steps: int, on_step: Callable[[int], None] | None = None,
               record: list | None = None) -> float:
    """Step until every robot with a target has arrived or ``max_steps`` are spent; returns the wall time [s].

    on_step(k) is called after each step (a progress bar); ``record`` collects (step, pos, heading) copies.
    """
    start = time.perf_counter()
    if record is not None:
        record.append((sim.step_count, sim.pos.copy(), sim.heading.copy()))
    for _ in range(max_steps):
        if sim.all_arrived:
            break
        sim.step()
        if record is not None:
            record.append((sim.step_count, sim.pos.copy(), sim.heading.copy()))
        if on_step is not None:
            on_step(sim.step_count)
    sim.measure()
    return time.perf_counter() - start


def format_clearance(x: float | None, missing: str = "—") -> str:
    """A clearance [m] as people read it: three decimals, or two significant digits below a millimetre, where
    three decimals would show robots at the contact floor (1 µm apart), or a small overlap, as 0.000.

    >>> format_clearance(0.1234), format_clearance(1e-6), format_clearance(-4e-4), format_clearance(None)
    ('0.123', '1.0e-06', '-4.0e-04', '—')
    """
    if x is None or not math.isfinite(x):
        return missing
    return f"{x:.3f}" if x == 0 or abs(x) >= 0.001 else f"{x:.1e}"


def _finite(x: float) -> float | None:
    return None if not math.isfinite(x) else round(float(x), 6)


def metrics_dict(sim: Simulation, scenario_name: str, wall_time: float) -> dict:
    """The metrics object of ``robpath run --json`` (its keys are listed in README.md): stable keys, JSON-ready (infinities become null)."""
    m = sim.metrics
    counters = sim.conflicts.counters if sim.conflicts is not None else {}
    lengths = m.path_length
    per_robot = []
    for i, rid in enumerate(sim.ids):
        t = sim.target_index[i]
        per_robot.append({
            "id": rid,
            "target": sim.target_ids[t] if t >= 0 else None,
            "arrived": bool(sim.arrived[i]),
            "arrival_step": int(sim.arrival_step[i]) if sim.arrived[i] else None,
            "path_length": round(float(lengths[i]), 6),
            "final": {"x": round(float(sim.pos[i, 0]), 6), "y": round(float(sim.pos[i, 1]), 6),
                      "heading": round(math.degrees(float(sim.heading[i])), 6)},
        })
    return {
        "scenario": scenario_name,
        "technique": sim.technique_name,
        "seed": int(sim.seed),
        "robots": sim.n_robots,
        "targets": len(sim.target_ids),
        "obstacles": len(sim.obstacles),
        "steps": int(sim.step_count),
        "sim_time": round(sim.time, 6),
        "wall_time": round(wall_time, 6),
        "steps_per_second": round(sim.step_count / wall_time, 3) if wall_time > 0 else None,
        "arrived": int(sim.arrived.sum()),
        "all_arrived": sim.all_arrived,
        "collisions": {"robot_obstacle": int(m.robot_obstacle), "robot_robot": int(m.robot_robot)},
        "min_clearance": {"obstacle": _finite(m.min_obstacle_clearance), "robot": _finite(m.min_robot_clearance)},
        "path_length": {"mean": round(float(lengths.mean()), 6) if len(lengths) else 0.0,
                        "max": round(float(lengths.max()), 6) if len(lengths) else 0.0},
        "conflicts": {"detected": int(counters.get("detected", 0)), "negotiated": int(counters.get("negotiated", 0)),
                      "waits": int(counters.get("waits", 0))},
        "per_robot": per_robot,
    }


def trajectory_arrays(sim: Simulation, record: list) -> dict[str, np.ndarray]:
    """The recorded poses as arrays: step (T,), time (T,) [s], x, y (T, N) [m], heading (T, N) [deg]."""
    steps = np.array([r[0] for r in record], np.int64)
    pos = np.stack([r[1] for r in record]) if record else np.empty((0, sim.n_robots, 2))
    heading = np.stack([r[2] for r in record]) if record else np.empty((0, sim.n_robots))
    return {"step": steps, "time": steps * sim.dt, "x": pos[..., 0], "y": pos[..., 1],
            "heading": np.degrees(heading), "ids": np.array(sim.ids)}
