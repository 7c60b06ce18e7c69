"""The registry of obstacle kinds: every kind describes all its keys, can be drawn by its gesture, moves as a whole,
and is read and written by the file format; a name given twice is refused."""

from __future__ import annotations

import dataclasses

import pytest

from robpath.io import dump_scenario, parse_scenario
from robpath.io.schema import OBSTACLE_KEYS
from robpath.model import Scenario, World
from robpath.model.obstacles import KINDS, ObstacleBase, registry

GESTURE_INPUT = {
    "drag": lambda kind: kind.from_drag((10.0, 10.0), (14.0, 13.0)),
    "click": lambda kind: kind.from_click((10.0, 10.0)),
    "polyline": lambda kind: kind.from_points(((10.0, 10.0), (14.0, 10.0), (14.0, 13.0))),
}
DRAWN = [kind for kind in KINDS.values() if kind.TOOL is not None]
BASE_FIELDS = {f.name for f in dataclasses.fields(ObstacleBase)}


@pytest.mark.parametrize("kind", list(KINDS.values()), ids=list(KINDS))
def test_fields_describe_every_key_of_the_dataclass(kind):
    own = [f.name for f in dataclasses.fields(kind) if f.name not in BASE_FIELDS and f.compare]
    assert [field.name for field in kind.FIELDS] == own
    assert [key.name for key in OBSTACLE_KEYS[kind.type]] == own


@pytest.mark.parametrize("kind", DRAWN, ids=[k.type for k in DRAWN])
def test_drawn_by_its_gesture_moved_and_saved(kind):
    drawn = GESTURE_INPUT[kind.TOOL.gesture](kind)
    assert isinstance(drawn, kind) and drawn.problem() is None
    x, y = drawn.reference_point()
    moved = drawn.translated(1.0, -2.0)
    assert moved.reference_point() == (x + 1.0, y - 2.0)
    (bx0, by0, bx1, by1), (mx0, my0, mx1, my1) = drawn.bounds(), moved.bounds()
    assert (mx0, my0, mx1, my1) == pytest.approx((bx0 + 1.0, by0 - 2.0, bx1 + 1.0, by1 - 2.0))
    scenario = Scenario(world=World(30.0, 30.0), obstacles=(dataclasses.replace(drawn, id="o1"),))
    assert parse_scenario(dump_scenario(scenario)) == scenario


def test_a_name_given_twice_is_refused():
    first = next(iter(KINDS.values()))
    with pytest.raises(ValueError, match="registered twice"):
        registry([first, first])
