"""as_written: an editor's scenario as its file should hold it (numbers to a micrometre, checked by the loader)."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robpath.errors import ScenarioError
from robpath.io import as_written, dump_scenario, parse_scenario
from robpath.io.scenario_file import rounded
from robpath.model.entities import RobotSpec, Target
from robpath.model.params import World
from robpath.model.scenario import Scenario

finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)


@given(finite)
def test_rounding_is_to_a_micrometre_or_six_digits_and_idempotent(x):
    r = rounded(x)
    assert rounded(r) == r
    if abs(x) >= 1e-3:
        assert abs(r - x) <= 5e-7 + 1e-12 * abs(x)
    elif x != 0:
        assert math.isclose(r, x, rel_tol=5e-6)


def test_an_edited_scenario_keeps_what_a_person_would_type_and_survives_a_save():
    s = Scenario(world=World(20.0, 10.0, True), robots=(RobotSpec(id="r1", position=(2.123456789012, 5.0)),),
                 targets=(Target(id="t", position=(18.0, 5.0), radius=1.0),))
    written = as_written(s)
    assert written.robots[0].position == (2.123457, 5.0)
    assert "2.123457" in dump_scenario(written) and parse_scenario(dump_scenario(written)) == written


def test_what_the_loader_refuses_is_refused_with_its_words():
    s = Scenario(world=World(20.0, 10.0, True), robots=(RobotSpec(id="r1", position=(30.0, 5.0)),))
    with pytest.raises(ScenarioError) as err:
        as_written(s)
    assert str(err.value).startswith("robots[0].position: expected a position inside the world")


def test_the_semantic_checks_run_again_only_when_what_they_read_changed():
    good = as_written(Scenario(world=World(20.0, 10.0, True), robots=(RobotSpec(id="r1", position=(2.0, 5.0)),)))
    renamed = as_written(good.with_(name="renamed"), checked=good)
    assert renamed.name == "renamed"
    outside = good.with_(robots=(RobotSpec(id="r1", position=(30.0, 5.0)),))
    with pytest.raises(ScenarioError):
        as_written(outside, checked=good)
    with pytest.raises(ScenarioError):                       # the types and ranges are read every time
        as_written(good.with_(world=World(-1.0, 10.0, True)), checked=good)
