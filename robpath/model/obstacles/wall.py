"""A wall: a polyline of a thickness, with flat ends and mitred corners."""

from __future__ import annotations

from dataclasses import dataclass

from shapely.geometry import LineString

from robpath.model.obstacles.base import Field, ObstacleBase, Problem, Tool, Vec2
from robpath.model.obstacles.polygon import FIRST_VERTEX

DEFAULT_WALL_THICKNESS = 0.3     # [m], as in the file format


@dataclass(frozen=True)
class WallObstacle(ObstacleBase):
    points: tuple[Vec2, ...] = ()
    thickness: float = DEFAULT_WALL_THICKNESS
    type = "wall"
    FIELDS = (Field("points", "points", FIRST_VERTEX, required=True, min_points=2),
              Field("thickness", "positive", ("Thickness",), ("Thickness of the wall",)))
    TOOL = Tool("polyline", "&Wall", "Wall", "click the points; double-click or Enter to finish", key="W",
                icon='<path d="M3 18 L10 8 L16 14 L21 5" stroke-width="3.2"/>', min_points=2)

    def region(self):
        return LineString(self.points).buffer(self.thickness / 2, cap_style="flat", join_style="mitre",
                                              mitre_limit=4.0)

    def problem(self):
        if self.region().area == 0:
            return Problem("points", "expected a wall of non-zero length, got points that all coincide")
        return None

    @classmethod
    def from_points(cls, points):
        return cls(points=tuple(points)) if len(points) >= cls.TOOL.min_points else None


KIND = WallObstacle
