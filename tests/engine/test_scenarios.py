"""Whole runs of small scenes: free arrival, the paper's Fig. 1 trap (classic) and its cure (modified), head-on."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import reference as ref

from robpath.engine.simulation import Simulation
from robpath.model import ConflictParams, FieldParams, PointObstacle, RobotSpec, Scenario, Target, World

REPO = Path(__file__).resolve().parents[2]


def run_until_arrived(sim: Simulation, max_steps: int, each=None) -> int:
    for _ in range(max_steps):
        sim.step()
        if each is not None:
            each(sim)
        if sim.arrived.all():
            break
    return sim.step_count


@pytest.mark.parametrize("technique", ["classic", "modified"])
def test_one_robot_no_obstacles_arrives(technique):
    sc = Scenario(world=World(20.0, 20.0, walls=False), technique=technique, conflicts=ConflictParams(enabled=False),
                  robots=(RobotSpec("r", (3.0, 4.0), heading=90.0, target="t"),),
                  targets=(Target("t", (11.0, 10.0), radius=0.1),))
    sim = Simulation(sc)
    steps = run_until_arrived(sim, 1000)
    assert sim.arrived.all()
    assert np.hypot(*(sim.pos[0] - (11.0, 10.0))) <= 0.1
    # straight distance 10 at v_max = 1 m/s and Δt = 0.05 s is 200 steps; the turn from 90° costs a few more
    assert 200 <= steps <= 240
    assert 9.9 <= sim.path_length[0] <= 10.3
    assert sim.events[-1].kind == "arrived"
    # once arrived it stays put
    parked = sim.pos.copy()
    for _ in range(20):
        sim.step()
    assert np.array_equal(sim.pos, parked) and sim.speed[0] == 0.0


# --------------------------------------------------------------------------- the paper's Fig. 1 scene
SHIFT = (10.0, 10.0)              # the paper's target at the origin, moved into a 20 × 20 world
FIG1_OBSTACLES = ((0.5, 0.0), (-1.0, 0.0), (-0.5, 0.5))


def fig1(technique: str, start=(-3.0, 0.2), n: float = 2.0) -> Scenario:
    obstacles = tuple(PointObstacle(id=f"o{k}", position=(x + SHIFT[0], y + SHIFT[1]))
                      for k, (x, y) in enumerate(FIG1_OBSTACLES))
    return Scenario(world=World(20.0, 20.0, walls=False), technique=technique,
                    conflicts=ConflictParams(enabled=False), field=FieldParams(delta=1.0, alpha=1.0, rho0=2.0, n=n),
                    robots=(RobotSpec("r", (start[0] + SHIFT[0], start[1] + SHIFT[1]), heading=0.0, target="t",
                                      radius=0.0, sensor_range=50.0),),
                    targets=(Target("t", SHIFT, radius=0.05),), obstacles=obstacles)


@pytest.mark.parametrize("start", [(-3.0, 0.2), (3.0, 1.0)])
def test_fig1_classic_comes_to_rest_at_a_spurious_minimum(start):
    sc = fig1("classic", start)
    sim = Simulation(sc)
    rest = []
    for k in range(600):
        sim.step()
        if k >= 500:
            rest.append(sim.pos[0].copy())
    assert not sim.arrived.any()
    rest = np.array(rest)
    assert np.hypot(*(rest[-1] - rest[0])) < 1e-9          # no net motion over the last 100 steps
    assert sim.speed[0] < 1e-9
    q = (float(sim.pos[0, 0]), float(sim.pos[0, 1]))
    assert math.hypot(q[0] - SHIFT[0], q[1] - SHIFT[1]) > 0.5     # far from the target
    # it is a true local minimum of the classic potential: F = 0 and the Hessian −∂F/∂q is positive definite
    refs = ref.ref_obstacles(sc.obstacles, sc.world, 1.0)
    fld = ref.Field(delta=1.0, alpha=1.0, rho0=2.0, technique="classic")
    assert math.hypot(*ref.total_force(q, SHIFT, refs, fld)) < 1e-9
    h = 1e-5
    hess = np.empty((2, 2))
    for a, e in enumerate(((h, 0.0), (0.0, h))):
        fp = ref.total_force((q[0] + e[0], q[1] + e[1]), SHIFT, refs, fld)
        fm = ref.total_force((q[0] - e[0], q[1] - e[1]), SHIFT, refs, fld)
        hess[:, a] = -(np.array(fp) - np.array(fm)) / (2 * h)
    assert np.all(np.linalg.eigvalsh(0.5 * (hess + hess.T)) > 0.1)
    assert ref.potential(q, SHIFT, refs, fld) > 0.0


@pytest.mark.parametrize("start", [(-3.0, 0.2), (3.0, 1.0), (-3.0, -0.5)])
def test_fig1_modified_n2_reaches_the_target(start):
    sim = Simulation(fig1("modified", start, n=2.0))
    run_until_arrived(sim, 1500)
    assert sim.arrived.all()
    assert np.hypot(*(sim.pos[0] - SHIFT)) <= 0.05
    assert sim.metrics.robot_obstacle == 0


def test_fig1_modified_small_n_is_still_trapped():
    """``docs/model.md`` §2.3: for small n spurious minima survive in the Fig. 1 scene."""
    sim = Simulation(fig1("modified", (-3.0, 0.2), n=0.5))
    for _ in range(600):
        sim.step()
    assert not sim.arrived.any()
    assert sim.speed[0] < 1e-9
    assert np.hypot(*(sim.pos[0] - SHIFT)) > 0.5


# --------------------------------------------------------------------------- two robots head-on
def head_on(technique: str, offset: float) -> Scenario:
    """(5, 5) ↔ (15, 5); robot b starts ``offset`` above the line (an exact line relies on round-off to break)."""
    return Scenario(world=World(20.0, 10.0, walls=False), technique=technique, conflicts=ConflictParams(enabled=False),
                    robots=(RobotSpec("a", (5.0, 5.0), heading=0.0, target="ta"),
                            RobotSpec("b", (15.0, 5.0 + offset), heading=180.0, target="tb")),
                    targets=(Target("ta", (15.0, 5.0), radius=0.2), Target("tb", (5.0, 5.0), radius=0.2)))


@pytest.mark.parametrize("technique", ["classic", "modified"])
def test_head_on_both_arrive_without_touching(technique):
    sim = Simulation(head_on(technique, 0.05))
    gaps = []
    run_until_arrived(sim, 2000, each=lambda s: gaps.append(np.hypot(*(s.pos[0] - s.pos[1])) - 0.5))
    sim.measure()
    assert sim.arrived.all()
    assert min(gaps) > 0.0
    assert min(gaps) < 1.0                       # they did meet and pass each other
    assert sim.metrics.robot_robot == 0
    assert sim.metrics.min_robot_clearance > 0.0


def test_the_five_robot_room_crosses_without_detours():
    """scenarios/real_five_robots.yaml headless: five robots 1 m apart cross 5 m to a row of targets 1 m apart.
    Those targets are packed, and their robots pushed each other with the factor (ρ_g/L_g)² = 25 five metres out:
    the robots scattered and looped round the room, one drove 29.1 m, and the last arrived after 742 steps. The
    row is open (``parking.open_targets``), so they push with the paper's factor and avoid each other
    reciprocally (docs/crowds.md §12): 253 steps, the longest path 6.4 m, measured."""
    from robpath.io import load_scenario

    sim = Simulation(load_scenario(REPO / "scenarios" / "real_five_robots.yaml"))
    straight = np.hypot(*(sim.target_pos[sim.target_index] - sim.pos).T) - sim.target_radius[sim.target_index]
    for _ in range(400):
        sim.step()
        if sim.all_arrived:
            break
    assert sim.all_arrived and sim.metrics.robot_robot == 0 and sim.metrics.robot_obstacle == 0
    assert np.all(sim.metrics.path_length <= 1.5 * straight)
