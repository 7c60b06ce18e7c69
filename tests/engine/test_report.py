"""How a run's clearances read: a gap of a micrometre, or an overlap, must not show as 0.000."""

import pytest

from robpath.cli import _summary_table
from robpath.engine.report import format_clearance


@pytest.mark.parametrize(("value", "text"), [
    (0.1234, "0.123"), (2.0, "2.000"), (0.001, "0.001"), (0.0, "0.000"),
    (1e-6, "1.0e-06"),          # robots settled at the contact floor: a gap, not a contact
    (-4e-4, "-4.0e-04"),        # an overlap of 0.4 mm read "-0.000"
    (-0.25, "-0.250"),
])
def test_a_clearance_below_a_millimetre_keeps_two_significant_digits(value, text):
    assert format_clearance(value) == text


def test_no_clearance_is_a_dash():
    assert format_clearance(None) == "—"
    assert format_clearance(float("inf"), missing="-") == "-"


def _report(obstacle, robot) -> dict:
    return {"scenario": "s", "technique": "modified-escape", "seed": 0, "robots": 2, "targets": 2, "obstacles": 0,
            "steps": 10, "sim_time": 0.5, "wall_time": 0.1, "steps_per_second": 100.0, "arrived": 2,
            "all_arrived": True, "per_robot": [], "collisions": {"robot_obstacle": 0, "robot_robot": 0},
            "min_clearance": {"obstacle": obstacle, "robot": robot}, "path_length": {"mean": 1.0, "max": 1.0},
            "conflicts": {"detected": 0, "negotiated": 0, "waits": 0}}


def test_robpath_run_prints_a_micrometre_gap_as_such():
    line, = (row for row in _summary_table(_report(None, 1e-6)).splitlines() if row.startswith("min clearance"))
    assert line.split()[-3:] == ["-", "/", "1.0e-06"]
