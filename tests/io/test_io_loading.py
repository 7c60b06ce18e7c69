"""Loading: the line and path of every value, strict keys with suggestions, defaults, default ids, safe YAML."""

from __future__ import annotations

from pathlib import Path

import pytest

from robpath.errors import ScenarioError
from robpath.io import load_scenario, parse_scenario
from robpath.io.yamlnodes import compose, parent_path
from robpath.model import (
    DEFAULT_TECHNIQUE,
    CircleObstacle,
    ConflictParams,
    FieldParams,
    PathMotion,
    PointObstacle,
    RectObstacle,
    RobotDefaults,
    RobotGroup,
    RobotSpec,
    Scenario,
    SimParams,
    Target,
    VelocityMotion,
    World,
)

MINIMAL = "version: 1\nworld: {width: 20, height: 10}\n"

DOCUMENT = """\
version: 1
name: lines
world:
  width: 20
  height: 10
obstacles:
  - {type: rect, center: [5, 5], size: [1, 1]}
  - type: polygon
    points:
      - [10, 1]
      - [12, 1]
      - [11, 3]
robots:
  - id: r1
    position: [2, 8]
targets:
  - {id: t1, position: [18, 8]}
"""


def refused(text: str, **kwargs) -> ScenarioError:
    with pytest.raises(ScenarioError) as caught:
        parse_scenario(text, "doc.yaml", **kwargs)
    return caught.value


# --- lines and paths ---------------------------------------------------------------------------------------------

def test_every_path_has_the_line_of_its_value():
    _, lines = compose(DOCUMENT, "doc.yaml")
    expected = {
        "": 1, "version": 1, "name": 2, "world": 4, "world.width": 4, "world.height": 5,
        "obstacles": 7, "obstacles[0]": 7, "obstacles[0].center": 7, "obstacles[0].center[1]": 7,
        "obstacles[1]": 8, "obstacles[1].points": 10, "obstacles[1].points[0]": 10, "obstacles[1].points[2]": 12,
        "obstacles[1].points[2][0]": 12, "robots[0].id": 14, "robots[0].position": 15, "targets[0].position": 17,
    }
    assert {path: lines.values[path] for path in expected} == expected


def test_keys_have_their_own_line_where_a_block_value_starts_below():
    _, lines = compose(DOCUMENT, "doc.yaml")
    assert lines.keys["world"] == 3 and lines.values["world"] == 4
    assert lines.keys["obstacles[1].points"] == 9 and lines.values["obstacles[1].points"] == 10


def test_a_missing_path_falls_back_to_its_nearest_ancestor():
    _, lines = compose(DOCUMENT, "doc.yaml")
    assert lines.line_of("obstacles[0].angle") == 7
    assert lines.line_of("robots[0].heading", at_key=True) == 14
    assert lines.line_of("sim.dt") == 1


@pytest.mark.parametrize("path, parent", [
    ("obstacles[3].center", "obstacles[3]"), ("obstacles[3]", "obstacles"), ("obstacles", ""),
    ("a.b[2][0]", "a.b[2]"), ("", ""),
])
def test_parent_path(path, parent):
    assert parent_path(path) == parent


@pytest.mark.parametrize("change, line, path", [
    (("[5, 5], size", "north, size"), 7, "obstacles[0].center"),
    (("[12, 1]", "[12, .nan]"), 11, "obstacles[1].points[1][1]"),
    (("  height: 10", "  height: -1"), 5, "world.height"),
    (("[2, 8]", "[2, 8, 3]"), 15, "robots[0].position"),
    (("id: t1", "id: ''"), 17, "targets[0].id"),
])
def test_errors_name_the_line_and_path_of_the_bad_value(change, line, path):
    error = refused(DOCUMENT.replace(*change))
    assert (error.file, error.line, error.path) == ("doc.yaml", line, path)
    assert str(error).startswith(f"doc.yaml:{line}: {path}: expected ")


def test_message_says_what_was_expected_and_what_was_found():
    error = refused(DOCUMENT.replace("[5, 5], size", "north, size"))
    assert str(error) == "doc.yaml:7: obstacles[0].center: expected two numbers [x, y], got 'north'"


# --- strict keys --------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("text, message", [
    (MINIMAL + "obstacles:\n  - {type: circle, centre: [1, 1], radius: 1}\n",
     "doc.yaml:4: obstacles[0]: unknown key 'centre'; did you mean 'center'?"),
    (MINIMAL + "feild: {}\n", "doc.yaml:3: unknown key 'feild'; did you mean 'field'?"),
    (MINIMAL + "sim: {Seed: 3}\n", "doc.yaml:3: sim: unknown key 'Seed'; did you mean 'seed'?"),
    (MINIMAL + "conflicts: {priority: lower_id}\n",
     "doc.yaml:3: conflicts.priority: expected one of closer-to-target | lower-id | farther-from-target, "
     "got 'lower_id'; did you mean 'lower-id'?"),
])
def test_did_you_mean(text, message):
    assert str(refused(text)) == message


def test_an_unknown_key_without_a_close_match_lists_the_keys():
    message = str(refused(MINIMAL + "targets:\n  - {position: [1, 1], colour: red}\n"))
    assert message == "doc.yaml:4: targets[0]: unknown key 'colour'; a target takes: id, position, radius"


def test_motion_keys_depend_on_the_kind():
    base = MINIMAL + "obstacles:\n  - {type: point, position: [1, 1], motion: %s}\n"
    assert "expected either velocity or path" in str(refused(base % "{velocity: [1, 0], loop: true}"))
    assert "missing required key 'path'" in str(refused(base % "{speed: 1}"))
    assert "expected a motion" in str(refused(base % "{}"))


def test_group_and_robot_keys_are_told_apart():
    assert "belongs to a group entry" in str(refused(MINIMAL + "robots:\n  - {id: a, position: [1, 1], area: 3}\n"))
    assert "'position' belongs to an explicit robot" in str(
        refused(MINIMAL + "robots:\n  - {group: grid, count: 2, area: [0, 0, 5, 5], position: [1, 1]}\n"))


def test_hardware_section_is_checked_and_kept_as_plain_data():
    assert "hardware.bind" in str(refused(MINIMAL + "hardware: {bind: 'no port here:x'}\n"))
    assert "did you mean 'watchdog'" in str(refused(MINIMAL + "hardware: {watchdg: 0.5}\n"))
    scenario = parse_scenario(MINIMAL + "hardware: {link: udp, watchdog: 0.5}\n")
    assert scenario.hardware == {"link": "udp", "watchdog": 0.5}


# --- types and values ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("section, value", [
    ("world: {width: true, height: 10}", "true"), ("world: {width: '20', height: 10}", "'20'"),
    ("world: {width: .inf, height: 10}", ".inf"), ("world: {width: 0, height: 10}", "0"),
    ("world: {width: 1e3, height: 10}", "'1e3'"),
])
def test_numbers_are_finite_positive_numbers_not_text_or_booleans(section, value):
    message = str(refused(f"version: 1\n{section}\n"))
    assert message.startswith("doc.yaml:2: world.width: expected ")
    assert f"got {value}" in message


@pytest.mark.parametrize("version, shown", [("2", "2"), ("'1'", "'1'"), ("true", "true"), ("1.0", "1.0")])
def test_version_must_be_one(version, shown):
    message = str(refused(f"version: {version}\nworld: {{width: 1, height: 1}}\n"))
    assert message.startswith(f"doc.yaml:1: version: unsupported version {shown}; supported: 1")


def test_version_is_checked_before_anything_else():
    assert "unsupported version 3" in str(refused("version: 3\nworld: {wide: 3}\nextras: 1\n"))


def test_margin_may_be_null_or_a_number():
    assert parse_scenario(MINIMAL + "conflicts: {margin: null}\n").conflicts.margin is None
    assert parse_scenario(MINIMAL + "conflicts: {margin: 0}\n").conflicts.margin == 0.0
    assert "expected a number >= 0 or null, got 'none'" in str(refused(MINIMAL + "conflicts: {margin: none}\n"))


def test_known_techniques_are_enforced_with_a_suggestion():
    known = ["classic", "modified", "modified-escape"]
    assert parse_scenario(MINIMAL + "technique: classic\n", known_techniques=known).technique == "classic"
    message = str(refused(MINIMAL + "technique: clasic\n", known_techniques=known))
    assert message == ("doc.yaml:3: technique: expected a known technique (classic | modified | modified-escape), "
                       "got 'clasic'; did you mean 'classic'?")


def test_any_technique_name_is_accepted_without_a_registry():
    assert parse_scenario(MINIMAL + "technique: my-own\n").technique == "my-own"


def test_the_default_technique_is_not_checked_against_the_registry():
    assert parse_scenario(MINIMAL, known_techniques=["classic"]).technique == DEFAULT_TECHNIQUE


# --- defaults -----------------------------------------------------------------------------------------------------

def test_missing_sections_take_the_dataclass_defaults():
    scenario = parse_scenario(MINIMAL)
    assert scenario == Scenario(world=World(20.0, 10.0))
    assert (scenario.field, scenario.sim, scenario.conflicts, scenario.robot_defaults) == (
        FieldParams(), SimParams(), ConflictParams(), RobotDefaults())
    assert scenario.name == "" and scenario.technique == DEFAULT_TECHNIQUE
    assert scenario.obstacles == scenario.robots == scenario.targets == ()


def test_empty_sections_take_the_defaults_too():
    text = MINIMAL + "field:\nsim:\nobstacles:\nrobots:\ntargets:\n"
    assert parse_scenario(text) == Scenario(world=World(20.0, 10.0))


def test_missing_keys_take_their_defaults():
    scenario = parse_scenario(MINIMAL + "field: {alpha: 3}\nrobot_defaults: {radius: 0}\n"
                                        "obstacles:\n  - {type: rect, center: [5, 5], size: [1, 2]}\n")
    assert scenario.field == FieldParams(alpha=3.0)
    assert scenario.robot_defaults == RobotDefaults(radius=0.0)
    assert scenario.obstacles == (RectObstacle(id="o1", center=(5.0, 5.0), size=(1.0, 2.0)),)


def test_ints_in_float_fields_become_floats():
    scenario = parse_scenario(MINIMAL + "field: {m: 2}\nrobots:\n  - {id: a, position: [1, 1], heading: 90}\n")
    assert type(scenario.world.width) is float and type(scenario.field.m) is float
    assert type(scenario.robots[0].position[0]) is float and type(scenario.robots[0].heading) is float
    assert type(scenario.sim.max_steps) is int


def test_default_ids_follow_file_order():
    scenario = parse_scenario(MINIMAL + """\
obstacles:
  - {type: point, position: [1, 1]}
  - {id: wall, type: point, position: [2, 2]}
  - {type: circle, center: [5, 5], radius: 1}
targets:
  - {position: [15, 5]}
  - {id: home, position: [18, 5]}
  - {position: [15, 8]}
""")
    assert [o.id for o in scenario.obstacles] == ["o1", "wall", "o3"]
    assert [t.id for t in scenario.targets] == ["t1", "home", "t3"]


def test_nearest_target_is_not_resolved_at_load():
    scenario = parse_scenario(MINIMAL + "robots:\n  - {id: a, position: [1, 1]}\n"
                                        "  - {group: grid, count: 2, area: [1, 5, 5, 9]}\n"
                                        "targets:\n  - {position: [15, 5]}\n")
    assert scenario.robots[0] == RobotSpec(id="a", position=(1.0, 1.0))
    assert scenario.robots[0].target is None and scenario.robots[1].target is None
    assert scenario.robots[1] == RobotGroup(kind="grid", count=2, area=(1.0, 5.0, 5.0, 9.0))


def test_robot_parameters_left_out_stay_none():
    robot = parse_scenario(MINIMAL + "robots:\n  - {id: a, position: [1, 1], max_speed: 0.5}\n").robots[0]
    assert (robot.radius, robot.max_speed, robot.max_turn_rate, robot.sensor_range) == (None, 0.5, None, None)


def test_a_full_example_loads_into_the_model():
    scenario = parse_scenario(MINIMAL + """\
obstacles:
  - {type: circle, center: [5, 5], radius: 1, alpha: 2, motion: {velocity: [0.5, 0]}}
  - type: point
    position: [8, 2]
    motion: {path: [[8, 2], [9, 2]], speed: 0.4}
targets:
  - {id: goal, position: [18, 8], radius: 0.5}
""")
    assert scenario.obstacles == (
        CircleObstacle(id="o1", alpha=2.0, motion=VelocityMotion((0.5, 0.0)), center=(5.0, 5.0), radius=1.0),
        PointObstacle(id="o2", motion=PathMotion(((8.0, 2.0), (9.0, 2.0)), 0.4, True), position=(8.0, 2.0)),
    )
    assert scenario.targets == (Target("goal", (18.0, 8.0), 0.5),)


# --- semantics ----------------------------------------------------------------------------------------------------

def test_robot_radius_comes_from_the_robot_or_the_defaults():
    text = MINIMAL + "robot_defaults: {radius: %s}\nrobots:\n  - {id: a, position: [0.5, 5]%s}\n"
    assert parse_scenario(text % ("0.5", ""))
    assert "radius 0.6" in str(refused(text % ("0.6", "")))
    assert parse_scenario(text % ("0.6", ", radius: 0.4"))


def test_point_robots_may_sit_close_together():
    text = MINIMAL + "robot_defaults: {radius: 0}\nrobots:\n  - {id: a, position: [1, 1]}\n" \
                     "  - {id: b, position: [1.001, 1]}\n"
    assert len(parse_scenario(text).robots) == 2


def test_a_group_that_cannot_fit_is_refused_on_its_line():
    error = refused(MINIMAL + "robots:\n  - {id: a, position: [1, 1]}\n"
                              "  - group: grid\n    count: 400\n    area: [0, 0, 4, 4]\n")
    assert (error.line, error.path) == (5, "robots[1]")
    assert "expected room for 400 robots" in error.message


def test_a_point_robot_grid_over_an_obstacle_is_refused_quickly():
    error = refused(MINIMAL + "obstacles:\n  - {type: rect, center: [5, 5], size: [8, 8]}\n"
                              "robots:\n  - {group: grid, count: 10, area: [2, 2, 8, 8], radius: 0}\n")
    assert (error.line, error.path) == (6, "robots[0]")


def test_target_of_a_group_must_exist():
    error = refused(MINIMAL + "robots:\n  - {group: grid, count: 2, area: [1, 1, 5, 5], target: hom}\n"
                              "targets:\n  - {id: home, position: [15, 5]}\n")
    assert (error.line, error.path) == (4, "robots[0].target")
    assert error.message == "expected a target id (one of 'home'), got 'hom'; did you mean 'home'?"


def test_groups_clashing_ids_are_refused_at_the_later_group():
    error = refused(MINIMAL + "robots:\n  - {group: grid, count: 2, area: [1, 1, 5, 5], id_prefix: a}\n"
                              "  - {group: grid, count: 2, area: [10, 1, 15, 5], id_prefix: a}\n")
    assert (error.line, error.path) == (5, "robots[1].id_prefix")


# --- safe YAML ----------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("value", [
    "!!python/object/apply:os.system ['echo owned']", "!!python/name:os.system", "!!binary aGVsbG8=",
    "!point [1, 2]", "!!omap [{a: 1}]",
])
def test_tags_are_not_allowed(value):
    message = str(refused(MINIMAL + f"name: {value}\n"))
    assert message.startswith("doc.yaml:3: name: expected a plain YAML value, got the tag")
    assert "tags are not allowed" in message


def test_explicit_standard_scalar_tags_are_fine():
    assert parse_scenario(MINIMAL + "name: !!str 42\n").name == "42"


def test_an_alias_bomb_is_refused():
    layers = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    layers += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 8)]
    message = str(refused("version: 1\n" + "\n".join(layers) + "\n"))
    assert "aliases that expand to more than" in message


def test_aliases_are_followed():
    text = "version: 1\nsize: &s 20\nworld: {width: *s, height: *s}\n"
    assert "unknown key 'size'" in str(refused(text))


def test_a_date_is_text_not_a_date_object():
    assert parse_scenario(MINIMAL + "name: 2024-05-01\n").name == "2024-05-01"


def test_deep_nesting_is_refused_without_a_traceback():
    message = str(refused("version: 1\nname: " + "[" * 600 + "]" * 600 + "\n"))
    assert "nested too deeply" in message


# --- files --------------------------------------------------------------------------------------------------------

def test_load_reports_a_missing_file(tmp_path: Path):
    with pytest.raises(ScenarioError, match=r"missing\.yaml: cannot read the file"):
        load_scenario(tmp_path / "missing.yaml")


def test_load_reports_a_folder(tmp_path: Path):
    with pytest.raises(ScenarioError, match="cannot read the file"):
        load_scenario(tmp_path)


def test_load_accepts_a_byte_order_mark(tmp_path: Path):
    path = tmp_path / "bom.yaml"
    path.write_bytes(b"\xef\xbb\xbf" + MINIMAL.encode())
    assert load_scenario(path).world == World(20.0, 10.0)


def test_load_names_the_file_in_messages(tmp_path: Path):
    path = tmp_path / "bad.yaml"
    path.write_text(MINIMAL + "sim: {dt: -1}\n", encoding="utf-8")
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    assert str(caught.value) == f"{path}:3: sim.dt: expected a number > 0, got -1"


# --- the tables and in-memory checks -------------------------------------------------------------------------------

def test_every_obstacle_type_of_the_model_has_a_row_in_the_schema():
    from robpath.io.schema import OBSTACLE_KEYS
    from robpath.model import OBSTACLE_TYPES

    assert set(OBSTACLE_KEYS) == set(OBSTACLE_TYPES)


def test_a_scenario_made_in_memory_is_checked_without_lines():
    from robpath.io.checks import check_scenario

    scenario = Scenario(world=World(10.0, 10.0), robots=(RobotSpec("a", (20.0, 1.0)),))
    with pytest.raises(ScenarioError) as caught:
        check_scenario(scenario)
    assert str(caught.value).startswith("robots[0].position: expected a position inside the world")
    check_scenario(Scenario(world=World(10.0, 10.0), robots=(RobotSpec("a", (2.0, 1.0)),)))


def test_numbers_so_large_that_geometry_would_overflow_are_refused():
    error = refused(MINIMAL + "obstacles:\n  - {type: wall, points: [[0, 0], [1.0e+300, 1.0e+300]]}\n")
    assert (error.line, error.path) == (4, "obstacles[0].points[1][0]")
    assert error.message == "expected a number between -1e+09 and 1e+09, got 1e+300"
