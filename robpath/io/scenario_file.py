"""Scenario ⇄ plain data ⇄ YAML text: the readers and writers of the sections, obstacles, robots and targets.

Reading follows the tables of ``schema`` and fills in what the file leaves out (dataclass defaults, ids ``o1``,
``t1``, ... in file order). Writing puts every section out explicitly in the order of the format document, with
floats at full precision, so that reading the text back gives an equal Scenario.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import yaml

from robpath.errors import ScenarioError
from robpath.io.schema import (
    CONFLICT_KEYS,
    FIELD_KEYS,
    GROUP_KEYS,
    GROUP_ONLY_HINTS,
    NON_NEGATIVE,
    NOT_QUICK,
    OBSTACLE_HEAD_KEYS,
    OBSTACLE_KEYS,
    PATH_MOTION_KEYS,
    ROBOT_DEFAULT_KEYS,
    ROBOT_KEYS,
    ROBOT_ONLY_HINTS,
    SIM_KEYS,
    TARGET_KEYS,
    TEXT,
    VELOCITY_MOTION_KEYS,
    WORLD_KEYS,
    Choice,
    Key,
    Kind,
    Text,
    Version,
    is_number,
    quick_entries,
    read_keys,
    refuse_unknown,
    write_keys,
)
from robpath.io.yamlnodes import Source, child_path, describe, item_path
from robpath.model import (
    GROUP_KINDS,
    OBSTACLE_TYPES,
    ConflictParams,
    FieldParams,
    PathMotion,
    RobotDefaults,
    RobotGroup,
    RobotSpec,
    Scenario,
    SimParams,
    Target,
    VelocityMotion,
    World,
)
from robpath.model.hardware import HardwareConfig


class Section(Kind):
    """A mapping section read into one parameter dataclass; an empty section (null) takes every default."""

    def __init__(self, model: type, keys: tuple[Key, ...], owner: str):
        self.model, self.keys, self.owner = model, keys, owner
        self.what = f"{owner} as a mapping"

    def read(self, value, path, src):
        if value is None:
            return self.model()
        return self.model(**read_keys(value, path, src, self.keys, self.owner))

    def write(self, value) -> dict[str, Any]:
        return write_keys(value, self.keys)


class MotionKind(Kind):
    """``{velocity: [vx, vy]}`` or ``{path: [[x, y], ...], speed: v, loop: true|false}``."""

    what = "a motion {velocity: [vx, vy]} or {path: [[x, y], ...], speed: v, loop: true|false}"
    forms = ((VelocityMotion, VELOCITY_MOTION_KEYS, "a velocity motion"),
             (PathMotion, PATH_MOTION_KEYS, "a path motion"))

    def read(self, value, path, src):
        if not isinstance(value, dict) or not value:
            raise self.refuse(value, path, src)
        every_key = VELOCITY_MOTION_KEYS + PATH_MOTION_KEYS
        refuse_unknown(value, path, src, every_key, "a motion")
        is_velocity = "velocity" in value
        if is_velocity and len(value) > 1:
            extra = next(name for name in value if name != "velocity")
            raise src.error(path, f"expected either velocity or path, got both 'velocity' and {extra!r}; "
                                  f"a velocity motion takes only 'velocity'",
                            line=src.lines.keys.get(child_path(path, extra)))
        model, keys, owner = self.forms[0] if is_velocity else self.forms[1]
        return model(**read_keys(value, path, src, keys, owner))

    def write(self, value) -> dict[str, Any]:
        keys = VELOCITY_MOTION_KEYS if isinstance(value, VelocityMotion) else PATH_MOTION_KEYS
        return write_keys(value, keys)


OBSTACLE_TAIL_KEYS = (
    Key("alpha", NON_NEGATIVE),
    Key("motion", MotionKind()),
)
OBSTACLE_TYPE = Choice(tuple(OBSTACLE_KEYS))


@functools.cache      # one tuple per type: read_keys caches its tables by the tuple
def _obstacle_keys(type_name: str) -> tuple[Key, ...]:
    return OBSTACLE_HEAD_KEYS + OBSTACLE_KEYS[type_name] + OBSTACLE_TAIL_KEYS


@functools.cache
def _keys_of_other_types(type_name: str) -> dict[str, str]:
    """Why a key of another obstacle type is wrong here (``size`` in a circle)."""
    own = _obstacle_keys(type_name)
    own_names = {key.name for key in own}
    takes = ", ".join(key.name for key in own)
    hints: dict[str, str] = {}
    for name in {key.name for keys in OBSTACLE_KEYS.values() for key in keys} - own_names:
        owners = [t for t, keys in OBSTACLE_KEYS.items() if any(key.name == name for key in keys)]
        hints[name] = f"{name!r} belongs to {', '.join(owners)}; a {type_name} obstacle takes: {takes}"
    return hints


class EntryList(Kind):
    """A list section; an empty section (null) is an empty list.

    ``model`` and ``keys``: when given, a list of entries that all look alike is read column by column
    (``quick_entries``), which gives what ``read_entry`` would give for each of them.
    """

    noun = "entries"
    model: type | None = None
    keys: tuple[Key, ...] = ()

    @property
    def what(self) -> str:
        return f"a list of {self.noun}"

    def read(self, value, path, src) -> tuple:
        if value is None:
            return ()
        if not isinstance(value, list):
            raise self.refuse(value, path, src, "; write each entry on a line starting with '- '")
        if self.model is not None:
            entries = quick_entries(value, self.keys, self.model)
            if entries is not NOT_QUICK:
                return entries
        return tuple(self.read_entry(entry, item_path(path, i), i, src) for i, entry in enumerate(value))

    def read_entry(self, entry, path: str, index: int, src: Source):
        raise NotImplementedError

    def write(self, value) -> list:
        return [self.write_entry(entry) for entry in value]

    def write_entry(self, entry) -> dict[str, Any]:
        raise NotImplementedError


class ObstacleList(EntryList):
    noun = "obstacles"

    def read_entry(self, entry, path, index, src):
        if not isinstance(entry, dict):
            raise src.error(path, f"expected an obstacle as a mapping with a type "
                                  f"({' | '.join(OBSTACLE_TYPE.options)}), got {describe(entry)}")
        if "type" not in entry:
            raise src.error(path, f"missing required key 'type' ({OBSTACLE_TYPE.what})", at_key=True)
        type_name = OBSTACLE_TYPE.read(entry["type"], child_path(path, "type"), src)
        values = read_keys(entry, path, src, _obstacle_keys(type_name), f"a {type_name} obstacle",
                           elsewhere=_keys_of_other_types(type_name))
        if "id" not in values:
            values["id"] = f"o{index + 1}"
            src.defaulted_ids.add(path)
        obstacle = OBSTACLE_TYPES[type_name](**values)
        if type_name == "map":
            from robpath.io.maps import read_map_obstacle
            obstacle = read_map_obstacle(obstacle, path, src)
        return obstacle

    def write_entry(self, entry):
        return {"type": entry.type, **write_keys(entry, _obstacle_keys(entry.type))}


class RobotList(EntryList):
    noun = "robots"
    model, keys = RobotSpec, ROBOT_KEYS       # explicit robots; a list with a group is read entry by entry

    def read_entry(self, entry, path, index, src):
        if isinstance(entry, dict) and "group" in entry:
            kind = entry["group"]
            owner = f"a {kind} group" if kind in GROUP_KINDS else "a group"
            return RobotGroup(**read_keys(entry, path, src, GROUP_KEYS, owner, elsewhere=ROBOT_ONLY_HINTS))
        if not isinstance(entry, dict):
            raise src.error(path, f"expected a robot as a mapping {{id: ..., position: [x, y]}} or a group "
                                  f"{{group: grid | random, count: ..., area: ...}}, got {describe(entry)}")
        return RobotSpec(**read_keys(entry, path, src, ROBOT_KEYS, "a robot", elsewhere=GROUP_ONLY_HINTS))

    def write_entry(self, entry):
        return write_keys(entry, GROUP_KEYS if isinstance(entry, RobotGroup) else ROBOT_KEYS)


class TargetList(EntryList):
    noun = "targets"
    model, keys = Target, TARGET_KEYS         # targets with ids; without one, read_entry chooses it

    def read_entry(self, entry, path, index, src):
        values = read_keys(entry, path, src, TARGET_KEYS, "a target")
        if "id" not in values:
            values["id"] = f"t{index + 1}"
            src.defaulted_ids.add(path)
        return Target(**values)

    def write_entry(self, entry):
        return write_keys(entry, TARGET_KEYS)


VERSION_KEY = Key("version", Version(), required=True)
TOP_LEVEL_KEYS = (
    VERSION_KEY,
    Key("name", TEXT),
    Key("description", TEXT, write="unless-empty"),
    Key("world", Section(World, WORLD_KEYS, "the world"), required=True),
    Key("technique", Text(blank_ok=False, label="a technique name")),
    Key("field", Section(FieldParams, FIELD_KEYS, "the field parameters")),
    Key("sim", Section(SimParams, SIM_KEYS, "the simulation parameters")),
    Key("conflicts", Section(ConflictParams, CONFLICT_KEYS, "the conflict resolver")),
    Key("robot_defaults", Section(RobotDefaults, ROBOT_DEFAULT_KEYS, "the robot defaults")),
    Key("obstacles", ObstacleList()),
    Key("robots", RobotList()),
    Key("targets", TargetList()),
)
class HardwareKind(Kind):
    """The real-robot section: kept as plain data in the Scenario, checked by ``HardwareConfig.from_mapping``."""

    what = "the hardware section as a mapping (link, bind, robots, ...)"

    def read(self, value, path, src):
        if value is None:
            return None
        if not isinstance(value, dict):
            raise self.refuse(value, path, src)
        try:
            HardwareConfig.from_mapping(value, path)
        except ScenarioError as err:
            raise src.error(err.path or path, err.message) from None
        return value


TOP_LEVEL_KEYS = TOP_LEVEL_KEYS + (Key("hardware", HardwareKind()),)   # default rule: omitted when None


def scenario_from_data(data: Any, src: Source) -> Scenario:
    """The Scenario that the plain data of a whole file describes (types and keys checked, not yet semantics).

    Parameters
    ----------
    data : Any
        The file's YAML as plain data (dicts, lists, scalars).
    src : Source
        The file name and line marks, for messages.

    Returns
    -------
    Scenario
        Its types and keys checked; ``robpath.io.checks.check_scenario`` checks what it means.

    Raises
    ------
    ScenarioError
        Naming the file, line and key of the first problem.

    Examples
    --------
    >>> from robpath.io.yamlnodes import LineMap, Source
    >>> scenario_from_data({"version": 1, "world": {"width": 10, "height": 5}}, Source("a.yaml", LineMap())).world
    World(width=10.0, height=5.0, walls=True)
    """
    if not isinstance(data, dict):
        raise src.error("", f"expected a scenario as a mapping (version, world, obstacles, ...), got "
                            f"{describe(data)}")
    # the version decides how everything else is read, so it is checked before any other key
    if "version" not in data:
        raise src.error("", "missing required key 'version'; add 'version: 1' at the top")
    VERSION_KEY.kind.read(data["version"], "version", src)
    return Scenario(**read_keys(data, "", src, TOP_LEVEL_KEYS, "a scenario"))


WRITTEN_DECIMALS = 6          # what a person would type: metres to a micrometre
WRITTEN_DIGITS = 6            # numbers below a thousandth keep this many significant digits instead


def rounded(value: Any) -> Any:
    """Plain data with every float rounded as a person would type it (``48.19712345678901`` → ``48.197123``).

    The editor keeps its scenario rounded so (``as_written``); ``dump_scenario`` itself writes every float as it is,
    so that any scenario survives a save and a load unchanged.

    Parameters
    ----------
    value : plain data
        Floats, and dicts, lists and tuples of them (anything else is kept).

    Returns
    -------
    plain data
        Tuples become lists.

    Examples
    --------
    >>> rounded({"x": 48.19712345678901, "y": [0.000123456789, 2]})
    {'x': 48.197123, 'y': [0.000123457, 2]}
    """
    if isinstance(value, float):
        if not math.isfinite(value) or value == 0.0:
            return value
        return round(value, WRITTEN_DECIMALS) if abs(value) >= 1e-3 else float(f"{value:.{WRITTEN_DIGITS}g}")
    if isinstance(value, dict):
        return {k: rounded(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [rounded(v) for v in value]
    return value


def scenario_to_dict(scenario: Scenario) -> dict[str, Any]:
    """The scenario as plain data (dicts, lists, str, float, int, bool, None) in the file's key order.

    Parameters
    ----------
    scenario : Scenario

    Returns
    -------
    dict
        Every key of the format, defaults included (``hardware`` only when set).

    Examples
    --------
    >>> from robpath.model import Scenario, World
    >>> data = scenario_to_dict(Scenario(world=World(10.0, 5.0)))
    >>> list(data)[:4], data["world"]
    (['version', 'name', 'world', 'technique'], {'width': 10.0, 'height': 5.0, 'walls': True})
    """
    return write_keys(scenario, TOP_LEVEL_KEYS)


class _ScenarioDumper(yaml.SafeDumper):
    """Safe YAML, laid out like the format document: indented block lists, flow style for short number lists."""

    def ignore_aliases(self, data) -> bool:
        return True          # a shared value is written out again, never as an anchor

    def increase_indent(self, flow: bool = False, indentless: bool = False):
        return super().increase_indent(flow, False)


def _represent_list(dumper: yaml.SafeDumper, data: list):
    numbers = all(is_number(v) for v in data)
    points = all(isinstance(v, list) and len(v) <= 4 and all(is_number(x) for x in v) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=numbers or points)


UNICODE_BREAKS = "\x85\u2028\u2029"


def _represent_str(dumper: yaml.SafeDumper, data: str):
    # Multi-line text as a literal block; the emitter falls back to quotes when a block cannot hold it exactly.
    # Text ending in several line breaks would need "keep" chomping (|+), which would swallow the blank line
    # written after the section: such text is quoted instead.
    # PyYAML folds the Unicode line breaks NEL, LS and PS inside single-quoted text (with allow_unicode), so text
    # holding them is double-quoted, where they are written as escapes.
    if any(ch in UNICODE_BREAKS for ch in data):
        style = '"'
    elif "\n" in data and not data.endswith(("\n\n", "\r\n", "\r")) and data != "\n":
        style = "|"
    else:
        style = None
    return dumper.represent_scalar("tag:yaml.org,2002:str", data, style=style)


class _FastScenarioDumper(getattr(yaml, "CSafeDumper", yaml.SafeDumper)):
    """libyaml's emitter, for very large scenarios: the same YAML, but block lists are not indented (libyaml
    ignores ``increase_indent``); some forty times faster than the pure-Python emitter."""

    def ignore_aliases(self, data) -> bool:
        return True


for _dumper in (_ScenarioDumper, _FastScenarioDumper):
    _dumper.add_representer(list, _represent_list)
    _dumper.add_representer(tuple, _represent_list)
    _dumper.add_representer(str, _represent_str)

LARGE_SCENARIO = 2000     # entries (obstacles + robots + targets) above which the fast emitter writes the file

DUMP_WIDTH = 110        # flow lists longer than this wrap onto continuation lines


HEADER_KEYS = ("version", "name", "description")     # written together; a blank line precedes every other section


def dump_scenario(scenario: Scenario) -> str:
    """The scenario as YAML text of the format (``parse_scenario`` of it gives an equal Scenario).

    Parameters
    ----------
    scenario : Scenario

    Returns
    -------
    str
        YAML, one blank line between sections.

    Examples
    --------
    >>> from robpath.io import parse_scenario
    >>> from robpath.model import Scenario, World
    >>> scenario = Scenario(world=World(10.0, 5.0), name="yard")
    >>> print(dump_scenario(scenario).split("\\n\\n")[1])
    world:
      width: 10.0
      height: 5.0
      walls: true
    >>> parse_scenario(dump_scenario(scenario)) == scenario
    True
    """
    data = scenario_to_dict(scenario)
    header = {key: value for key, value in data.items() if key in HEADER_KEYS}
    chunks = [header] + [{key: value} for key, value in data.items() if key not in HEADER_KEYS]
    size = len(scenario.obstacles) + len(scenario.robots) + len(scenario.targets)
    dumper = _FastScenarioDumper if size > LARGE_SCENARIO else _ScenarioDumper
    return "\n".join(yaml.dump(chunk, Dumper=dumper, sort_keys=False, allow_unicode=True,
                               default_flow_style=False, width=DUMP_WIDTH, indent=2) for chunk in chunks)
