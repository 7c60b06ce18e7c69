"""More invalid files, checked in-process through the CLI: exit code 2 and the right line and field.

These complement the corpus of ``invalid/`` (which runs one interpreter per file); here the CLI's ``main`` is
called directly so that many more defects cost little time.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from robpath.cli import main

EXTRA = Path(__file__).resolve().parent / "invalid_extra"

EXPECTED: dict[str, tuple[int, str]] = {
    "alias_recursive": (6, 'world.again'),
    "conflicts_enabled_number": (5, 'conflicts.enabled'),
    "conflicts_margin_negative": (5, 'conflicts.margin'),
    "control_character": (3, 'invalid YAML'),
    "field_infinite": (5, 'field.rho0'),
    "group_area_three_numbers": (5, 'robots[0].area'),
    "group_count_float": (6, 'robots[0].count'),
    "group_missing_area": (5, 'robots[0]'),
    "group_unknown_kind": (5, 'robots[0].group'),
    "group_with_id": (5, 'robots[0]'),
    "key_not_text": (5, 'sim'),
    "motion_loop_text": (11, 'obstacles[0].motion.loop'),
    "motion_path_one_point": (8, 'obstacles[0].motion.path'),
    "motion_unknown_key": (9, 'obstacles[0].motion'),
    "obstacle_alpha_negative": (5, 'obstacles[0].alpha'),
    "obstacle_angle_text": (5, 'obstacles[0].angle'),
    "obstacle_circle_radius_zero": (5, 'obstacles[0].radius'),
    "obstacle_l_too_thick": (5, 'obstacles[0].thickness'),
    "obstacle_missing_radius": (6, 'obstacles[1]'),
    "obstacle_missing_type": (5, 'obstacles[0]'),
    "obstacle_pair_three_numbers": (5, 'obstacles[0].center'),
    "obstacle_point_nan": (6, 'obstacles[0].position[1]'),
    "obstacle_polygon_bad_point": (9, 'obstacles[0].points[2]'),
    "obstacle_unknown_key": (5, 'obstacles[0]'),
    "obstacle_wall_one_point": (5, 'obstacles[0].points'),
    "obstacle_wall_thickness_zero": (7, 'obstacles[0].thickness'),
    "obstacle_wall_zero_length": (5, 'obstacles[0].points'),
    "only_comments": (1, 'empty'),
    "robot_defaults_radius_negative": (5, 'robot_defaults.radius'),
    "robot_defaults_unknown_key": (5, 'robot_defaults'),
    "robot_group_key_without_group": (7, 'robots[0]'),
    "robot_heading_text": (7, 'robots[0].heading'),
    "robot_id_blank": (5, 'robots[0].id'),
    "robot_id_number": (5, 'robots[0].id'),
    "robot_max_speed_zero": (5, 'robots[0].max_speed'),
    "robot_missing_id": (5, 'robots[0]'),
    "robot_on_world_edge": (5, 'robots[0].position'),
    "robot_touching_point_obstacle": (7, 'robots[0].position'),
    "sim_dt_zero": (5, 'sim.dt'),
    "sim_seed_negative": (5, 'sim.seed'),
    "tag_set": (4, 'obstacles'),
    "target_default_id_clash": (6, 'targets[1].id'),
    "target_missing_position": (5, 'targets[0]'),
    "target_radius_zero": (7, 'targets[0].radius'),
    "version_text": (2, 'version'),
    "world_not_mapping": (3, 'world'),
    "world_walls_text": (6, 'world.walls'),
    "yaml_tab_indent": (5, 'invalid YAML'),
}


def test_the_table_lists_every_extra_file():
    assert {p.stem for p in EXTRA.glob("*.yaml")} == set(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_cli_refuses_with_line_and_field(name, capsys):
    line, needle = EXPECTED[name]
    assert main(["validate", str(EXTRA / f"{name}.yaml")]) == 2
    captured = capsys.readouterr()
    message = captured.err.strip()
    assert "Traceback" not in message
    assert 1 <= len(message.splitlines()) <= 3, message
    assert f"{name}.yaml:{line}:" in message, message
    assert needle in message, message
    assert captured.out == ""
