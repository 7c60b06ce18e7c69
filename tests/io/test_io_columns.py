"""Reading a list of alike entries column by column (``quick_entries``, the kinds' ``quick_all``) gives exactly what
reading them one by one gives, and leaves every entry it is not sure of to that reading."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_io_fastpath import QUICK_KINDS, QUICK_VALUES, _same  # noqa: E402  (pytest puts tests/io on the path)

from robpath.engine.benchworld import bench_scenario
from robpath.errors import ScenarioError
from robpath.io import dump_scenario, parse_scenario
from robpath.io.scenario_file import RobotList, TargetList
from robpath.io.schema import NOT_QUICK, ROBOT_KEYS, TARGET_KEYS, quick_entries
from robpath.io.yamlnodes import LineMap, Source, compose_fast
from robpath.model import RobotSpec, Target


def _check_quick_all(kind, values: list) -> None:
    one_by_one = [kind.quick(value) for value in values]
    together = kind.quick_all(values)
    if any(value is NOT_QUICK for value in one_by_one):
        assert together is NOT_QUICK, (kind, values)
    else:
        assert together is not NOT_QUICK and _same(list(together), one_by_one), (kind, values)


@pytest.mark.parametrize("kind", QUICK_KINDS, ids=repr)
def test_quick_all_is_quick_of_every_value(kind):
    quick = [value for value in QUICK_VALUES if kind.quick(value) is not NOT_QUICK]
    assert quick, "a kind without a quick value would make this test vacuous"
    for values in [[value] for value in QUICK_VALUES] + [quick, QUICK_VALUES, []]:
        _check_quick_all(kind, values)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from(QUICK_VALUES), max_size=6), st.sampled_from(QUICK_KINDS))
def test_quick_all_is_quick_of_every_value_in_any_list(values, kind):
    _check_quick_all(kind, values)


def test_every_kind_of_a_big_file_has_a_column_form():
    """Ids, numbers and pairs are read in C loops, not through ``quick`` value by value."""
    from robpath.io.schema import ID, NUMBER, PAIR, POSITIVE, Kind
    for kind in (ID, NUMBER, PAIR, POSITIVE):
        assert type(kind).quick_all is not Kind.quick_all, kind


def _one_by_one(entries: list, reader) -> tuple | str:
    """What the list reader gives without the column reading: the entries, or the message refusing one."""
    src = Source("e.yaml", LineMap())
    try:
        return tuple(reader.read_entry(entry, f"x[{i}]", i, src) for i, entry in enumerate(entries))
    except ScenarioError as err:
        return str(err)


# per key: values the readers accept, then values they refuse (or that only ``read`` decides)
ROBOT_VALUES = {
    "id": (["r1", "r2", "a b"], ["", " ", 5, None, True]),
    "position": ([[1.0, 2.0], [1, 2], [-0.0, 1e9], [-1e9, 0.5]],
                 [[1e9 + 1, 0], [math.nan, 1], [1, math.inf], [1, 2, 3], [1], [True, 1], [1, "2"], (1, 2), "x"]),
    "heading": ([0, 90.5, -180, 1e9], [1e300, math.inf, math.nan, True, None, "90", 10 ** 400]),
    "target": (["t1", "x"], ["", None, 3]),
    "radius": ([0, 0.0, 0.25, -0.0], [-1, -1e-300, None]),
    "max_speed": ([1, 0.5], [0, -0.0, -1.0]),
}
TARGET_VALUES = {"id": ROBOT_VALUES["id"], "position": ROBOT_VALUES["position"],
                 "radius": ([0.5, 1], [0, -2, None])}


@st.composite
def _entries(draw, values: dict[str, tuple[list, list]], required: tuple[str, ...]):
    """A list of mappings that all have the same keys in the same order (the required ones among them), with
    valid values, one of which is sometimes replaced by one that the reader refuses."""
    optional = draw(st.lists(st.sampled_from(sorted(set(values) - set(required))), unique=True))
    names = draw(st.permutations(list(required) + optional))
    entries = draw(st.lists(st.fixed_dictionaries({name: st.sampled_from(values[name][0]) for name in names}),
                            min_size=1, max_size=4))
    entries = [{name: entry[name] for name in names} for entry in entries]       # every entry in one key order
    if draw(st.booleans()):
        name = draw(st.sampled_from(names))
        draw(st.sampled_from(entries))[name] = draw(st.sampled_from(values[name][1]))
    return entries


def _check_columns(entries: list, keys, model, reader) -> None:
    columns = quick_entries(entries, keys, model)
    one_by_one = _one_by_one(entries, reader)
    # every key has a quick form that accepts every valid value: only a refused list is read one by one
    assert (columns is NOT_QUICK) == isinstance(one_by_one, str), one_by_one
    if columns is not NOT_QUICK:
        assert columns == one_by_one
        assert all(_same(vars(a), vars(b)) for a, b in zip(columns, one_by_one))


@settings(max_examples=300, deadline=None)
@given(_entries(ROBOT_VALUES, ("id", "position")))
def test_robots_read_by_columns_as_one_by_one(entries):
    _check_columns(entries, ROBOT_KEYS, RobotSpec, RobotList())


@settings(max_examples=300, deadline=None)
@given(_entries(TARGET_VALUES, ("id", "position")))
def test_targets_read_by_columns_as_one_by_one(entries):
    _check_columns(entries, TARGET_KEYS, Target, TargetList())


@pytest.mark.parametrize("entries", [
    [{"id": "a", "position": [1, 1]}, {"position": [2, 2], "id": "b"}],          # keys in another order
    [{"id": "a", "position": [1, 1]}, {"id": "b", "position": [2, 2], "heading": 0}],
    [{"id": "a", "position": [1, 1]}, [1, 2]],
    [{"group": "grid", "count": 2, "area": [0, 0, 4, 4]}],
    [{"id": "a", "position": [1, 1], "count": 2}],
    [{"id": "a"}],
    [],
])
def test_unlike_entries_are_read_one_by_one(entries):
    assert quick_entries(entries, ROBOT_KEYS, RobotSpec) is NOT_QUICK


def test_a_required_key_is_required_even_with_a_model_default():
    from robpath.io.schema import ID, PAIR, POSITIVE, Key
    keys = (Key("id", ID), Key("position", PAIR), Key("radius", POSITIVE, required=True))
    assert quick_entries([{"id": "a", "position": [1, 1]}], keys, Target) is NOT_QUICK
    assert quick_entries([{"id": "a", "position": [1, 1], "radius": 2}], keys, Target) == (Target("a", (1.0, 1.0), 2.0),)


def test_targets_without_ids_get_theirs_one_by_one():
    """A target's id is not a dataclass default but the reader's choice (t1, t2, ... in file order)."""
    entries = [{"position": [1, 1]}, {"position": [2, 2]}]
    assert quick_entries(entries, TARGET_KEYS, Target) is NOT_QUICK
    scenario = parse_scenario("version: 1\nworld: {width: 10, height: 10}\ntargets:\n  - {position: [1, 1]}\n"
                              "  - {position: [2, 2]}\n")
    assert [t.id for t in scenario.targets] == ["t1", "t2"]


def test_a_saved_big_scenario_is_read_by_columns():
    scenario = bench_scenario(300)
    data = compose_fast(dump_scenario(scenario))
    robots = quick_entries(data["robots"], ROBOT_KEYS, RobotSpec)
    targets = quick_entries(data["targets"], TARGET_KEYS, Target)
    assert robots == scenario.robots and targets == scenario.targets
