"""The ellipse kind: its outline's error against the true ellipse, the file format, and a run around one."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point

from robpath.engine.geometry import build_geometry
from robpath.engine.report import metrics_dict, run_to_end
from robpath.engine.simulation import Simulation
from robpath.errors import ScenarioError
from robpath.io import dump_scenario, load_scenario, parse_scenario
from robpath.model import World
from robpath.model.obstacles import KINDS, translated
from robpath.model.obstacles.ellipse import TOLERANCE, EllipseObstacle


def true_distance(e: EllipseObstacle, xy) -> float:
    """Distance from ``xy`` to the ellipse's curve, by dense sampling (slow reference: its own error is below
    max(a, b) · (π / 20000)² / 2, under 1e-7 m here)."""
    a, b = e.semi_axes
    t = np.linspace(0.0, 2 * math.pi, 40000, endpoint=False)
    c, s = math.cos(math.radians(e.angle)), math.sin(math.radians(e.angle))
    x, y = a * np.cos(t), b * np.sin(t)
    px, py = e.center[0] + c * x - s * y, e.center[1] + s * x + c * y
    return float(np.min(np.hypot(px - xy[0], py - xy[1])))


def inside_true(e: EllipseObstacle, xy) -> bool:
    c, s = math.cos(math.radians(e.angle)), math.sin(math.radians(e.angle))
    dx, dy = xy[0] - e.center[0], xy[1] - e.center[1]
    u, v = c * dx + s * dy, -s * dx + c * dy
    return (u / e.semi_axes[0]) ** 2 + (v / e.semi_axes[1]) ** 2 <= 1.0


def test_the_ellipse_is_a_registered_kind():
    assert KINDS["ellipse"] is EllipseObstacle


@settings(max_examples=40, deadline=None)
@given(a=st.floats(0.2, 30.0), b=st.floats(0.2, 30.0), angle=st.floats(-180.0, 180.0),
       direction=st.floats(0.0, 2 * math.pi), gap=st.floats(0.0, 5.0))
def test_outline_distance_is_short_of_the_true_one_by_at_most_the_tolerance(a, b, angle, direction, gap):
    e = EllipseObstacle(id="e", center=(3.0, -2.0), semi_axes=(a, b), angle=angle)
    region = e.region()
    # a point outside the polygon, ``gap`` beyond it along ``direction`` from the centre
    reach = 1.01 * max(a, b) / math.cos(math.pi / 16) + gap
    xy = (3.0 + reach * math.cos(direction), -2.0 + reach * math.sin(direction))
    measured = region.exterior.distance(Point(xy))
    true = true_distance(e, xy)
    assert -1e-6 <= true - measured <= TOLERANCE + 1e-6


@settings(max_examples=30, deadline=None)
@given(a=st.floats(0.2, 30.0), b=st.floats(0.2, 30.0), angle=st.floats(-180.0, 180.0),
       u=st.floats(-1.0, 1.0), v=st.floats(-1.0, 1.0))
def test_the_outline_holds_the_whole_ellipse(a, b, angle, u, v):
    e = EllipseObstacle(id="e", center=(0.0, 0.0), semi_axes=(a, b), angle=angle)
    c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
    x, y = u * a * 0.999, v * b * 0.999
    xy = (c * x - s * y, s * x + c * y)
    if inside_true(e, xy):
        assert e.region().covers(Point(xy))


def test_engine_edges_are_the_outline():
    e = EllipseObstacle(id="e", center=(5.0, 5.0), semi_axes=(2.0, 1.0), angle=30.0)
    g = build_geometry([e], World(10, 10, walls=False), 1.0)
    ring = np.asarray(e.region().exterior.coords)
    assert len(g.a) == len(ring) - 1 and bool(g.solid[0])
    np.testing.assert_array_equal(g.a, ring[:-1])
    np.testing.assert_array_equal(g.b, ring[1:])


def test_moves_by_its_centre():
    e = EllipseObstacle(id="e", center=(5.0, 5.0), semi_axes=(2.0, 1.0))
    assert translated(e, 1.0, -2.0).center == (6.0, 3.0)
    assert e.reference_point() == (5.0, 5.0)


ELLIPSE_FILE = """\
version: 1
world: {width: 30, height: 20, walls: false}
obstacles:
  - {type: ellipse, id: egg, center: [15, 10], semi_axes: [4, 2.5], angle: 20}
robots:
  - {id: r1, position: [3, 10.4], target: t1}
targets:
  - {id: t1, position: [27, 10]}
"""


def test_saved_and_loaded_the_same(tmp_path):
    scenario = parse_scenario(ELLIPSE_FILE, "egg.yaml")
    (egg,) = scenario.obstacles
    assert egg == EllipseObstacle(id="egg", center=(15.0, 10.0), semi_axes=(4.0, 2.5), angle=20.0)
    text = dump_scenario(scenario)
    assert "type: ellipse" in text and "semi_axes:" in text
    assert parse_scenario(text, "again.yaml") == scenario


@pytest.mark.parametrize("entry, message", [
    ("{type: ellipse, center: [15, 10]}", "missing required key 'semi_axes'"),
    ("{type: ellipse, center: [15, 10], semi_axes: [4, 0]}", "expected two numbers > 0 [w, h]"),
    ("{type: ellipse, center: [15, 10], semi_axes: [4, 2], radius: 3}", "unknown key 'radius'"),
])
def test_bad_ellipses_are_refused_on_their_line(entry, message):
    text = ELLIPSE_FILE.replace("{type: ellipse, id: egg, center: [15, 10], semi_axes: [4, 2.5], angle: 20}", entry)
    with pytest.raises(ScenarioError) as err:
        parse_scenario(text, "egg.yaml")
    assert message in str(err.value) and "egg.yaml:4" in str(err.value)


def test_a_robot_goes_round_it_without_touching_it(tmp_path):
    path = tmp_path / "egg.yaml"
    path.write_text(ELLIPSE_FILE)
    scenario = load_scenario(path)
    sim = Simulation(scenario)
    record: list = []
    wall = run_to_end(sim, 3000, record=record)
    metrics = metrics_dict(sim, "egg", wall)
    assert metrics["all_arrived"] and metrics["collisions"] == {"robot_obstacle": 0, "robot_robot": 0}
    (egg,) = scenario.obstacles
    radius = scenario.robot_defaults.radius
    positions = np.concatenate([pos for _, pos, _ in record[::10]])
    # against the true ellipse, not only the outline the engine measures
    assert all(not inside_true(egg, p) and true_distance(egg, p) > radius for p in positions)
