"""The total field one robot sees (robpath.engine.fieldmap), checked on the paper's Fig. 1 scene and by hand.

The Fig. 1 scene: target at the origin (here shifted to (5, 5)), point obstacles at (0.5, 0), (−1, 0) and
(−0.5, 0.5) relative to it, δ = α = 1, ρ0 = 2, n = 2. Numbers checked (``docs/errata.md``): the classic potential's
minimum along the x axis is at x_g − 0.1322 and is not a 2-D critical point; the classic field's true minima are
at (−0.110, −0.754) and (0.412, 0.915); the modified field (n = 2) has the target as its only minimum.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from robpath.engine import fieldmap
from robpath.errors import RobpathError
from robpath.model import (
    CircleObstacle,
    FieldParams,
    PointObstacle,
    RectObstacle,
    RobotDefaults,
    RobotSpec,
    Scenario,
    Target,
    UObstacle,
    World,
)

GOAL = np.array([5.0, 5.0])
FIG1_OBSTACLES = np.array([(0.5, 0.0), (-1.0, 0.0), (-0.5, 0.5)])     # relative to the target [m]
CLASSIC_MINIMA = np.array([(-0.110, -0.754), (0.412, 0.915)])          # relative to the target [m]
SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def fig1_scene(**field) -> Scenario:
    params = dict(delta=1.0, alpha=1.0, rho0=2.0, n=2.0)
    params.update(field)
    return Scenario(
        world=World(10.0, 10.0, walls=False), field=FieldParams(**params), technique="classic",
        obstacles=tuple(PointObstacle(id=f"o{k + 1}", position=tuple(GOAL + p)) for k, p in enumerate(FIG1_OBSTACLES)),
        robots=(RobotSpec("r1", (3.0, 3.0), radius=0.0, sensor_range=20.0),),
        targets=(Target("t1", tuple(GOAL), 0.05),))


def mixed_scene(walls: bool = True) -> Scenario:
    """A polygon, a U, a circle and a point in a walled 12 × 10 world."""
    return Scenario(
        world=World(12.0, 10.0, walls=walls), field=FieldParams(rho0=1.5, n=2.0, length_scale=2.0),
        obstacles=(RectObstacle(id="box", center=(3.0, 7.0), size=(2.0, 1.0), angle=30.0),
                   UObstacle(id="cup", center=(8.0, 3.0), size=(3.0, 2.5), thickness=0.4),
                   CircleObstacle(id="disc", center=(8.5, 7.5), radius=0.8, alpha=2.0),
                   PointObstacle(id="post", position=(4.0, 3.0))),
        robot_defaults=RobotDefaults(radius=0.2),
        robots=(RobotSpec("a", (1.0, 1.0)),), targets=(Target("t", (6.0, 5.0), 0.2),))


def reference_potential(q, obstacles, classic: bool, delta=1.0, alpha=1.0, rho0=2.0, n=2.0):
    """Loop-based U = ½δρ_g² + Σ ½α(1/ρ − 1/ρ0)² [·ρ_g^n] for point obstacles, target at the origin."""
    x, y = q
    rho_g = math.hypot(x, y)
    u = 0.5 * delta * rho_g ** 2
    for ox, oy in obstacles:
        rho = math.hypot(x - ox, y - oy)
        if rho <= rho0:
            u += 0.5 * alpha * (1.0 / rho - 1.0 / rho0) ** 2 * (1.0 if classic else rho_g ** n)
    return u


# --------------------------------------------------------------------------------- Fig. 1 / Fig. 2
def test_classic_minimum_along_the_x_axis_is_at_minus_0_1322_and_not_a_2d_critical_point():
    scene = fig1_scene()
    minima = fieldmap.minima_along_line(scene, "classic", span=(-0.99, 0.49))
    assert len(minima) == 1
    m = minima[0]
    assert m.t == pytest.approx(-0.1322, abs=1e-3)
    assert m.point[0] - GOAL[0] == pytest.approx(-0.1322, abs=1e-3)
    assert m.point[1] == GOAL[1]
    assert abs(m.gradient[0]) < 1e-6                      # a minimum along the line ...
    assert m.gradient[1] == pytest.approx(2.32, abs=0.01)  # ... but pushed off it in y: not a critical point
    # the same number from the loop-based reference
    ref = minimize_scalar(lambda x: reference_potential((x, 0.0), FIG1_OBSTACLES, True), bounds=(-0.99, 0.49),
                          method="bounded", options={"xatol": 1e-10})
    assert m.t == pytest.approx(ref.x, abs=1e-6)


def test_the_papers_literal_per_axis_reading_gives_minus_0_2336():
    """Eq. (9B) read literally: obstacles 1 and 2 act along x only (|x − x_o|), obstacle 3 along y only; along
    the x axis obstacle 3's term is then constant. Its minimum is the paper's "−0.2", not RobPath's −0.1322."""
    def literal(x):
        return (0.5 * x * x + 0.5 * (1 / abs(x - 0.5) - 0.5) ** 2 + 0.5 * (1 / abs(x + 1) - 0.5) ** 2)

    res = minimize_scalar(literal, bounds=(-0.99, 0.49), method="bounded", options={"xatol": 1e-10})
    assert res.x == pytest.approx(-0.2336, abs=1e-4)
    engine_min = fieldmap.minima_along_line(fig1_scene(), "classic", span=(-0.99, 0.49))[0].t
    assert abs(engine_min - res.x) > 0.1


def test_potential_matches_the_loop_reference_for_both_repulsions():
    rng = np.random.default_rng(3)
    rel = rng.uniform(-2.5, 2.5, size=(200, 2))
    far = np.min(np.hypot(*(rel[:, None, :] - FIG1_OBSTACLES[None]).transpose(2, 0, 1)), axis=1) > 0.05
    rel = rel[far]
    for repulsion, classic in (("classic", True), ("modified", False)):
        got = fieldmap.total_potential(GOAL + rel, fig1_scene(), repulsion)
        want = [reference_potential(q, FIG1_OBSTACLES, classic) for q in rel]
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)


def _fig1_grid(repulsion: str, exclusion: float = 0.05):
    """601 × 601 grid (1 cm) over target ± 3 m with small discs around the point obstacles left out (NaN)."""
    X, Y, U = fieldmap.potential_grid(fig1_scene(), repulsion, 601, bounds=(2.0, 2.0, 8.0, 8.0))
    for p in GOAL + FIG1_OBSTACLES:
        U[np.hypot(X - p[0], Y - p[1]) < exclusion] = np.nan
    return X, Y, U


def test_modified_field_has_the_target_as_its_only_grid_minimum():
    X, Y, U = _fig1_grid("modified")
    cell = X[0, 1] - X[0, 0]
    minima = fieldmap.grid_local_minima(X, Y, U)
    assert len(minima) >= 1
    dist = np.hypot(*(minima - GOAL).T)
    assert np.all(dist <= 1.5 * cell), f"minima other than the target: {minima[dist > 1.5 * cell] - GOAL}"


def test_classic_field_has_two_spurious_minima_and_none_at_the_target():
    X, Y, U = _fig1_grid("classic")
    minima = fieldmap.grid_local_minima(X, Y, U)
    polished = fieldmap.refine_minima(minima, fig1_scene(), "classic")
    rel = np.unique(np.round(polished - GOAL, 3), axis=0)
    np.testing.assert_allclose(rel, CLASSIC_MINIMA, atol=2e-3)
    assert np.all(np.hypot(*rel.T) > 0.7)


def _free_starts(n_side: int = 10, clearance: float = 0.15) -> np.ndarray:
    g = np.linspace(-2.7, 2.7, n_side)
    rel = np.array([(a, b) for a in g for b in g])
    near = np.min(np.hypot(*(rel[:, None, :] - FIG1_OBSTACLES[None]).transpose(2, 0, 1)), axis=1)
    rel = rel[(near > clearance) & (np.hypot(*rel.T) > 0.05)]
    return GOAL + rel


def test_descent_ends_at_the_target_with_modified_and_at_spurious_minima_with_classic():
    starts = _free_starts()
    modified = fieldmap.descend(starts, fig1_scene(), "modified")
    assert modified.arrived.all(), f"did not arrive from {starts[~modified.arrived]}"

    classic = fieldmap.descend(starts, fig1_scene(), "classic")
    assert not classic.arrived.any()
    assert classic.stalled.all()
    to_minimum = np.min(np.hypot(*((classic.end - GOAL)[:, None, :] - CLASSIC_MINIMA[None]).transpose(2, 0, 1)),
                        axis=1)
    assert np.all(to_minimum < 5e-3)
    lower = np.hypot(*(classic.end - GOAL - CLASSIC_MINIMA[0]).T) < 5e-3
    assert 0 < lower.sum() < len(starts)           # both basins catch some starts


# ---------------------------------------------------------------------------- against the engine
def _free_points(scene: Scenario, radius: float, count: int, margin: float, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    fm = fieldmap.FieldMap(scene, "modified", radius)
    pts = rng.uniform((0.3, 0.3), (scene.world.width - 0.3, scene.world.height - 0.3), size=(count * 4, 2))
    s = fm.sample(pts)
    return pts[~s.blocked & (s.clearance > margin)][:count]


@pytest.mark.parametrize("repulsion", ["classic", "modified"])
@pytest.mark.parametrize("scene_name", ["fig1", "mixed"])
def test_force_is_minus_the_gradient_of_the_potential(repulsion, scene_name):
    scene, radius = (fig1_scene(), 0.0) if scene_name == "fig1" else (mixed_scene(), 0.2)
    pts = _free_points(scene, radius, 60, margin=0.1, seed=7)
    assert len(pts) >= 40
    fm = fieldmap.FieldMap(scene, repulsion, radius)
    h = 1e-6
    grad = np.column_stack([(fm.potential(pts + (h, 0)) - fm.potential(pts - (h, 0))) / (2 * h),
                            (fm.potential(pts + (0, h)) - fm.potential(pts - (0, h))) / (2 * h)])
    force = fm.force(pts)
    np.testing.assert_allclose(force, -grad, rtol=1e-5, atol=1e-5 * (1 + np.abs(grad).max()))
    np.testing.assert_array_equal(force, fieldmap.total_force(pts, scene, repulsion, radius))


@pytest.mark.parametrize("technique", ["classic", "modified"])
def test_a_robot_steers_along_the_mapped_force(technique):
    """One engine step with an unlimited turn rate turns the robot to atan2(F): the map's F is the engine's."""
    from robpath.engine.simulation import Simulation

    base = mixed_scene()
    for xy in _free_points(base, 0.2, 6, margin=0.3, seed=11):
        scene = base.with_(robots=(RobotSpec("a", tuple(xy), heading=0.0, sensor_range=50.0,
                                             max_turn_rate=1e7),), technique=technique)
        sim = Simulation(scene)
        sim.step()
        fx, fy = fieldmap.total_force(xy[None], scene, technique, 0.2, target_xy=(6.0, 5.0))[0]
        assert sim.heading[0] == pytest.approx(math.atan2(fy, fx), abs=1e-9)


# ----------------------------------------------------------------------------- finiteness and grids
def test_finite_outside_obstacles_and_capped_or_infinite_inside():
    scene = mixed_scene()
    rng = np.random.default_rng(5)
    pts = rng.uniform((-1.0, -1.0), (13.0, 11.0), size=(20000, 2))
    pts = np.vstack([pts, [(3.0, 7.0), (8.0, 2.0), (8.5, 7.5), (4.0, 3.0), (-0.5, 5.0)]])  # inside, on, outside
    fm = fieldmap.FieldMap(scene, "modified", 0.2)
    s = fm.sample(pts)
    assert np.all(np.isfinite(s.potential[~s.blocked]))
    assert np.all(np.isinf(s.potential[s.blocked]))
    assert np.all(np.isfinite(s.force))
    assert s.blocked[-5:].all()
    assert s.blocked.sum() < 0.5 * len(pts)
    capped = fm.potential(pts, u_max=50.0)
    assert np.all(capped[s.blocked] == 50.0) and np.all(capped <= 50.0)
    # a mass point: only the point obstacle itself is blocked, its neighbourhood is finite (ε-clipped)
    u = fieldmap.total_potential(GOAL + FIG1_OBSTACLES + (1e-4, 0.0), fig1_scene(), "classic")
    assert np.all(np.isfinite(u))
    assert np.isinf(fieldmap.total_potential((GOAL + FIG1_OBSTACLES)[:1], fig1_scene(), "classic")[0])


def test_overlay_grid_400_by_400_is_finite_outside_obstacles():
    scene = mixed_scene()
    X, Y, U = fieldmap.potential_grid(scene, "modified", 400, robot_radius=0.2)
    assert X.shape == Y.shape == U.shape == (400, 400)
    assert X[0, 0] == 0.0 and X[0, -1] == 12.0 and Y[-1, 0] == 10.0
    blocked = fieldmap.FieldMap(scene, "modified", 0.2).sample(np.column_stack([X.ravel(), Y.ravel()])).blocked
    assert np.all(np.isfinite(U.ravel()[~blocked]))
    assert np.all(np.isnan(U.ravel()[blocked]))
    assert 0.01 < blocked.mean() < 0.3


def test_translating_the_world_changes_nothing():
    a = fig1_scene()
    shift = np.array([1.5, -2.0])
    b = a.with_(obstacles=tuple(PointObstacle(id=o.id, position=tuple(np.add(o.position, shift)))
                                for o in a.obstacles),
                targets=(Target("t1", tuple(GOAL + shift), 0.05),))
    pts = _free_starts(6)
    for rep in ("classic", "modified"):
        np.testing.assert_allclose(fieldmap.total_potential(pts + shift, b, rep),
                                   fieldmap.total_potential(pts, a, rep), rtol=1e-12)


# ------------------------------------------------------------------------------------------ errors
def test_bad_input_is_a_robpath_error():
    scene = fig1_scene()
    with pytest.raises(RobpathError, match="repulsion"):
        fieldmap.total_potential(GOAL[None], scene, "vortex")
    with pytest.raises(RobpathError, match="r9"):
        fieldmap.viewpoint(scene, "r9")
    with pytest.raises(RobpathError, match="target"):
        fieldmap.total_potential(GOAL[None], scene.with_(targets=(), robots=()), "classic")
    with pytest.raises(RobpathError, match="resolution"):
        fieldmap.potential_grid(scene, "classic", 1)
    assert fieldmap.check_repulsion("modified-escape") == "modified"


def test_viewpoint_defaults_to_the_first_robot_or_the_first_target():
    v = fieldmap.viewpoint(mixed_scene())
    assert (v.robot_id, v.target_id, v.radius, v.start_xy) == ("a", "t", 0.2, (1.0, 1.0))
    v = fieldmap.viewpoint(mixed_scene().with_(robots=()))
    assert (v.robot_id, v.target_id, v.radius, v.start_xy) == (None, "t", 0.0, None)


# ------------------------------------------------------------------------------ the shipped scenario
def test_fig1_scenario_file_traps_classic_and_lets_modified_arrive():
    from robpath.engine.simulation import Simulation
    from robpath.io import load_scenario

    scene = load_scenario(SCENARIOS / "fig1_classic_trap.yaml")
    assert scene.technique == "classic"
    goal = np.asarray(scene.targets[0].position)
    m = fieldmap.minima_along_line(scene, "classic", span=(-0.99, 0.49))
    assert [round(x.t, 4) for x in m] == [-0.1322]
    classic = Simulation(scene)
    for _ in range(1500):
        classic.step()
    assert not classic.arrived[0]
    np.testing.assert_allclose(classic.pos[0] - goal, CLASSIC_MINIMA[0], atol=5e-3)
    modified = Simulation(scene, technique="modified")
    for _ in range(400):
        modified.step()
    assert modified.arrived[0]
