"""What every obstacle kind has, and the descriptions a kind gives of itself to the other layers.

An obstacle kind is a frozen dataclass deriving from ``ObstacleBase`` that says, in one module:

- ``type``: its name in the file (``type: rect``);
- ``FIELDS``: its keys, as ``Field``s: the value each takes (which the file format checks), whether it is required,
  and how the property panel shows it (labels, unit, tooltips);
- ``TOOL``: how it is drawn in the editor, as a ``Tool`` (the gesture, the Obstacle menu's entry, the key, the icon),
  and the constructor the gesture calls (``from_drag``, ``from_click`` or ``from_points``);
- ``region()``: the closed region it occupies, as shapely geometry (overlap tests, placement, drawing); the engine
  takes its boundary as capsules from ``capsules()``, derived from the region unless the kind knows better;
- ``problem()``: what the format refuses beyond the value types (a polygon whose edges cross), or None;
- ``outline()``: how it is drawn, when not as its region's polygons (an exact circle, a marker).

Its reference point and translation follow from its fields: every ``pair`` or ``points`` field is a position that
moves with the obstacle. Nothing here imports Qt or the file format: the GUI and ``robpath.io`` read these
descriptions. All coordinates are world metres; angles are degrees, as in the file.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import ClassVar, NamedTuple, Union

import numpy as np
from shapely import affinity

Vec2 = tuple[float, float]


@dataclass(frozen=True)
class VelocityMotion:
    """Constant velocity [m/s]; the obstacle bounces off the world border."""

    velocity: Vec2


@dataclass(frozen=True)
class PathMotion:
    """Follow waypoints [m] at ``speed`` [m/s]; ``loop`` returns to the first one, else it stops at the last."""

    path: tuple[Vec2, ...]
    speed: float
    loop: bool = True


Motion = Union[VelocityMotion, PathMotion]

# What a field's value is in the file (robpath.io.schema reads each with its own value kind):
VALUES = {
    "pair": 2,          # [x, y] [m], a position: it moves with the obstacle
    "size": 2,          # [w, h] [m], both > 0
    "number": 1,        # a finite number
    "positive": 1,      # a number > 0
    "points": 2,        # [[x, y], ...] [m], at least ``min_points``; the panel edits the first vertex (moving all)
    "text": 0,          # a non-empty text (``what`` says what it is, for messages); not in the panel
    "choice": 0,        # one of ``choices``; not in the panel
}
UNITS = ("m", "deg", "")
MOVES_WITH_OBSTACLE = ("pair", "points")


@dataclass(frozen=True)
class Field:
    """One key of an obstacle kind: its value in the file and its fields in the property panel.

    name : the YAML key and the dataclass attribute
    value : one of VALUES
    labels : the panel's label of each component ("Centre x", "Centre y"); a number has one
    tips : what each component means, for its tooltip (the unit is added); default: the label
    required : whether the file must give it (else the dataclass default applies)
    unit : "m", "deg" or "" (the panel's suffix; an angle's box spans ±360°)
    min_points : for ``points``, how many the file must give at least
    what, choices : for ``text`` and ``choice``
    panel : whether the property panel shows it (a number that may be None, like a map's cell size, is not)
    """

    name: str
    value: str
    labels: tuple[str, ...] = ()
    tips: tuple[str, ...] = ()
    required: bool = False
    unit: str = "m"
    min_points: int = 1
    what: str = ""
    choices: tuple[str, ...] = ()
    panel: bool = True

    def __post_init__(self):
        if self.value not in VALUES:
            raise ValueError(f"field {self.name!r}: value {self.value!r} is not one of {', '.join(VALUES)}")
        if len(self.labels) != VALUES[self.value]:
            raise ValueError(f"field {self.name!r}: a {self.value} has {VALUES[self.value]} label(s), "
                             f"got {len(self.labels)}")
        if self.tips and len(self.tips) != len(self.labels):
            raise ValueError(f"field {self.name!r}: one tip per label")
        if self.unit not in UNITS:
            raise ValueError(f"field {self.name!r}: unit {self.unit!r} is not one of {UNITS}")


GESTURES = ("drag", "click", "polyline")


@dataclass(frozen=True)
class Tool:
    """How a kind is drawn in the editor, without Qt; the canvas has one drawing tool per gesture.

    gesture : "drag" (press, drag, release: ``from_drag(start, end)``), "click" (``from_click(point)``) or
        "polyline" (click the points, double-click or Enter to finish: ``from_points(points)``)
    label : the Obstacle menu's text, ``&`` before the mnemonic ("&Rectangle")
    name : the tool's name in the status bar ("Rectangle")
    hint : how the gesture goes, in the status bar and the action's tip ("drag it out")
    key : its keyboard shortcut ("R")
    icon : the body of its 24 × 24 SVG toolbar icon (``svg`` wraps it in the common stroke and size)
    min_points : for "polyline", how many points it needs
    closed : for "polyline", whether the outline being drawn closes back to the first point (a polygon's does)
    """

    gesture: str
    label: str
    name: str
    hint: str
    key: str = ""
    icon: str = ""
    min_points: int = 1
    closed: bool = False

    def __post_init__(self):
        if self.gesture not in GESTURES:
            raise ValueError(f"tool {self.name!r}: gesture {self.gesture!r} is not one of {', '.join(GESTURES)}")

    @property
    def svg(self) -> str:
        """The toolbar icon as a whole SVG document."""
        return ('<svg xmlns="http://www.w3.org/2000/svg" width="24" height="24" viewBox="0 0 24 24" fill="none" '
                'stroke="#2b2f36" stroke-width="1.8" stroke-linejoin="round" stroke-linecap="round">'
                f'{self.icon}</svg>')


class Problem(NamedTuple):
    """What the format refuses in an obstacle: the key at fault and the message (``expected ..., got ...``)."""

    key: str
    message: str


class Outline(NamedTuple):
    """How an obstacle is drawn (on the canvas and in plots): ``"region"``, the polygons of its region;
    ``"circle"``, an exact circle of ``radius`` about ``center``; ``"marker"``, a point at ``center`` drawn at a
    fixed size on the screen (it has no size of its own). [m]"""

    shape: str
    center: Vec2 = (0.0, 0.0)
    radius: float = 0.0


class Capsules(NamedTuple):
    """An obstacle's boundary for the engine: segments [a, b] grown by ``radius``, all float64 [m].

    a, b : (S, 2); radius : (S,); solid : whether the boundary encloses a region (its inside counts as inside)
    """

    a: np.ndarray
    b: np.ndarray
    radius: np.ndarray
    solid: bool


def rotated(geom, angle_deg: float, center):
    """``geom`` rotated counter-clockwise by ``angle_deg`` about ``center`` (itself when the angle is 0).

    Parameters
    ----------
    geom : shapely geometry
    angle_deg : float
        [deg] counter-clockwise.
    center : (float, float)
        [m].

    Returns
    -------
    shapely geometry

    Examples
    --------
    >>> from shapely.geometry import Point
    >>> [round(v, 9) + 0.0 for v in rotated(Point(1.0, 0.0), 90.0, (0.0, 0.0)).coords[0]]
    [0.0, 1.0]
    """
    if angle_deg == 0:
        return geom
    return affinity.rotate(geom, angle_deg, origin=center, use_radians=False)


@dataclass(frozen=True)
class ObstacleBase:
    """The fields every obstacle has, and the defaults of a kind's geometry."""

    id: str = ""
    alpha: float | None = None     # own repulsive gain; None = field.alpha
    motion: Motion | None = None

    type: ClassVar[str] = ""
    FIELDS: ClassVar[tuple[Field, ...]] = ()
    TOOL: ClassVar[Tool | None] = None
    # "edges": the engine measures its capsules; "raster": it has none, and an engine module of its own measures it
    ENGINE: ClassVar[str] = "edges"

    # --- geometry ---------------------------------------------------------------------------------------------
    def region(self):
        """The closed region it occupies (a shapely Polygon, MultiPolygon or Point)."""
        raise NotImplementedError(f"obstacle kind {self.type!r} has no region")

    def rings(self) -> list[np.ndarray]:
        """The boundary rings of its region, each a closed ``(k, 2)`` float array (first == last)."""
        region = self.region()
        polygons = list(region.geoms) if hasattr(region, "geoms") else [region]
        rings = []
        for poly in polygons:
            rings.append(np.asarray(poly.exterior.coords, dtype=float))
            rings.extend(np.asarray(r.coords, dtype=float) for r in poly.interiors)
        return rings

    def capsules(self) -> Capsules:
        """Its boundary edges as capsules of radius 0; solid when the first ring is more than a point."""
        rings = self.rings()
        a = np.concatenate([ring[:-1] for ring in rings])
        b = np.concatenate([ring[1:] for ring in rings])
        return Capsules(a, b, np.zeros(len(a)), len(rings[0]) > 2)

    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) [m]."""
        return self.region().bounds

    def problem(self) -> Problem | None:
        """What the format refuses in it beyond its values' types, or None."""
        return None

    def outline(self) -> Outline:
        """How it is drawn: by default the polygons of its region."""
        return Outline("region")

    # --- position ---------------------------------------------------------------------------------------------
    def reference_point(self) -> Vec2:
        """The point that moves with it: its first position field (the first vertex of a point list) [m]."""
        for field in self.FIELDS:
            if field.value in MOVES_WITH_OBSTACLE:
                value = getattr(self, field.name)
                return value[0] if field.value == "points" else value
        raise NotImplementedError(f"obstacle kind {self.type!r} has no position field")

    def translated(self, dx: float, dy: float):
        """The same obstacle moved by (dx, dy) [m]: every position field, and the path of its motion."""
        def move(p: Vec2) -> Vec2:
            return (p[0] + dx, p[1] + dy)

        changes = {}
        for field in self.FIELDS:
            value = getattr(self, field.name)
            if field.value == "pair" and value is not None:
                changes[field.name] = move(value)
            elif field.value == "points":
                changes[field.name] = tuple(move(p) for p in value)
        moved = replace(self, **changes)
        if isinstance(self.motion, PathMotion):
            moved = replace(moved, motion=replace(self.motion, path=tuple(move(p) for p in self.motion.path)))
        return moved

    # --- drawing (the constructors a Tool's gesture calls; None when the gesture gives no valid shape) ----------
    @classmethod
    def from_drag(cls, start: Vec2, end: Vec2):
        raise NotImplementedError(f"obstacle kind {cls.type!r} is not drawn by dragging")

    @classmethod
    def from_click(cls, point: Vec2):
        raise NotImplementedError(f"obstacle kind {cls.type!r} is not drawn by a click")

    @classmethod
    def from_points(cls, points: tuple[Vec2, ...]):
        raise NotImplementedError(f"obstacle kind {cls.type!r} is not drawn point by point")


def box_of_drag(start: Vec2, end: Vec2) -> tuple[Vec2, Vec2]:
    """The centre and the size (w, h) [m] of the box dragged from ``start`` to ``end``.

    Parameters
    ----------
    start, end : (float, float)
        Opposite corners [m], in any order.

    Returns
    -------
    ((float, float), (float, float))
        The centre and the size, both [m].

    Examples
    --------
    >>> box_of_drag((4.0, 6.0), (0.0, 5.0))
    ((2.0, 5.5), (4.0, 1.0))
    """
    (x0, y0), (x1, y1) = start, end
    return ((x0 + x1) / 2, (y0 + y1) / 2), (abs(x1 - x0), abs(y1 - y0))


# The fields several kinds share (a kind may also write its own).
CENTRE = Field("center", "pair", ("Centre x", "Centre y"), ("x of the shape's centre", "y of the shape's centre"),
               required=True)
SIZE = Field("size", "size", ("Width", "Height"),
             ("Width along the shape's own x axis", "Height along the shape's own y axis"), required=True)
ANGLE = Field("angle", "number", ("Angle",), ("Rotation about the centre, counter-clockwise",), unit="deg")
