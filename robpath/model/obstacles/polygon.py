"""A simple polygon given by its vertices."""

from __future__ import annotations

import re
from dataclasses import dataclass

import shapely
from shapely.geometry import Polygon
from shapely.geometry.polygon import orient

from robpath.model.obstacles.base import Field, ObstacleBase, Problem, Tool, Vec2

_VALIDITY_POINT = re.compile(r"^(?P<what>[^\[]+)\[(?P<x>\S+) (?P<y>\S+)\]$")
FIRST_VERTEX = ("First vertex x", "First vertex y")


def polygon_problem(points) -> str | None:
    """Why ``points`` are not a simple polygon with an area, or None.

    Parameters
    ----------
    points : sequence of (float, float)
        The vertices [m].

    Returns
    -------
    str or None

    Examples
    --------
    >>> polygon_problem([(0, 0), (2, 2), (2, 0), (0, 2)])
    'self-intersection near (1, 1)'
    >>> polygon_problem([(0, 0), (2, 0), (0, 2)]) is None
    True
    """
    polygon = Polygon(points)
    if polygon.is_valid and polygon.area > 0:
        return None
    reason = shapely.is_valid_reason(polygon)
    found = _VALIDITY_POINT.match(reason)
    if found:
        return f"{found['what'].lower()} near ({float(found['x']):g}, {float(found['y']):g})"
    return reason.lower() if reason != "Valid Geometry" else "no area"


@dataclass(frozen=True)
class PolygonObstacle(ObstacleBase):
    points: tuple[Vec2, ...] = ()
    type = "polygon"
    FIELDS = (Field("points", "points", FIRST_VERTEX, required=True, min_points=3),)
    TOOL = Tool("polyline", "Pol&ygon", "Polygon", "click the vertices; double-click or Enter to finish", key="G",
                icon='<path d="M5 18 L4 9 L11 4 L20 8 L17 19 Z" fill="#9aa3ad"/>', min_points=3,
                closed=True)

    def region(self):
        return orient(Polygon(self.points), sign=1.0)

    def problem(self):
        found = polygon_problem(self.points)
        if found:
            return Problem("points", f"expected a simple polygon (edges that do not cross, non-zero area), got {found}")
        return None

    @classmethod
    def from_points(cls, points):
        return cls(points=tuple(points)) if len(points) >= cls.TOOL.min_points else None


KIND = PolygonObstacle
