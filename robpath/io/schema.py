"""The format's keys as tables: which keys each mapping takes, what each value must be, and how it is written.

Every mapping of the file is read by ``read_keys`` against a table of ``Key``s, so strictness (unknown keys with a
"did you mean", required keys, value types) lives in one place, and a new key is one new row. Each value kind reads
a plain YAML value into the model's value (refusing it with ``expected <what>, got <found>``) and writes it back.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from itertools import chain, repeat
from typing import Any, Literal

import numpy as np

from robpath.io.yamlnodes import Source, child_path, describe, item_path
from robpath.model import FORMAT_VERSION, GROUP_KINDS, PRIORITY_RULES
from robpath.model.obstacles import KINDS
from robpath.model.obstacles.base import Field as ObstacleField

SUPPORTED_VERSIONS = (FORMAT_VERSION,)
# Every number of the file stays within this magnitude, so that areas, squared distances and buffered outlines
# computed from it stay finite (geometry of 1e300 overflows); 1e9 m is far beyond any world worth simulating.
MAX_MAGNITUDE = 1e9
DID_YOU_MEAN_CUTOFF = 0.6      # difflib similarity below which a suggestion would confuse more than help


def did_you_mean(word: str, choices: Sequence[str]) -> str:
    """``"; did you mean 'center'?"`` when a choice is close to ``word`` (case-insensitive), else ``""``."""
    lowered = {choice.lower(): choice for choice in choices}
    close = difflib.get_close_matches(word.lower(), list(lowered), n=1, cutoff=DID_YOU_MEAN_CUTOFF)
    return f"; did you mean {lowered[close[0]]!r}?" if close else ""


def is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


_BARE_EXPONENT = re.compile(r"[-+]?[0-9]+(\.[0-9]*)?[eE][0-9]+|[-+]?[0-9]+[eE][-+]?[0-9]+")


def _text_hint(value: Any) -> str:
    """Why a value that looks like a number or a boolean is text in YAML, and how to write it."""
    if not isinstance(value, str):
        return ""
    try:
        number = float(value)
    except ValueError:
        return ""
    if not math.isfinite(number):
        return ""                 # "nan", "inf": refused as numbers anyway, whatever their spelling
    if _BARE_EXPONENT.fullmatch(value.strip()):
        return " (text: YAML reads an exponent without a dot and sign as text; write it like 1.0e+3)"
    return " (text, not a number: remove the quotes)"


NOT_QUICK = object()     # ``Kind.quick``'s answer for a value that needs ``read``


def _quick_number(value: Any) -> float | object:
    """``finite(value)`` for an int or float within MAX_MAGNITUDE (NaN and infinities fail the comparison)."""
    if (type(value) is float or type(value) is int) and -MAX_MAGNITUDE <= value <= MAX_MAGNITUDE:
        return float(value)
    return NOT_QUICK


_NUMBER_TYPES = {int, float}      # exact types: a bool is not a number here


def _quick_numbers(values: Sequence) -> list[float] | object:
    """``_quick_number`` of every value (NOT_QUICK if any is not quick), in C loops."""
    if not set(map(type, values)) <= _NUMBER_TYPES:
        return NOT_QUICK
    try:
        numbers = list(map(float, values))
    except OverflowError:
        return NOT_QUICK                  # an int too large for a float, which is beyond MAX_MAGNITUDE anyway
    return numbers if np.all(np.abs(np.array(numbers, dtype=float)) <= MAX_MAGNITUDE) else NOT_QUICK


class Kind:
    """How one value of the file is read into the model and written back."""

    what = "a value"

    def read(self, value: Any, path: str, src: Source) -> Any:
        raise NotImplementedError

    def quick(self, value: Any) -> Any:
        """``read``'s result for a common, valid value, without building paths; NOT_QUICK when ``read`` must
        decide (a value it refuses, or a kind without a quick form). Never accepts what ``read`` refuses."""
        return NOT_QUICK

    def quick_all(self, values: Sequence) -> list | object:
        """``quick`` of every value as a list, or NOT_QUICK if any of them is NOT_QUICK. The kinds of the values
        that a big file repeats by the thousand (numbers, pairs, ids) do it in C loops."""
        converted = list(map(self.quick, values))
        return NOT_QUICK if any(value is NOT_QUICK for value in converted) else converted

    def write(self, value: Any) -> Any:
        return value

    def refuse(self, value: Any, path: str, src: Source, hint: str = ""):
        return src.error(path, f"expected {self.what}, got {describe(value)}{hint}")


@dataclass(frozen=True)
class Number(Kind):
    """A finite int or float, read as float; optionally bounded below."""

    minimum: float | None = None
    inclusive: bool = True

    @property
    def what(self) -> str:
        if self.minimum is None:
            return "a number"
        return f"a number {'>=' if self.inclusive else '>'} {self.minimum:g}"

    def read(self, value, path, src) -> float:
        if not is_number(value):
            raise self.refuse(value, path, src, _text_hint(value))
        number = finite(value, path, src)
        if self.minimum is not None and (number < self.minimum or (number == self.minimum and not self.inclusive)):
            raise self.refuse(value, path, src)
        return number

    def quick(self, value):
        number = _quick_number(value)
        if number is NOT_QUICK or self.minimum is None:
            return number
        return number if number > self.minimum or (number == self.minimum and self.inclusive) else NOT_QUICK

    def quick_all(self, values):
        numbers = _quick_numbers(values)
        if numbers is NOT_QUICK or self.minimum is None:
            return numbers
        array = np.array(numbers, dtype=float)
        above = array >= self.minimum if self.inclusive else array > self.minimum
        return numbers if above.all() else NOT_QUICK

    def write(self, value) -> float:
        return float(value)


def finite(value: int | float, path: str, src: Source) -> float:
    """``value`` as a float, refused when it is not finite or beyond MAX_MAGNITUDE."""
    try:
        number = float(value)
    except OverflowError:
        number = math.inf
    if not math.isfinite(number):
        raise src.error(path, f"expected a finite number, got {describe(value)}")
    if abs(number) > MAX_MAGNITUDE:
        raise src.error(path, f"expected a number between {-MAX_MAGNITUDE:g} and {MAX_MAGNITUDE:g}, "
                              f"got {describe(value)}")
    return number


@dataclass(frozen=True)
class Integer(Kind):
    minimum: int = 0

    @property
    def what(self) -> str:
        return "a positive integer" if self.minimum == 1 else f"an integer >= {self.minimum}"

    def read(self, value, path, src) -> int:
        if not isinstance(value, int) or isinstance(value, bool) or value < self.minimum:
            raise self.refuse(value, path, src, _text_hint(value))
        return value

    def quick(self, value):
        return value if type(value) is int and value >= self.minimum else NOT_QUICK


@dataclass(frozen=True)
class Boolean(Kind):
    what = "true or false"

    def read(self, value, path, src) -> bool:
        if not isinstance(value, bool):
            raise self.refuse(value, path, src)
        return value

    def quick(self, value):
        return value if type(value) is bool else NOT_QUICK


@dataclass(frozen=True)
class Text(Kind):
    """A string; ``blank_ok=False`` for ids and names, which must show something."""

    blank_ok: bool = True
    label: str = ""

    @property
    def what(self) -> str:
        return self.label or ("text" if self.blank_ok else "a non-empty text id")

    def read(self, value, path, src) -> str:
        if not isinstance(value, str) or (not self.blank_ok and not value.strip()):
            hint = "; quote it to make it text" if is_number(value) or isinstance(value, bool) else ""
            raise self.refuse(value, path, src, hint)
        return value

    def quick(self, value):
        return value if type(value) is str and (self.blank_ok or value.strip()) else NOT_QUICK

    def quick_all(self, values):
        if set(map(type, values)) <= {str} and (self.blank_ok or all(map(str.strip, values))):
            return list(values)
        return NOT_QUICK


@dataclass(frozen=True)
class Choice(Kind):
    options: tuple[str, ...]

    @property
    def what(self) -> str:
        return "one of " + " | ".join(self.options)

    def read(self, value, path, src) -> str:
        if not isinstance(value, str) or value not in self.options:
            raise self.refuse(value, path, src, did_you_mean(value, self.options) if isinstance(value, str) else "")
        return value

    def quick(self, value):
        return value if type(value) is str and value in self.options else NOT_QUICK


@dataclass(frozen=True)
class Nullable(Kind):
    inner: Kind

    @property
    def what(self) -> str:
        return f"{self.inner.what} or null"

    def read(self, value, path, src):
        if value is None:
            return None
        if is_number(value) or not isinstance(self.inner, Number):
            return self.inner.read(value, path, src)
        raise self.refuse(value, path, src)

    def quick(self, value):
        return None if value is None else self.inner.quick(value)

    def write(self, value):
        return None if value is None else self.inner.write(value)


@dataclass(frozen=True)
class Version(Kind):
    what = "the format version " + " or ".join(map(str, SUPPORTED_VERSIONS))

    def read(self, value, path, src) -> int:
        if not (isinstance(value, int) and not isinstance(value, bool) and value in SUPPORTED_VERSIONS):
            hint = " (write the number without quotes)" if isinstance(value, str) else ""
            raise src.error(path, f"unsupported version {describe(value)}; supported: "
                                  f"{', '.join(map(str, SUPPORTED_VERSIONS))}{hint}")
        return value


@dataclass(frozen=True)
class Pair(Kind):
    """``[x, y]``: two finite numbers, read as a tuple of floats; ``positive`` for sizes ``[w, h]``."""

    positive: bool = False

    @property
    def what(self) -> str:
        return "two numbers > 0 [w, h]" if self.positive else "two numbers [x, y]"

    def read(self, value, path, src) -> tuple[float, float]:
        if not (isinstance(value, list) and len(value) == 2 and all(is_number(v) for v in value)):
            raise self.refuse(value, path, src)
        pair = (finite(value[0], item_path(path, 0), src), finite(value[1], item_path(path, 1), src))
        if self.positive and min(pair) <= 0:
            raise self.refuse(value, path, src)
        return pair

    def quick(self, value):
        if type(value) is not list or len(value) != 2:
            return NOT_QUICK
        x, y = _quick_number(value[0]), _quick_number(value[1])
        if x is NOT_QUICK or y is NOT_QUICK or (self.positive and min(x, y) <= 0):
            return NOT_QUICK
        return (x, y)

    def quick_all(self, values):
        if not (set(map(type, values)) <= {list} and set(map(len, values)) <= {2}):
            return NOT_QUICK
        numbers = _quick_numbers(list(chain.from_iterable(values)))
        if numbers is NOT_QUICK or (self.positive and min(numbers, default=1.0) <= 0):
            return NOT_QUICK
        return list(zip(numbers[0::2], numbers[1::2]))

    def write(self, value) -> list[float]:
        return [float(value[0]), float(value[1])]


PAIR = Pair()
SIZE = Pair(positive=True)


@dataclass(frozen=True)
class PointList(Kind):
    """``[[x, y], ...]`` with at least ``minimum`` points."""

    minimum: int = 1

    @property
    def what(self) -> str:
        return f"a list of at least {self.minimum} points [[x, y], ...]"

    def read(self, value, path, src) -> tuple[tuple[float, float], ...]:
        if not isinstance(value, list) or len(value) < self.minimum:
            raise self.refuse(value, path, src)
        return tuple(PAIR.read(point, item_path(path, i), src) for i, point in enumerate(value))

    def write(self, value) -> list[list[float]]:
        return [PAIR.write(point) for point in value]


@dataclass(frozen=True)
class Area(Kind):
    """``[x0, y0, x1, y1]`` with x0 < x1 and y0 < y1."""

    what = "four numbers [x0, y0, x1, y1]"

    def read(self, value, path, src) -> tuple[float, float, float, float]:
        if not (isinstance(value, list) and len(value) == 4 and all(is_number(v) for v in value)):
            raise self.refuse(value, path, src)
        x0, y0, x1, y1 = (finite(v, item_path(path, i), src) for i, v in enumerate(value))
        if not (x0 < x1 and y0 < y1):
            raise src.error(path, f"expected x0 < x1 and y0 < y1 in [x0, y0, x1, y1], got {describe(value)}")
        return (x0, y0, x1, y1)

    def write(self, value) -> list[float]:
        return [float(v) for v in value]


WriteRule = Literal["unless-none", "always", "unless-empty"]


@dataclass(frozen=True)
class Key:
    """One key of a mapping: its value kind, whether it must be present, the model attribute it fills.

    ``attr=None`` means the key is read by its owner (an obstacle's ``type``), not passed to the model.
    ``write``: "unless-none" omits a None value when saving, "always" writes null, "unless-empty" omits "".
    """

    name: str
    kind: Kind
    required: bool = False
    attr: str | None = "="
    write: WriteRule = "unless-none"

    @property
    def model_attr(self) -> str | None:
        return self.name if self.attr == "=" else self.attr


def read_keys(value: Any, path: str, src: Source, keys: Sequence[Key], owner: str,
              elsewhere: Mapping[str, str] | None = None) -> dict[str, Any]:
    """The mapping ``value`` read against ``keys``: ``{model attribute: model value}`` for the keys present.

    owner : what the mapping is, for messages ("the world", "a circle obstacle")
    elsewhere : keys that belong to a sibling form (a group's ``count`` in an explicit robot) → why they are wrong
    """
    if not isinstance(value, dict):
        raise src.error(path, f"expected {owner} as a mapping ({', '.join(k.name for k in keys[:4])}, ...), "
                              f"got {describe(value)}")
    table, required = _tables(keys)
    if not value.keys() <= table.keys():
        refuse_unknown(value, path, src, keys, owner, elsewhere)
    for key in required:
        if key.name not in value:
            raise src.error(path, f"missing required key {key.name!r} ({key.kind.what})", at_key=True)
    result: dict[str, Any] = {}
    for name, item in value.items():
        kind, attr = table[name]
        converted = kind.quick(item)      # a big file's values: no path string unless one is needed
        if converted is NOT_QUICK:
            converted = kind.read(item, child_path(path, name), src)
        if attr is not None:
            result[attr] = converted
    return result


_TABLES: dict[int, tuple[Sequence[Key], dict[str, tuple[Kind, str | None]], tuple[Key, ...]]] = {}


def _tables(keys: Sequence[Key]) -> tuple[dict[str, tuple[Kind, str | None]], tuple[Key, ...]]:
    """name → (kind, model attribute) of ``keys``, and the required keys; built once per table, as read_keys
    runs once per entry of a file."""
    cached = _TABLES.get(id(keys))
    if cached is None or cached[0] is not keys:
        # the entry holds ``keys``, so its id is not reused while it is cached
        table = {key.name: (key.kind, key.model_attr) for key in keys}
        cached = _TABLES[id(keys)] = (keys, table, tuple(key for key in keys if key.required))
    return cached[1], cached[2]


def quick_entries(entries: list, keys: Sequence[Key], model: type) -> tuple | object:
    """``model(**read_keys(entry, ...))`` of every entry, read column by column; NOT_QUICK unless the entries are
    mappings with the same keys in the same order, which ``keys`` take, and every value is quick.

    A big file's list of robots or targets: the columns' ``quick_all`` and one ``map`` of the model over them
    cost a fraction of ``read_keys`` entry by entry. The model is a dataclass; a field that the entries do not
    give takes its default, and one without a default (a target's id, which its reader chooses) leaves the list
    to ``read_keys``.
    """
    if not entries or set(map(type, entries)) != {dict}:
        return NOT_QUICK
    layouts = set(map(tuple, entries))
    if len(layouts) != 1:
        return NOT_QUICK
    (names,) = layouts
    table, required = _tables(keys)
    if not table.keys() >= set(names) or any(key.name not in names for key in required):
        return NOT_QUICK
    by_attr: dict[str, list] = {}
    for name, column in zip(names, zip(*map(dict.values, entries))):
        kind, attr = table[name]
        converted = kind.quick_all(column)
        if converted is NOT_QUICK:
            return NOT_QUICK
        if attr is not None:
            by_attr[attr] = converted
    if not by_attr:
        return NOT_QUICK              # no column to map over (the defaults alone would repeat forever)
    arguments = []                    # the model's fields in order, for positional arguments
    for model_field in dataclasses.fields(model):
        if not model_field.init:
            continue
        if model_field.name in by_attr:
            arguments.append(by_attr[model_field.name])
        elif model_field.default is not dataclasses.MISSING:
            arguments.append(repeat(model_field.default))
        else:
            return NOT_QUICK
    return tuple(map(model, *arguments))


def refuse_unknown(value: dict, path: str, src: Source, keys: Sequence[Key], owner: str,
                   elsewhere: Mapping[str, str] | None = None) -> None:
    """Raise for the first key of ``value`` that ``keys`` do not have, with a suggestion when one is close."""
    names = [key.name for key in keys]
    for name in value:
        if name in names:
            continue
        if elsewhere and name in elsewhere:
            hint = f"; {elsewhere[name]}"
        else:
            hint = did_you_mean(name, names) or f"; {owner} takes: {', '.join(names)}"
        # reported at the owner's path, on the unknown key's own line
        raise src.error(path, f"unknown key {name!r}{hint}", line=src.lines.keys.get(child_path(path, name)))


def write_keys(obj: Any, keys: Sequence[Key]) -> dict[str, Any]:
    """The model object's attributes as a plain mapping in table order, by each key's write rule."""
    out: dict[str, Any] = {}
    for key in keys:
        if key.model_attr is None:
            continue
        value = getattr(obj, key.model_attr)
        if value is None and key.write == "unless-none":
            continue
        if value == "" and key.write == "unless-empty":
            continue
        out[key.name] = key.kind.write(value)
    return out


# --- value kinds used by the tables ------------------------------------------------------------------------------

NUMBER = Number()
POSITIVE = Number(0.0, inclusive=False)
NON_NEGATIVE = Number(0.0)
POSITIVE_INT = Integer(1)
NON_NEGATIVE_INT = Integer(0)
BOOLEAN = Boolean()
TEXT = Text()
ID = Text(blank_ok=False)

# --- the tables, in the order of the format document (saving writes keys in this order) --------------------------

WORLD_KEYS = (
    Key("width", POSITIVE, required=True),
    Key("height", POSITIVE, required=True),
    Key("walls", BOOLEAN),
)
FIELD_KEYS = (
    Key("delta", POSITIVE),
    Key("m", POSITIVE),
    Key("alpha", NON_NEGATIVE),
    Key("rho0", POSITIVE),
    Key("n", NON_NEGATIVE),
    Key("length_scale", POSITIVE),
    Key("robot_alpha", NON_NEGATIVE),
    Key("robot_rho0", POSITIVE),
    Key("robot_vortex", NON_NEGATIVE),
    Key("robot_bounded_push", BOOLEAN),
    Key("robot_horizon", NON_NEGATIVE),
)
SIM_KEYS = (
    Key("dt", POSITIVE),
    Key("max_steps", POSITIVE_INT),
    Key("seed", NON_NEGATIVE_INT),
    Key("settle", BOOLEAN),
)
CONFLICT_KEYS = (
    Key("enabled", BOOLEAN),
    Key("priority", Choice(PRIORITY_RULES)),
    Key("horizon", POSITIVE),
    Key("margin", Nullable(NON_NEGATIVE), write="always"),
    Key("give_way", BOOLEAN),
)
ROBOT_PARAM_KEYS = (
    Key("radius", NON_NEGATIVE),
    Key("max_speed", POSITIVE),
    Key("max_turn_rate", POSITIVE),
    Key("sensor_range", POSITIVE),
)
ROBOT_DEFAULT_KEYS = ROBOT_PARAM_KEYS

VELOCITY_MOTION_KEYS = (
    Key("velocity", PAIR, required=True),
)
PATH_MOTION_KEYS = (
    Key("path", PointList(2), required=True),
    Key("speed", POSITIVE, required=True),
    Key("loop", BOOLEAN),
)

OBSTACLE_HEAD_KEYS = (
    Key("type", TEXT, required=True, attr=None),     # checked against OBSTACLE_KEYS by the obstacle reader
    Key("id", ID),
)


def obstacle_key(field: ObstacleField) -> Key:
    """The schema's Key for one field of an obstacle kind (``robpath.model.obstacles.base.Field``)."""
    if field.value == "points":
        kind = PointList(field.min_points)
    elif field.value == "text":
        kind = Text(blank_ok=False, label=field.what)
    elif field.value == "choice":
        kind = Choice(field.choices)
    else:
        kind = {"pair": PAIR, "size": SIZE, "number": NUMBER, "positive": POSITIVE}[field.value]
    return Key(field.name, kind, required=field.required)


# every kind's own keys, from the registry (saving writes them in the kind's order)
OBSTACLE_KEYS: dict[str, tuple[Key, ...]] = {
    name: tuple(obstacle_key(field) for field in kind.FIELDS) for name, kind in KINDS.items()
}

ROBOT_KEYS = (
    Key("id", ID, required=True),
    Key("position", PAIR, required=True),
    Key("heading", NUMBER),
    Key("target", ID),
    *ROBOT_PARAM_KEYS,
)
GROUP_KEYS = (
    Key("group", Choice(GROUP_KINDS), required=True, attr="kind"),
    Key("count", POSITIVE_INT, required=True),
    Key("area", Area(), required=True),
    Key("heading", NUMBER),
    Key("id_prefix", TEXT),
    Key("target", ID),
    *ROBOT_PARAM_KEYS,
)
TARGET_KEYS = (
    Key("id", ID),
    Key("position", PAIR, required=True),
    Key("radius", POSITIVE),
)

# why a key of one robot form is wrong in the other
GROUP_ONLY_HINTS = {name: f"{name!r} belongs to a group entry: add 'group: grid' or 'group: random'"
                    for name in ("count", "area", "id_prefix")}
ROBOT_ONLY_HINTS = {
    "position": "'position' belongs to an explicit robot; a group places its robots inside 'area'",
    "id": "a group names its robots with 'id_prefix' followed by 1, 2, ...",
}
