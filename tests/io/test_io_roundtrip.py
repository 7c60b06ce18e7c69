"""Saving writes the format back: ``parse(dump(s)) == s`` exactly, for handmade and for random valid scenarios."""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robpath.io import dump_scenario, load_scenario, parse_scenario, save_scenario, scenario_to_dict
from robpath.model import (
    GROUP_KINDS,
    OBSTACLE_TYPES,
    PRIORITY_RULES,
    CircleObstacle,
    ConflictParams,
    FieldParams,
    LObstacle,
    PathMotion,
    PointObstacle,
    PolygonObstacle,
    RectObstacle,
    RobotDefaults,
    RobotGroup,
    RobotSpec,
    Scenario,
    SimParams,
    Target,
    UObstacle,
    VelocityMotion,
    WallObstacle,
    World,
)

# Layout of the random worlds (metres): explicit robots on a coarse grid at the bottom, groups above them, a strip
# of targets, and one obstacle per 10 m cell at the top, so that a valid scenario is valid by construction.
ROBOT_SPACING = 2.0          # explicit robots are this far apart and at most 0.45 m in radius
GRID_AREA = (2.0, 22.0, 40.0, 30.0)
RANDOM_AREA = (50.0, 22.0, 88.0, 30.0)
TARGET_Y = (34.0, 38.0)
OBSTACLE_ROW_Y = 55.0
CELL = 10.0

finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
positive = st.floats(0.0, 1e6, exclude_min=True, allow_nan=False, allow_infinity=False)
non_negative = st.floats(0.0, 1e6, allow_nan=False, allow_infinity=False)
small_radius = st.floats(0.0, 0.45)
text = st.text(st.characters(exclude_categories=("Cs",)), max_size=30)
optional = st.none().__or__


def label(suffix: str):
    """Non-blank ids that never equal a generated group id (those end in '-<digits>')."""
    return text.map(lambda t: f"{t[:6]}#{suffix}")


@st.composite
def motions(draw, width: float, height: float):
    kind = draw(st.sampled_from(["none", "velocity", "path"]))
    if kind == "none":
        return None
    if kind == "velocity":
        return VelocityMotion((draw(finite), draw(finite)))
    point = st.tuples(st.floats(0, width), st.floats(0, height))
    return PathMotion(tuple(draw(st.lists(point, min_size=2, max_size=5))), draw(positive), draw(st.booleans()))


@st.composite
def obstacles(draw, index: int, type_name: str, width: float, height: float):
    cx, cy = index * CELL + CELL / 2, OBSTACLE_ROW_Y
    common = {"id": draw(label(f"o{index}")), "alpha": draw(optional(non_negative)),
              "motion": draw(motions(width, height))}
    offset = st.floats(-1.0, 1.0)
    center = (cx + draw(offset), cy + draw(offset))
    angle = draw(st.floats(-720, 720))
    if type_name == "rect":
        return RectObstacle(**common, center=center, size=(draw(st.floats(0.1, 6)), draw(st.floats(0.1, 6))),
                            angle=angle)
    if type_name == "circle":
        return CircleObstacle(**common, center=center, radius=draw(st.floats(0.01, 4)))
    if type_name == "point":
        return PointObstacle(**common, position=center)
    if type_name == "polygon":
        # star-shaped around the centre with increasing angles: always simple
        k = draw(st.integers(3, 8))
        step = 2 * math.pi / k
        points = []
        for j in range(k):
            theta = j * step + draw(st.floats(0, 0.5)) * step
            r = draw(st.floats(0.5, 4))
            points.append((cx + r * math.cos(theta), cy + r * math.sin(theta)))
        return PolygonObstacle(**common, points=tuple(points))
    if type_name == "wall":
        n = draw(st.integers(2, 4))
        points = tuple((cx - 4 + j * 8 / (n - 1), cy + draw(st.floats(-4, 4))) for j in range(n))
        return WallObstacle(**common, points=points, thickness=draw(st.floats(0.01, 1)))
    size = (draw(st.floats(1, 8)), draw(st.floats(1, 8)))
    thickness = draw(st.floats(0.01, 0.99)) * min(size) / 2
    cls = UObstacle if type_name == "u" else LObstacle
    return cls(**common, center=center, size=size, thickness=thickness, angle=angle)


def robot_params(draw) -> dict:
    return {"radius": draw(optional(small_radius)), "max_speed": draw(optional(positive)),
            "max_turn_rate": draw(optional(positive)), "sensor_range": draw(optional(positive))}


@st.composite
def scenarios(draw) -> Scenario:
    width, height = draw(st.floats(90, 300)), draw(st.floats(70, 200))
    world = World(width, height, draw(st.booleans()))
    kinds = draw(st.lists(st.sampled_from(sorted(OBSTACLE_TYPES)), max_size=8))
    obstacle_list = tuple(draw(obstacles(i, kind, width, height)) for i, kind in enumerate(kinds))

    target_list = tuple(
        Target(draw(label(f"t{i}")), (draw(st.floats(2, 88)), draw(st.floats(*TARGET_Y))), draw(positive))
        for i in range(draw(st.integers(0, 4))))
    target_ids = [t.id for t in target_list]
    target_of = (lambda: draw(optional(st.sampled_from(target_ids)))) if target_ids else (lambda: None)

    cells = draw(st.lists(st.tuples(st.integers(0, 39), st.integers(0, 8)), unique=True, max_size=12))
    robots: list = [
        RobotSpec(draw(label(f"r{i}")), (2 + ROBOT_SPACING * a, 2 + ROBOT_SPACING * b), draw(finite), target_of(),
                  **robot_params(draw))
        for i, (a, b) in enumerate(cells)]
    for kind, area in zip(GROUP_KINDS, (GRID_AREA, RANDOM_AREA)):
        if draw(st.booleans()):
            group = RobotGroup(kind, draw(st.integers(1, 10)), area, draw(finite),
                               draw(st.sampled_from([None, f"{kind}-"])), target_of(),
                               **{**robot_params(draw), "radius": draw(optional(st.floats(0.0, 0.3)))})
            robots.insert(draw(st.integers(0, len(robots))), group)

    return Scenario(
        world=world, name=draw(text), description=draw(text | text.map(lambda t: t + "\nsecond line\n")),
        technique=draw(text.filter(str.strip)),
        field=FieldParams(draw(positive), draw(positive), draw(non_negative), draw(positive), draw(non_negative),
                          draw(positive), draw(non_negative), draw(positive)),
        sim=SimParams(draw(positive), draw(st.integers(1, 10 ** 9)), draw(st.integers(0, 2 ** 64))),
        conflicts=ConflictParams(draw(st.booleans()), draw(st.sampled_from(PRIORITY_RULES)), draw(positive),
                                 draw(optional(non_negative))),
        robot_defaults=RobotDefaults(draw(small_radius), draw(positive), draw(positive), draw(positive)),
        obstacles=obstacle_list, robots=tuple(robots), targets=target_list)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenarios())
def test_random_scenarios_survive_dump_and_parse_and_save_and_load(scenario):
    text_out = dump_scenario(scenario)
    assert parse_scenario(text_out) == scenario
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "scenario.yaml"
        save_scenario(scenario, path)
        assert load_scenario(path) == scenario
        assert path.read_text(encoding="utf-8") == text_out


EXAMPLE = """\
version: 1
name: Example
description: |
  Two lines
  of text.
world: {width: 50, height: 40}
technique: classic
conflicts: {margin: 0.5}
obstacles:
  - {type: rect, center: [10, 10], size: [4, 2], angle: 30}
  - {type: wall, points: [[20, 5], [20, 15]], thickness: 0.3, alpha: 2}
  - type: circle
    center: [30, 30]
    radius: 1
    motion: {path: [[30, 30], [35, 30]], speed: 0.4, loop: false}
robots:
  - {id: r1, position: [5, 5], heading: 90, target: t1, radius: 0.3}
  - {group: grid, count: 4, area: [2, 20, 10, 28]}
targets:
  - {id: t1, position: [45, 35], radius: 1.5}
"""


def test_every_section_is_written_explicitly_in_the_format_order():
    data = scenario_to_dict(parse_scenario(EXAMPLE))
    assert list(data) == ["version", "name", "description", "world", "technique", "field", "sim", "conflicts",
                          "robot_defaults", "obstacles", "robots", "targets"]
    assert data["field"] == {"delta": 1.0, "m": 2.0, "alpha": 1.0, "rho0": 2.0, "n": 2.0, "length_scale": 1.0,
                             "robot_alpha": 1.0, "robot_rho0": 1.0, "robot_vortex": 4.0,
                             "robot_bounded_push": True, "robot_horizon": 1.5}
    assert data["sim"] == {"dt": 0.05, "max_steps": 20000, "seed": 0, "settle": True}
    assert data["conflicts"] == {"enabled": True, "priority": "closer-to-target", "horizon": 2.0, "margin": 0.5,
                                 "give_way": True}


def test_entries_are_plain_data_with_ids_and_no_none_parameters():
    data = scenario_to_dict(parse_scenario(EXAMPLE))
    assert data["obstacles"][0] == {"type": "rect", "id": "o1", "center": [10.0, 10.0], "size": [4.0, 2.0],
                                    "angle": 30.0}
    assert data["obstacles"][1]["alpha"] == 2.0
    assert data["obstacles"][2]["motion"] == {"path": [[30.0, 30.0], [35.0, 30.0]], "speed": 0.4, "loop": False}
    assert data["robots"] == [
        {"id": "r1", "position": [5.0, 5.0], "heading": 90.0, "target": "t1", "radius": 0.3},
        {"group": "grid", "count": 4, "area": [2.0, 20.0, 10.0, 28.0], "heading": 0.0},
    ]
    assert data["targets"] == [{"id": "t1", "position": [45.0, 35.0], "radius": 1.5}]


def test_margin_null_is_written_as_null():
    text_out = dump_scenario(parse_scenario("version: 1\nworld: {width: 5, height: 5}\n"))
    assert "  margin: null\n" in text_out
    assert "hardware" not in text_out and "description" not in text_out


def test_hardware_is_written_only_when_set():
    scenario = parse_scenario(EXAMPLE).with_(hardware={"link": "rosbridge", "robots": {"r1": "/tb3_0"}})
    assert scenario_to_dict(scenario)["hardware"] == {"link": "rosbridge", "robots": {"r1": "/tb3_0"}}
    assert parse_scenario(dump_scenario(scenario)) == scenario
    assert "hardware" not in scenario_to_dict(scenario.with_(hardware=None))


def test_the_text_looks_like_the_format_document():
    text_out = dump_scenario(parse_scenario(EXAMPLE))
    assert text_out.startswith("version: 1\nname: Example\ndescription: |\n  Two lines\n  of text.\n\nworld:\n")
    assert "\n  - type: rect\n    id: o1\n    center: [10.0, 10.0]\n" in text_out
    assert "    points: [[20.0, 5.0], [20.0, 15.0]]\n" in text_out
    assert "\nrobots:\n  - id: r1\n" in text_out
    assert yaml.safe_load(text_out)["world"] == {"width": 50.0, "height": 40.0, "walls": True}


def test_floats_keep_full_precision():
    scenario = parse_scenario(EXAMPLE)
    tricky = scenario.with_(sim=SimParams(dt=0.1 + 0.2, max_steps=7, seed=2 ** 70),
                            field=FieldParams(delta=1e-300, m=1 / 3, alpha=123456789.00000001, rho0=5e-324))
    assert parse_scenario(dump_scenario(tricky)) == tricky


def test_text_with_trailing_line_breaks_survives():
    scenario = parse_scenario(EXAMPLE)
    for description in ["a\n\n", "a\n\n\n", "\n", "  indented\nfirst", "tab\there\n", "\u2028odd\x85breaks", "é ✓"]:
        changed = scenario.with_(description=description, name=description)
        assert parse_scenario(dump_scenario(changed)) == changed


def test_groups_stay_groups():
    scenario = parse_scenario(EXAMPLE)
    again = parse_scenario(dump_scenario(scenario))
    assert isinstance(again.robots[1], RobotGroup) and again.robots[1].count == 4
