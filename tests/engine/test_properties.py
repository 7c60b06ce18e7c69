"""Properties of whole runs (Hypothesis): permutation, translation, finiteness, speed limit, determinism, safety."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import reference as ref
import shapely
from hypothesis import HealthCheck, given, settings, target
from hypothesis import strategies as st

from robpath.engine.simulation import Simulation
from robpath.model import (
    CircleObstacle,
    ConflictParams,
    FieldParams,
    PointObstacle,
    RectObstacle,
    RobotSpec,
    Scenario,
    SimParams,
    Target,
    World,
)
from robpath.model.obstacles import translated

RUN = settings(deadline=None, max_examples=15, database=None, print_blob=True,
               suppress_health_check=[HealthCheck.too_slow])
STEPS = 15


def worlds(walls=None):
    """Random small worlds (reference.random_world) with a drawn technique, exponent and walls."""
    @st.composite
    def build(draw):
        sc = ref.random_world(draw(st.integers(0, 10_000)))
        technique = draw(st.sampled_from(["classic", "modified"]))
        n = draw(st.sampled_from([0.5, 1.0, 2.0, 3.0]))
        has_walls = draw(st.booleans()) if walls is None else walls
        return sc.with_(technique=technique, field=replace(sc.field, n=n),
                        world=replace(sc.world, walls=has_walls))
    return build()


def run(scenario, steps=STEPS, each=None):
    sim = Simulation(scenario)
    for _ in range(steps):
        sim.step()
        if each is not None:
            each(sim)
    return sim


@RUN
@given(worlds(), st.randoms(use_true_random=False))
def test_permuting_robots_permutes_results(scenario, rnd):
    order = list(range(len(scenario.robots)))
    rnd.shuffle(order)
    a = run(scenario)
    b = run(scenario.with_(robots=tuple(scenario.robots[k] for k in order)))
    # robot k of the permuted run is robot order[k] of the original
    assert np.abs(b.pos - a.pos[order]).max() <= 1e-9
    assert np.abs(np.remainder(b.heading - a.heading[order] + np.pi, 2 * np.pi) - np.pi).max() <= 1e-9
    assert np.array_equal(b.arrived, a.arrived[order])
    assert b.ids == [a.ids[k] for k in order]


@RUN
@given(worlds(walls=False), st.floats(-60, 60), st.floats(-60, 60))
def test_translating_the_world_changes_nothing(scenario, dx, dy):
    moved = scenario.with_(
        obstacles=tuple(translated(o, dx, dy) for o in scenario.obstacles),
        robots=tuple(replace(r, position=(r.position[0] + dx, r.position[1] + dy)) for r in scenario.robots),
        targets=tuple(replace(t, position=(t.position[0] + dx, t.position[1] + dy)) for t in scenario.targets))
    a = run(scenario)
    b = run(moved)
    assert np.abs(b.pos - a.pos - (dx, dy)).max() <= 1e-9
    assert np.abs(b.heading - a.heading).max() <= 1e-9
    assert np.abs(b.speed - a.speed).max() <= 1e-9
    assert np.array_equal(b.arrived, a.arrived)
    # inf on both sides when no obstacle ever came within reach
    assert b.metrics.min_obstacle_clearance == pytest.approx(a.metrics.min_obstacle_clearance, abs=1e-9)


@RUN
@given(worlds())
def test_outputs_finite_and_speed_within_each_robots_limit(scenario):
    sim = Simulation(scenario)
    probe = ref.force_probe(sim.technique_name)
    sim.technique = probe
    probe.bind(sim)
    limit = sim.max_speed.copy()
    assert len(set(limit)) > 1 or len(limit) == 1       # robots have their own limits
    prev = sim.pos.copy()
    for _ in range(40):
        sim.step()
        for arr in (sim.pos, sim.heading, sim.speed, sim.vel, probe.forces[-1]):
            assert np.all(np.isfinite(arr))
        assert np.all(sim.speed >= 0.0)
        assert np.all(sim.speed <= limit)
        assert np.all(np.hypot(*(sim.pos - prev).T) <= limit * sim.dt * (1 + 1e-12))
        prev = sim.pos.copy()


@RUN
@given(worlds(), st.integers(0, 2**32 - 1))
def test_same_seed_same_run_bitwise(scenario, seed):
    a = Simulation(scenario, seed=seed)
    b = Simulation(scenario, seed=seed)
    for _ in range(STEPS):
        a.step()
        b.step()
    for name in ("pos", "heading", "vel", "speed", "arrived"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert np.array_equal(a.path_length, b.path_length)
    # Start Again replays it bit for bit
    end = a.pos.copy()
    a.reset()
    for _ in range(STEPS):
        a.step()
    assert np.array_equal(a.pos, end)


# --------------------------------------------------------------------------- safety with many robots
def obstacle_clearances(refs, pos, radius):
    """(N, M) rim clearance of every robot to every reference obstacle, negative when overlapping."""
    out = np.empty((len(pos), len(refs)))
    for k, ob in enumerate(refs):
        if ob.kind in ("point", "circle"):
            out[:, k] = np.hypot(*(pos - ob.center).T) - ob.radius
        else:
            boundary = ob.geom.boundary if ob.kind == "region" else ob.geom
            d = shapely.distance(boundary, shapely.points(pos))
            if ob.kind == "region":
                d = np.where(shapely.contains_xy(ob.geom, pos[:, 0], pos[:, 1]), -d, d)
            out[:, k] = d
    return out - radius[:, None]


@st.composite
def crowded(draw):
    """20–40 robots in a 10 × 10 box with a few obstacles; robots and targets spread around it."""
    rng = np.random.default_rng(draw(st.integers(0, 10_000)))
    world = World(10.0, 10.0, walls=True)
    obstacles = (RectObstacle(id="rect", center=tuple(rng.uniform(3, 7, 2)), size=(1.5, 0.8),
                              angle=float(rng.uniform(0, 180))),
                 CircleObstacle(id="disc", center=tuple(rng.uniform(2, 8, 2)), radius=0.7),
                 PointObstacle(id="pin", position=tuple(rng.uniform(2, 8, 2))))
    fld = FieldParams(rho0=float(rng.uniform(0.5, 2.0)), robot_rho0=float(rng.uniform(0.3, 1.0)),
                      n=draw(st.sampled_from([1.0, 2.0])))
    refs = ref.ref_obstacles(obstacles, world, fld.alpha)
    radius = draw(st.floats(0.15, 0.3))
    count = draw(st.integers(20, 40))
    pos = []
    while len(pos) < count:
        p = rng.uniform(radius + 0.05, 10 - radius - 0.05, 2)
        if obstacle_clearances(refs, p[None], np.array([radius])).min() <= 0.02:
            continue
        if pos and np.hypot(*(np.array(pos) - p).T).min() <= 2 * radius + 0.02:
            continue
        pos.append(p)
    targets = tuple(Target(f"t{k}", (x, y), radius=0.3) for k, (x, y) in enumerate([(1, 1), (9, 9), (1, 9), (9, 1)]))
    robots = tuple(RobotSpec(f"r{i}", (float(p[0]), float(p[1])), heading=float(rng.uniform(-180, 180)),
                             target=f"t{int(rng.integers(4))}", radius=radius,
                             max_speed=float(rng.uniform(0.5, 3.0)), sensor_range=float(rng.uniform(0.5, 3.0)))
                   for i, p in enumerate(pos))
    return Scenario(world=world, technique=draw(st.sampled_from(["classic", "modified"])), field=fld,
                    sim=SimParams(dt=draw(st.sampled_from([0.05, 0.1, 0.2]))), conflicts=ConflictParams(enabled=False),
                    robots=robots, targets=targets, obstacles=obstacles)


@settings(deadline=None, max_examples=12, database=None, print_blob=True, suppress_health_check=[HealthCheck.too_slow])
@given(crowded())
def test_no_robot_ever_overlaps_an_obstacle_or_another_robot(scenario):
    refs = ref.ref_obstacles(scenario.obstacles, scenario.world, scenario.field.alpha)
    worst = {"obstacle": math.inf, "robot": math.inf}

    def check(sim):
        clear = obstacle_clearances(refs, sim.pos, sim.radius)
        worst["obstacle"] = min(worst["obstacle"], clear.min())
        d = np.hypot(*(sim.pos[:, None, :] - sim.pos[None, :, :]).transpose(2, 0, 1))
        gap = d - sim.radius[:, None] - sim.radius[None, :]
        np.fill_diagonal(gap, np.inf)
        worst["robot"] = min(worst["robot"], gap.min())
        assert clear.min() >= -1e-9, f"step {sim.step_count}: obstacle overlap {clear.min()}"
        assert gap.min() >= -1e-9, f"step {sim.step_count}: robot overlap {gap.min()}"

    sim = run(scenario, steps=60, each=check)
    sim.measure()
    assert sim.metrics.robot_obstacle == 0 and sim.metrics.robot_robot == 0
    assert sim.path_length.sum() > 1.0
    # the test is only meaningful if robots really come close: steer the search toward near contacts
    closest = min(worst.values())
    target(-closest, label="closest approach")
    assert closest < 0.5
