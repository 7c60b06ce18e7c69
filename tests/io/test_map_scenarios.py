"""A map in a scenario: loading it relative to the scenario, saving elsewhere, the checks, and ``robpath import``."""

import shutil
from pathlib import Path

import numpy as np
import pytest

from robpath.cli import main
from robpath.errors import ScenarioError
from robpath.io import dump_scenario, load_scenario, parse_scenario, save_scenario
from robpath.model import MapObstacle, RobotGroup

DATA = Path(__file__).resolve().parent.parent / "data" / "movingai"

SCENARIO = """version: 1
world: {width: 4, height: 4}
obstacles:
  - {type: map, file: maps/loop.map, cell_size: 1}
  - {type: circle, center: [0.5, 2.0], radius: 0.1}
robots:
  - {id: a, position: [0.5, 3.5], radius: 0.3, target: t}
targets:
  - {id: t, position: [3.5, 0.5], radius: 0.3}
"""


@pytest.fixture
def folder(tmp_path):
    (tmp_path / "maps").mkdir()
    shutil.copy(DATA / "loop.map", tmp_path / "maps" / "loop.map")
    (tmp_path / "s.yaml").write_text(SCENARIO)
    return tmp_path


def test_the_map_is_found_next_to_the_scenario_and_kept_as_a_raster(folder):
    scenario = load_scenario(folder / "s.yaml")
    obstacle = scenario.obstacles[0]
    assert isinstance(obstacle, MapObstacle) and obstacle.file == "maps/loop.map"
    assert obstacle.grid.occupied.sum() == 4 and obstacle.grid.size == (4.0, 4.0)
    assert obstacle.grid.source == str(folder / "maps" / "loop.map")


def test_save_round_trip_and_a_save_elsewhere_points_at_the_same_map(folder):
    scenario = load_scenario(folder / "s.yaml")
    assert parse_scenario(dump_scenario(scenario), str(folder / "again.yaml")) == scenario
    (folder / "deeper" / "still").mkdir(parents=True)
    target = folder / "deeper" / "still" / "copy.yaml"
    save_scenario(scenario, target)
    assert "file: ../../maps/loop.map" in target.read_text()
    moved = load_scenario(target)
    assert np.array_equal(moved.obstacles[0].grid.occupied, scenario.obstacles[0].grid.occupied)


def test_a_missing_map_names_the_scenario_line_and_the_map(folder):
    (folder / "s.yaml").write_text(SCENARIO.replace("maps/loop.map", "maps/nowhere.map"))
    with pytest.raises(ScenarioError) as err:
        load_scenario(folder / "s.yaml")
    message = str(err.value)
    assert message.startswith(f"{folder / 's.yaml'}:4: obstacles[0].file: {folder / 'maps' / 'nowhere.map'}: "
                              f"cannot read the map")


def test_a_bad_cell_in_the_map_names_its_line(folder):
    (folder / "maps" / "loop.map").write_text("type octile\nheight 2\nwidth 2\nmap\n..\n.?\n")
    with pytest.raises(ScenarioError, match=r"s\.yaml:4: obstacles\[0\]\.file: .*loop\.map:6: expected a cell "
                                            r"symbol"):
        load_scenario(folder / "s.yaml")


@pytest.mark.parametrize("change, message", [
    (("position: [0.5, 3.5]", "position: [1.5, 2.5]"), r"s\.yaml:7: robots\[0\]\.position: expected a robot clear "
                                                       r"of every obstacle, got robot 'a' \(radius 0\.3\) on or "
                                                       r"touching an occupied cell of map 'o1'"),
    (("position: [0.5, 3.5]", "position: [0.71, 2.5]"), r"robots\[0\]\.position: .* touching an occupied cell"),
    (("position: [3.5, 0.5], radius: 0.3", "position: [2.2, 1.8], radius: 0.3"),
     r"s\.yaml:9: targets\[0\]\.position: expected a target on a free cell"),
    (("cell_size: 1}", "cell_size: 1, motion: {velocity: [1, 0]}}"),
     r"obstacles\[0\]\.motion: expected a map without motion"),
])
def test_blocked_cells_are_refused_like_obstacles(folder, change, message):
    (folder / "s.yaml").write_text(SCENARIO.replace(*change))
    with pytest.raises(ScenarioError, match=message):
        load_scenario(folder / "s.yaml")


def test_a_robot_just_clear_of_a_cell_is_accepted(folder):
    # the block's left edge is x = 1; a robot of radius 0.3 centred at x = 0.69 keeps 0.01 m
    (folder / "s.yaml").write_text(SCENARIO.replace("position: [0.5, 3.5]", "position: [0.69, 2.5]")
                                   .replace("center: [0.5, 2.0]", "center: [3.5, 2.0]"))
    load_scenario(folder / "s.yaml")


def test_groups_are_placed_off_the_occupied_cells(folder):
    scenario = load_scenario(folder / "s.yaml")
    scenario = scenario.with_(robots=(RobotGroup(kind="random", count=6, area=(0.0, 0.0, 4.0, 4.0), radius=0.2,
                                                 target="t"),))
    from robpath.model.placement import expand_robots

    xy = np.array([r.position for r in expand_robots(scenario)])
    assert len(xy) == 6
    in_block = (xy[:, 0] > 1 - 0.2) & (xy[:, 0] < 3 + 0.2) & (xy[:, 1] > 1 - 0.2) & (xy[:, 1] < 3 + 0.2)
    assert not in_block.any()


# ------------------------------------------------------------------------------------------------ import
def test_import_writes_a_scenario_that_runs(tmp_path, capsys):
    out = tmp_path / "out" / "loop.yaml"
    out.parent.mkdir()
    assert main(["import", str(DATA / "loop.map"), "--scen", str(DATA / "loop.scen"), "--agents", "2",
                 "--out", str(out)]) == 0
    scenario = load_scenario(out)
    assert [r.position for r in scenario.robots] == [(0.5, 3.5), (0.5, 1.5)]
    assert [t.position for t in scenario.targets] == [(0.5, 1.5), (0.5, 2.5)]
    assert scenario.technique == "wavefront" and scenario.robot_defaults.radius == 0.3
    assert main(["run", str(out), "--quiet", "--json", "--require-arrival"]) == 0
    assert '"collisions"' in capsys.readouterr().out


def test_an_imported_map_scenario_validates_without_warnings(tmp_path, capsys):
    """MovingAI goals are cells: one agent each, with a goal radius of 0.1 m, less than the robot's 0.3 m. A lone
    robot arrives as its centre enters the circle, so such a target needs no rim; ``validate`` used to warn for
    every agent that its target had "room for about 0 robots"."""
    out = tmp_path / "loop.yaml"
    assert main(["import", str(DATA / "loop.map"), "--scen", str(DATA / "loop.scen"), "--agents", "2",
                 "--out", str(out)]) == 0
    capsys.readouterr()
    assert main(["validate", str(out)]) == 0
    printed = capsys.readouterr()
    assert "warning" not in printed.out + printed.err


def test_import_with_cell_size_and_radius(tmp_path):
    out = tmp_path / "r.yaml"
    assert main(["import", str(DATA / "random-32-32-20.map"), "--cell-size", "0.5", "--robot-radius", "0.1",
                 "--out", str(out)]) == 0
    scenario = load_scenario(out)
    assert (scenario.world.width, scenario.world.height) == (16.0, 16.0)
    assert scenario.robot_defaults.radius == 0.1 and scenario.robots == ()


@pytest.mark.parametrize("args, message", [
    (["--agents", "2"], "--agents: expected --scen FILE too"),
    (["--scen", "missing.scen"], "missing.scen: cannot read the file"),
    (["--cell-size", "-1"], "--cell-size: expected a number > 0"),
])
def test_import_errors_are_one_line(tmp_path, capsys, args, message):
    code = main(["import", str(DATA / "loop.map"), *args, "--out", str(tmp_path / "x.yaml")])
    err = capsys.readouterr().err
    assert code == 2 and message in err and err.count("\n") == 1
    assert not (tmp_path / "x.yaml").exists()
