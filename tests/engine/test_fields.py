"""Field kernels and the engine's total force: hand-worked values, F = −∇U by finite differences, clipping."""

from __future__ import annotations

import math

import numpy as np
import pytest
import reference as ref

from robpath.engine import fields
from robpath.engine.simulation import Simulation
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
    Target,
    UObstacle,
    WallObstacle,
    World,
)

HAND = 1e-12


def scene(robots, goals, obstacles=(), technique="modified", **field):
    """robots: [(x, y, radius)], goals: [(x, y)] (one per robot); walls off; everything within sensing."""
    specs = tuple(RobotSpec(f"r{i}", (x, y), heading=0.0, target=f"t{i}", radius=r, sensor_range=50.0)
                  for i, (x, y, r) in enumerate(robots))
    targets = tuple(Target(f"t{i}", g, radius=1e-6) for i, g in enumerate(goals))
    return Scenario(world=World(40.0, 40.0, walls=False), technique=technique,
                    conflicts=ConflictParams(enabled=False), field=FieldParams(**field), robots=specs,
                    targets=targets, obstacles=tuple(obstacles))


def engine_forces(scenario) -> np.ndarray:
    """(N, 2) total force the engine's technique receives for the scenario's initial state."""
    sim = Simulation(scenario)
    probe = ref.force_probe(sim.technique_name)
    sim.technique = probe
    probe.bind(sim)
    sim.plan()
    return probe.forces[-1]


def fd_gradient(u, q, h):
    """Central differences of a scalar function of a point."""
    gx = (u((q[0] + h, q[1])) - u((q[0] - h, q[1]))) / (2 * h)
    gy = (u((q[0], q[1] + h)) - u((q[0], q[1] - h))) / (2 * h)
    return np.array([gx, gy])


# --------------------------------------------------------------------------- hand-worked values
def test_hand_classic_point_obstacle_on_the_x_axis():
    # q = (0, 0), obstacle p = (1, 0), goal (4, 0); δ = α = 1, ρ0 = 2, mass point.
    # ρ = 1, k = 1/1 − 1/2 = 0.5, U_rep = ½·1·0.25 = 0.125, n_OR = (q − p)/ρ = (−1, 0)
    # F_rep = α k/ρ² n_OR = (−0.5, 0); F_att = δ (q_g − q) = (4, 0); F = (3.5, 0); U_att = ½·16 = 8
    k, rho_eff = fields.influence(np.array([1.0]), 2.0)
    assert k[0] == pytest.approx(0.5, abs=HAND) and rho_eff[0] == 1.0
    assert fields.repulsive_potential(np.array([1.0]), 2.0, 1.0)[0] == pytest.approx(0.125, abs=HAND)
    f = fields.repulsive_force(np.array([1.0]), np.array([[-1.0, 0.0]]), 2.0, 1.0)
    assert f[0] == pytest.approx([-0.5, 0.0], abs=HAND)
    assert fields.attractive_potential(np.array([4.0]), 1.0, 2.0)[0] == pytest.approx(8.0, abs=HAND)
    total = engine_forces(scene([(0.0, 0.0, 0.0)], [(4.0, 0.0)], [PointObstacle(id="o", position=(1.0, 0.0))],
                                technique="classic", delta=1.0, alpha=1.0, rho0=2.0))
    assert total[0] == pytest.approx([3.5, 0.0], abs=HAND)
    assert ref.total_force((0.0, 0.0), (4.0, 0.0), [ref.RefObstacle("point", 1.0, center=(1.0, 0.0))],
                           ref.Field(technique="classic")) == pytest.approx((3.5, 0.0), abs=HAND)


def test_hand_disc_robot_uses_clearance():
    # radius 0.5 at q = (0, 0), point obstacle at (−1.5, 0): clearance ρ = 1.5 − 0.5 = 1, ρ0 = 4, α = 2, δ = 0.5
    # k = 1 − 0.25 = 0.75, F_rep = 2·0.75/1 · (1, 0) = (1.5, 0); goal (0, 2): F_att = 0.5·(0, 2) = (0, 1)
    total = engine_forces(scene([(0.0, 0.0, 0.5)], [(0.0, 2.0)], [PointObstacle(id="o", position=(-1.5, 0.0))],
                                technique="classic", delta=0.5, alpha=2.0, rho0=4.0))
    assert total[0] == pytest.approx([1.5, 1.0], abs=HAND)


def test_hand_obstacle_own_alpha_overrides_the_field():
    # as above but the obstacle's own α = 4: F_rep = 4·0.75 = 3
    total = engine_forces(scene([(0.0, 0.0, 0.5)], [(0.0, 2.0)],
                                [PointObstacle(id="o", position=(-1.5, 0.0), alpha=4.0)],
                                technique="classic", delta=0.5, alpha=2.0, rho0=4.0))
    assert total[0] == pytest.approx([3.0, 1.0], abs=HAND)


def test_hand_modified_f1_f2_split():
    # q = (0, 0), obstacle (0, 1), goal (3, 0); δ = α = 1, ρ0 = 2, n = 2, L = 1.
    # ρ = 1, k = 0.5, ρ_g = 3, n_OR = (0, −1), n_RG = (1, 0)
    # F1 = α k ρ_g^n/ρ² = 0.5·9 = 4.5; F2 = (n/2) α k² ρ_g^(n−1) = 1·0.25·3 = 0.75
    # U_rep = ½ α k² ρ_g^n = 0.125·9 = 1.125; F = F_att + F1 n_OR + F2 n_RG = (3, 0) + (0, −4.5) + (0.75, 0)
    u = fields.repulsive_potential(np.array([1.0]), 2.0, 1.0, rho_g=np.array([3.0]), n=2.0)
    assert u[0] == pytest.approx(1.125, abs=HAND)
    f = fields.repulsive_force(np.array([1.0]), np.array([[0.0, -1.0]]), 2.0, 1.0, rho_g=np.array([3.0]),
                               goal_unit=np.array([[1.0, 0.0]]), n=2.0)
    assert f[0] == pytest.approx([0.75, -4.5], abs=HAND)
    assert ref.f_rep_split(1.0, 1.0, 2.0, 3.0, 2.0) == pytest.approx((4.5, 0.75), abs=HAND)
    total = engine_forces(scene([(0.0, 0.0, 0.0)], [(3.0, 0.0)], [PointObstacle(id="o", position=(0.0, 1.0))],
                                technique="modified", n=2.0))
    assert total[0] == pytest.approx([3.75, -4.5], abs=HAND)


def test_hand_modified_with_length_scale_and_n3():
    # as above with L = 2, n = 3: factor (3/2)³ = 3.375; F1 = 0.5·3.375 = 1.6875
    # F2 = (3/2)·1·0.25·3²/2³ = 1.5·0.25·9/8 = 0.421875
    total = engine_forces(scene([(0.0, 0.0, 0.0)], [(3.0, 0.0)], [PointObstacle(id="o", position=(0.0, 1.0))],
                                technique="modified", n=3.0, length_scale=2.0))
    assert total[0] == pytest.approx([3.0 + 0.421875, -1.6875], abs=HAND)


def test_hand_two_robots_head_on():
    # robots of radius 0.25 at (0, 0) and (1.5, 0); rim gap ρ = 1.5 − 0.5 = 1; robot ρ0 = 2, robot α = 1: k = 0.5
    # classic: robot 0 is pushed along (−1, 0) by α k/ρ² = 0.5; goals (4, 0) and (−2.5, 0):
    # F_0 = (4, 0) + (−0.5, 0) = (3.5, 0); F_1 = (−4, 0) + (0.5, 0) = (−3.5, 0)
    sc = scene([(0.0, 0.0, 0.25), (1.5, 0.0, 0.25)], [(4.0, 0.0), (-2.5, 0.0)], technique="classic",
               robot_rho0=2.0, robot_alpha=1.0, robot_vortex=0.0, robot_bounded_push=False)
    total = engine_forces(sc)
    assert total == pytest.approx(np.array([[3.5, 0.0], [-3.5, 0.0]]), abs=HAND)
    # modified, n = 2: ρ_g = 4 for robot 0: F1 = 0.5·16 = 8, F2 = 1·0.25·4 = 1
    # → F_0 = (4 − 8 + 1, 0) = (−3, 0)
    total = engine_forces(sc.with_(technique="modified"))
    assert total == pytest.approx(np.array([[-3.0, 0.0], [3.0, 0.0]]), abs=HAND)


def test_hand_two_robots_head_on_with_the_rotational_term():
    # as above (classic: each pushed back by 0.5), robot vortex 4: the push 0.5 turned +90° from the normal
    # (−1, 0) of robot 0 is 4·0.5·(0, −1) = (0, −2), to its right as it heads +x; robot 1 gets (0, +2), its right.
    # Without the reciprocal avoidance (robot_horizon 0): while they avoid, robots bound for spaced targets like
    # these turn with a quarter of the weight (test_crowds)
    sc = scene([(0.0, 0.0, 0.25), (1.5, 0.0, 0.25)], [(4.0, 0.0), (-2.5, 0.0)], technique="classic",
               robot_rho0=2.0, robot_alpha=1.0, robot_vortex=4.0, robot_horizon=0.0)
    total = engine_forces(sc)
    assert total == pytest.approx(np.array([[3.5, -2.0], [-3.5, 2.0]]), abs=HAND)
    # no rotational part round a robot already home: robot 1 parked on its target
    sc = scene([(0.0, 0.0, 0.25), (1.5, 0.0, 0.25)], [(4.0, 0.0), (1.5, 0.0)], technique="classic",
               robot_rho0=2.0, robot_alpha=1.0, robot_vortex=4.0)
    assert engine_forces(sc)[0] == pytest.approx([3.5, 0.0], abs=HAND)


def test_hand_head_on_first_step():
    # classic, as in the head-on case: both face their force, so Δθ* = 0 (robot 1 faces 180°)
    # speed = min(v_max = 1, |F| = 3.5, ρ_g/Δt = 4/0.05, ½ c_min/Δt = 0.5·1/0.05 = 10) = 1; Δt = 0.05
    # the paper's step: no rotational term, the paper's push, no reciprocal avoidance (which would let each close
    # at most 1/3 m/s here: half of the 1 m to cover in 1.5 s)
    sc = scene([(0.0, 0.0, 0.25), (1.5, 0.0, 0.25)], [(4.0, 0.0), (-2.5, 0.0)], technique="classic",
               robot_rho0=2.0, robot_alpha=1.0, robot_vortex=0.0, robot_bounded_push=False, robot_horizon=0.0)
    sc = sc.with_(robots=(sc.robots[0], RobotSpec("r1", (1.5, 0.0), heading=180.0, target="t1", radius=0.25,
                                                  sensor_range=50.0)))
    sim = Simulation(sc)
    sim.step()
    assert sim.speed == pytest.approx([1.0, 1.0], abs=HAND)
    assert sim.pos == pytest.approx(np.array([[0.05, 0.0], [1.45, 0.0]]), abs=HAND)
    assert sim.heading == pytest.approx([0.0, math.pi], abs=HAND)


def test_hand_turn_limit_and_misalignment():
    # robot at (0, 0) facing +x, goal (0, 5), no obstacle: F = (0, 5), Δθ* = π/2; ω_max = 90°/s, Δt = 0.05:
    # Δθ = 4.5° = π/40, e = π/2 − π/40 = 19π/40, speed = min(1, 5, 100, ∞)·cos(19π/40)
    sc = scene([(0.0, 0.0, 0.25)], [(0.0, 5.0)])
    sc = sc.with_(robots=(RobotSpec("r0", (0.0, 0.0), heading=0.0, target="t0", max_turn_rate=90.0),))
    sim = Simulation(sc)
    sim.step()
    v = math.cos(19 * math.pi / 40)
    assert sim.heading[0] == pytest.approx(math.pi / 40, abs=HAND)
    assert sim.speed[0] == pytest.approx(v, abs=HAND)
    assert sim.pos[0] == pytest.approx([0.05 * v * math.cos(math.pi / 40), 0.05 * v * math.sin(math.pi / 40)],
                                       abs=HAND)


def test_hand_attractive_general_m():
    # m = 3, δ = 2: F_att = (m/2) δ ρ_g^(m−1) n_RG; q_g − q = (3, 4): ρ_g = 5 → 3·25·(0.6, 0.8) = (45, 60)
    f = fields.attractive_force(np.array([[3.0, 4.0], [0.0, 0.0]]), 2.0, 3.0)
    assert f == pytest.approx(np.array([[45.0, 60.0], [0.0, 0.0]]), abs=HAND)
    assert fields.attractive_potential(np.array([5.0]), 2.0, 3.0)[0] == pytest.approx(125.0, abs=HAND)


# --------------------------------------------------------------------------- F = −∇U by finite differences
FD_CASES = {
    "point": (PointObstacle(id="o", position=(0.0, 0.0)), [(0.9, 0.4), (-0.3, -1.1), (0.2, 0.7)]),
    "circle": (CircleObstacle(id="o", center=(0.0, 0.0), radius=1.2), [(1.9, 0.6), (-1.0, -1.5), (0.3, 2.0)]),
    "rect": (RectObstacle(id="o", center=(0.0, 0.0), size=(2.0, 1.0), angle=25.0),
             [(1.8, 1.2), (0.2, 1.3), (-1.9, -0.2), (1.5, -0.9)]),
    "polygon": (PolygonObstacle(id="o", points=((0, 0), (2, -0.5), (2.5, 1.5), (1, 1), (-0.5, 2))),
                [(3.1, 0.6), (1.6, 1.9), (-0.9, 0.6), (1.0, -1.2)]),
    "wall": (WallObstacle(id="o", points=((0, 0), (3, 0), (4, 2)), thickness=0.4),
             [(1.5, 0.9), (1.5, -0.8), (4.6, 1.6), (-0.6, 0.3)]),
    "u": (UObstacle(id="o", center=(0.0, 0.0), size=(4.0, 3.0), thickness=0.5, angle=0.0),
          [(0.0, -2.1), (2.6, 0.0), (-0.6, 0.3), (0.6, 1.2)]),
    "l": (LObstacle(id="o", center=(0.0, 0.0), size=(3.0, 3.0), thickness=0.5, angle=30.0),
          [(0.7, 0.4), (-2.3, -0.5), (0.5, -2.2)]),
}
TECHNIQUES = [("classic", 2.0, 1.0), ("modified", 0.5, 1.0), ("modified", 1.0, 1.0), ("modified", 2.0, 1.0),
              ("modified", 3.0, 1.0), ("modified", 2.0, 2.5), ("modified", 0.5, 0.4)]
GOAL_OFFSET = (3.5, -2.5)


def smooth_here(q, ob: ref.RefObstacle, rho0, radius, h=1e-3) -> bool:
    """q is off the medial axis, clear of the clipping ε and of the influence boundary."""
    near = ref.nearest(q, ob)
    rho = near.distance - radius
    if not 0.15 * rho0 < rho < 0.9 * rho0:
        return False
    for ang in np.linspace(0, 2 * np.pi, 8, endpoint=False):
        other = ref.nearest((q[0] + h * math.cos(ang), q[1] + h * math.sin(ang)), ob)
        if math.hypot(other.point[0] - near.point[0], other.point[1] - near.point[1]) > 5 * h:
            return False
    return True


@pytest.mark.parametrize("technique,n,length_scale", TECHNIQUES)
@pytest.mark.parametrize("kind", list(FD_CASES))
def test_force_is_minus_gradient_of_reference_potential(kind, technique, n, length_scale):
    obstacle, points = FD_CASES[kind]
    radius = 0.2
    fld = ref.Field(delta=0.7, alpha=1.3, rho0=2.0, n=n, length_scale=length_scale, technique=technique)
    ob = ref.ref_obstacle(obstacle, fld.alpha)
    checked = 0
    for q in points:
        assert smooth_here(q, ob, fld.rho0, radius), f"{kind}: pick another point than {q}"
        goal = (q[0] + GOAL_OFFSET[0], q[1] + GOAL_OFFSET[1])
        f = engine_forces(scene([(q[0], q[1], radius)], [goal], [obstacle], technique=technique, delta=fld.delta,
                                alpha=fld.alpha, rho0=fld.rho0, n=n, length_scale=length_scale))[0]
        grad = fd_gradient(lambda p: ref.potential(p, goal, [ob], fld, radius), q, 1e-5)
        assert f == pytest.approx(-grad, rel=1e-6, abs=1e-6), (kind, q)
        # the repulsion is really there: the force differs from the attraction alone
        assert np.hypot(*(f - np.array(ref.f_att(q, goal, fld.delta)))) > 1e-3
        checked += 1
    assert checked == len(points)


@pytest.mark.parametrize("n", [0.5, 1.0, 2.0, 3.0])
@pytest.mark.parametrize("length_scale", [1.0, 2.5])
def test_kernels_force_is_minus_gradient_of_kernel_potential(n, length_scale):
    """fields.repulsive_force against central differences of fields.repulsive_potential, point geometry exact."""
    p, goal, rho0, alpha, r = np.array([0.3, -0.2]), np.array([2.0, 1.5]), 2.5, 0.8, 0.1

    def u(x):
        x = np.asarray(x)
        rho = np.hypot(*(x - p)) - r
        rho_g = np.hypot(*(goal - x))
        return float(fields.repulsive_potential(np.array([rho]), rho0, alpha, rho_g=np.array([rho_g]), n=n,
                                                length_scale=length_scale)[0])

    for q in [np.array([1.1, 0.4]), np.array([-0.5, -1.0]), np.array([0.9, -1.3])]:
        rho = np.hypot(*(q - p)) - r
        rho_g = np.hypot(*(goal - q))
        normal = (q - p) / np.hypot(*(q - p))
        f = fields.repulsive_force(np.array([rho]), normal[None], rho0, alpha, rho_g=np.array([rho_g]),
                                   goal_unit=((goal - q) / rho_g)[None], n=n, length_scale=length_scale)[0]
        assert f == pytest.approx(-fd_gradient(u, q, 1e-6), rel=1e-6, abs=1e-7)
        classic = fields.repulsive_force(np.array([rho]), normal[None], rho0, alpha)[0]

        def u_classic(x):
            return float(fields.repulsive_potential(np.array([np.hypot(*(np.asarray(x) - p)) - r]), rho0, alpha)[0])

        assert classic == pytest.approx(-fd_gradient(u_classic, q, 1e-6), rel=1e-6, abs=1e-7)


@pytest.mark.parametrize("m", [1.5, 2.0, 3.0])
def test_attractive_force_is_minus_gradient(m):
    goal = np.array([1.0, -2.0])
    for q in [(0.3, 0.4), (-2.0, 1.0), (1.5, -1.9)]:
        f = fields.attractive_force((goal - np.array(q))[None], 0.6, m)[0]
        grad = fd_gradient(lambda x: float(fields.attractive_potential(np.array([np.hypot(*(goal - np.array(x)))]),
                                                                       0.6, m)[0]), q, 1e-6)
        assert f == pytest.approx(-grad, rel=1e-6, abs=1e-8)


@pytest.mark.parametrize("technique,n", [("classic", 2.0), ("modified", 0.5), ("modified", 1.0), ("modified", 2.0),
                                         ("modified", 3.0)])
def test_robot_robot_force_is_minus_gradient(technique, n):
    fld = ref.Field(robot_alpha=1.7, robot_rho0=1.5, n=n, length_scale=1.3, technique=technique)
    ri, rj = 0.3, 0.2
    qj = (1.0, 0.5)
    for qi in [(0.0, 0.0), (1.9, 1.6), (0.1, 1.4)]:
        goal = (qi[0] - 2.0, qi[1] + 3.0)
        assert 0.1 * fld.robot_rho0 < ref.robot_clearance(qi, ri, qj, rj) < 0.9 * fld.robot_rho0
        f = engine_forces(scene([(qi[0], qi[1], ri), (qj[0], qj[1], rj)], [goal, (10.0, 10.0)], technique=technique,
                                delta=0.0, robot_alpha=fld.robot_alpha, robot_rho0=fld.robot_rho0, n=n,
                                length_scale=fld.length_scale, robot_vortex=0.0, robot_bounded_push=False))[0]
        grad = fd_gradient(lambda p: ref.robot_potential(p, ri, goal, qj, rj, fld), qi, 1e-6)
        assert np.hypot(*f) > 1e-2
        assert f == pytest.approx(-grad, rel=1e-6, abs=1e-7)
        assert f == pytest.approx(ref.robot_force(qi, ri, goal, qj, rj, fld), rel=1e-12, abs=1e-12)


# --------------------------------------------------------------------------- clipping, cut-off, contact
def test_clipping_below_epsilon():
    # ε = 0.01 ρ0 = 0.02: every clearance below ε gives the force at ε: α (1/0.02 − 1/2)/0.02² = 49.5/0.0004
    rho0 = 2.0
    clear = np.array([0.02, 0.01, 1e-9, 0.0, -0.3])
    f = fields.repulsive_force(clear, np.tile([[0.0, 1.0]], (5, 1)), rho0, 1.0)
    assert f[:, 1] == pytest.approx(np.full(5, 123750.0), rel=1e-12)
    assert np.all(f[:, 0] == 0.0)
    u = fields.repulsive_potential(clear, rho0, 1.0)
    assert u == pytest.approx(np.full(5, 0.5 * 49.5 ** 2), rel=1e-12)
    # just above ε it is not clipped
    assert fields.repulsive_force(np.array([0.04]), np.array([[0.0, 1.0]]), rho0, 1.0)[0, 1] == \
        pytest.approx((1 / 0.04 - 0.5) / 0.04 ** 2, rel=1e-12)


def test_no_interaction_beyond_rho0_is_exactly_zero():
    rho0 = 2.0
    clear = np.array([rho0, rho0 * (1 + 1e-15), 2.5, 1e3, np.inf])
    normal = np.tile([[0.6, 0.8]], (5, 1))
    for kw in ({}, {"rho_g": np.full(5, 3.0), "goal_unit": np.tile([[1.0, 0.0]], (5, 1)), "n": 2.0}):
        assert np.all(fields.repulsive_force(clear, normal, rho0, 1.0, **kw) == 0.0)
        pot_kw = {k: v for k, v in kw.items() if k != "goal_unit"}
        assert np.all(fields.repulsive_potential(clear, rho0, 1.0, **pot_kw) == 0.0)
    # in the engine: an obstacle just beyond ρ0 from the rim leaves the pure attraction, bit for bit
    for technique in ("classic", "modified"):
        sc = scene([(0.0, 0.0, 0.25)], [(3.0, 1.0)], [PointObstacle(id="o", position=(-2.2500001, 0.0))],
                   technique=technique, rho0=2.0, delta=0.7)
        assert np.array_equal(engine_forces(sc)[0], np.array([0.7 * 3.0, 0.7 * 1.0]))


def test_continuity_at_rho0():
    rho0 = 2.0
    below = np.array([rho0 * (1 - 1e-9)])
    assert fields.repulsive_force(below, np.array([[1.0, 0.0]]), rho0, 1.0)[0, 0] < 1e-9
    assert fields.repulsive_potential(below, rho0, 1.0)[0] < 1e-18


@pytest.mark.parametrize("technique,n", [("classic", 2.0), ("modified", 0.5), ("modified", 1.0), ("modified", 2.0)])
def test_outputs_finite_at_contact_inside_and_at_the_goal(technique, n):
    obstacles = [PointObstacle(id="p", position=(0.0, 0.0)), CircleObstacle(id="c", center=(5.0, 0.0), radius=1.0),
                 RectObstacle(id="r", center=(10.0, 0.0), size=(2.0, 2.0))]
    robots = [(0.25, 0.0, 0.25),     # rim touching the point
              (0.0, 0.0, 0.0),       # mass point on the point obstacle
              (5.0, 1.25, 0.25),     # touching the circle
              (5.0, 0.2, 0.0),       # inside the circle
              (10.0, 0.0, 0.2),      # at the rect's centre
              (10.0, 1.0, 0.0)]      # on the rect's edge
    goals = [(1.0, 3.0), (0.0, 0.0), (5.0, 3.0), (5.0, 3.0), (10.0, 0.0), (11.0, 3.0)]   # some at the goal
    sc = scene(robots[:1], goals[:1], obstacles, technique=technique, n=n, robot_rho0=0.5)
    for rob, goal in zip(robots, goals):
        f = engine_forces(sc.with_(robots=(RobotSpec("r0", rob[:2], target="t0", radius=rob[2], sensor_range=50.0),),
                                   targets=(Target("t0", goal, radius=1e-6),)))
        assert np.all(np.isfinite(f)), (rob, f)
    # two robots on the same spot, and touching
    for gap in (0.0, 0.5):
        f = engine_forces(scene([(20.0, 20.0, 0.25), (20.0 + gap, 20.0, 0.25)], [(25.0, 20.0), (20.0, 20.0)],
                                technique=technique, n=n))
        assert np.all(np.isfinite(f))
    # kernels: ρ_g = 0 with n < 1 and a zero normal
    f = fields.repulsive_force(np.array([0.0, 1e-300]), np.zeros((2, 2)), 2.0, 1.0, rho_g=np.array([0.0, 1e-300]),
                               goal_unit=np.zeros((2, 2)), n=n)
    assert np.all(np.isfinite(f))
    u = fields.repulsive_potential(np.array([0.0, -1.0]), 2.0, 1.0, rho_g=np.array([0.0, 1e-300]), n=n)
    assert np.all(np.isfinite(u))


def test_contact_force_points_out_and_equals_the_clipped_value():
    # mass point 0.001 from a point obstacle (ρ < ε = 0.02): |F_rep| = 123750 exactly along n_OR = (1, 0)
    sc = scene([(0.001, 0.0, 0.0)], [(0.001, 0.0)], [PointObstacle(id="o", position=(0.0, 0.0))], technique="classic",
               delta=1.0, rho0=2.0)
    f = engine_forces(sc.with_(targets=(Target("t0", (0.001, 5.0), radius=1e-6),)))[0]
    assert f == pytest.approx([123750.0, 5.0], rel=1e-12)
