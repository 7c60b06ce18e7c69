"""The invalid corpus: `robpath validate` refuses every file with exit 2 and a short message on the right line.

Each file of ``invalid/`` has one defect (its first line says which). The table names the line the message must
point at and a part of the field path it must name, so a message on the wrong line or field fails the test.
The files go through the command line's own entry point (``robpath.cli.main``) in this process; one file also
goes through a real ``python -m robpath validate`` process, for the exit status and the output streams.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from robpath.cli import main

REPO = Path(__file__).resolve().parents[2]
CORPUS = Path(__file__).resolve().parent / "invalid"

# file stem → (line the message names, text the message must contain: the field path, or the kind of problem
# for file-level defects that have no field)
EXPECTED: dict[str, tuple[int, str]] = {
    "conflicts_priority_unknown": (5, 'conflicts.priority'),
    "duplicate_key": (6, 'world'),
    "empty": (1, 'empty'),
    "field_bool_number": (5, 'field.m'),
    "field_nan": (5, 'field.alpha'),
    "field_quoted_number": (5, 'field.delta'),
    "field_unknown_key": (6, 'field'),
    "group_area_reversed": (5, 'robots[0].area'),
    "group_count_zero": (5, 'robots[0].count'),
    "group_generated_id_clash": (6, 'robots[1].id'),
    "group_grid_cannot_fit": (7, 'robots[0]'),
    "group_random_cannot_fit": (6, 'robots[1]'),
    "hardware_unknown_link": (5, 'hardware.link'),
    "merge_key": (5, 'world'),
    "missing_version": (2, 'version'),
    "missing_world": (2, 'world'),
    "motion_speed_missing": (8, 'obstacles[0].motion'),
    "motion_velocity_and_path": (10, 'obstacles[0].motion'),
    "not_utf8": (3, 'UTF-8'),
    "obstacle_center_text": (9, 'obstacles[3].center'),
    "obstacle_default_id_clash": (6, 'obstacles[1]'),
    "obstacle_duplicate_id": (6, 'obstacles[1].id'),
    "obstacle_key_of_other_type": (8, 'obstacles[0]'),
    "obstacle_polygon_self_intersecting": (6, 'obstacles[0].points'),
    "obstacle_polygon_two_points": (5, 'obstacles[0].points'),
    "obstacle_rect_size_negative": (7, 'obstacles[0].size'),
    "obstacle_u_too_thick": (8, 'obstacles[0].thickness'),
    "obstacle_unknown_type": (5, 'obstacles[0].type'),
    "obstacles_not_list": (5, 'obstacles'),
    "robot_duplicate_id": (6, 'robots[1].id'),
    "robot_inside_obstacle": (8, 'robots[1].position'),
    "robot_missing_position": (6, 'robots[1]'),
    "robot_outside_world": (6, 'robots[1].position'),
    "robot_unknown_target": (5, 'robots[0].target'),
    "robots_overlap": (7, 'robots[2].position'),
    "sim_max_steps_float": (5, 'sim.max_steps'),
    "tag_custom": (5, 'targets[0].position'),
    "tag_python_object": (3, 'name'),
    "target_duplicate_id": (6, 'targets[1].id'),
    "target_inside_obstacle": (7, 'targets[0].position'),
    "target_outside_world": (6, 'targets[1].position'),
    "technique_not_text": (4, 'technique'),
    "top_level_list": (2, 'scenario as a mapping'),
    "two_documents": (4, 'invalid YAML'),
    "unknown_top_key": (4, 'techniqe'),
    "version_2": (2, 'version'),
    "world_height_negative": (5, 'world.height'),
    "world_width_missing": (3, 'world'),
    "yaml_syntax": (4, 'invalid YAML'),
}


def _check_message(name: str, message: str) -> None:
    line, needle = EXPECTED[name]
    assert "Traceback" not in message
    assert 1 <= len(message.splitlines()) <= 3, message
    assert f"{name}.yaml:{line}:" in message, message
    assert needle in message, message
    # one message per file, of the form file:line: ...
    assert re.match(rf"^.*{re.escape(name)}\.yaml:\d+: ", message)


def test_the_table_lists_every_corpus_file():
    files = {p.stem for p in CORPUS.glob("*.yaml")}
    assert files == set(EXPECTED)
    assert len(files) >= 45


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_validate_refuses_with_file_line_and_field(name, capsys):
    status = main(["validate", str(CORPUS / f"{name}.yaml")])
    out, err = capsys.readouterr()
    assert status == 2, (out, err)
    assert out == ""
    _check_message(name, err.strip())


def test_the_validate_process_exits_2_with_the_message():
    name = "obstacle_center_text"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(REPO), os.environ.get("PYTHONPATH")])))
    result = subprocess.run([sys.executable, "-m", "robpath", "validate", str(CORPUS / f"{name}.yaml")],
                            capture_output=True, text=True, cwd=REPO, env=env, timeout=300)
    assert result.returncode == 2 and result.stdout == "", (result.stdout, result.stderr)
    _check_message(name, result.stderr.strip())
    assert result.stderr == f"{CORPUS / name}.yaml:9: obstacles[3].center: expected two numbers [x, y], got 'north'\n"
