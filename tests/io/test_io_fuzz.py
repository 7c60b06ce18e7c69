"""Any edit of a valid file either loads or is refused with a ScenarioError: never another exception."""

from __future__ import annotations

import re

from hypothesis import given, settings
from hypothesis import strategies as st

from robpath.errors import ScenarioError
from robpath.io import parse_scenario

VALID = """\
version: 1
world: {width: 50, height: 40, walls: true}
field: {delta: 1, rho0: 2}
sim: {dt: 0.05, max_steps: 100, seed: 3}
conflicts: {enabled: true, priority: lower-id, horizon: 2, margin: null}
robot_defaults: {radius: 0.25, max_speed: 1, max_turn_rate: 120, sensor_range: 3}
obstacles:
  - {type: rect, center: [10, 10], size: [4, 2], angle: 30}
  - {type: circle, center: [20, 30], radius: 2, motion: {velocity: [0.5, 0]}}
  - {type: point, position: [30, 5]}
  - {type: polygon, points: [[35, 30], [40, 30], [38, 35]]}
  - {type: wall, points: [[25, 15], [25, 25]], thickness: 0.3}
  - {type: u, center: [40, 15], size: [6, 6], thickness: 1, angle: 90}
  - {type: l, center: [10, 30], size: [5, 5], thickness: 1}
robots:
  - {id: r1, position: [2, 2], heading: 90, target: t1}
  - {group: grid, count: 4, area: [2, 20, 6, 26]}
targets:
  - {id: t1, position: [45, 35], radius: 1.5}
"""
TOKENS = [m.span() for m in re.finditer(r"[\w.\-]+", VALID)]
REPLACEMENTS = ["0", "-1", "1.0e+308", "-1.0e+308", "1.0e-320", ".nan", "-.inf", "null", "true", "''", "[]", "{}",
                "[1]", "[1, 2, 3]", "[[0, 0]]", "x", "!!str 1", "*nope", "&a 1", "'", "{a: 1}", "2", "99999999999"]


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.integers(0, len(TOKENS) - 1), st.sampled_from(REPLACEMENTS)), min_size=1,
                max_size=3))
def test_edited_files_load_or_are_refused(edits):
    text = VALID
    for index, replacement in sorted(dict(edits).items(), reverse=True):   # from the end: spans stay valid
        start, end = TOKENS[index]
        text = text[:start] + replacement + text[end:]
    try:
        parse_scenario(text, "edited.yaml")
    except ScenarioError as err:
        assert "\n" not in str(err)
        assert str(err).startswith("edited.yaml")
