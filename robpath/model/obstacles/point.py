"""A point: one zero-length edge, whose distance is to the point."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from shapely.geometry import Point

from robpath.model.obstacles.base import Field, ObstacleBase, Outline, Tool, Vec2


@dataclass(frozen=True)
class PointObstacle(ObstacleBase):
    position: Vec2 = (0.0, 0.0)
    type = "point"
    FIELDS = (Field("position", "pair", ("x", "y"), ("x of the centre", "y of the centre"), required=True),)
    TOOL = Tool("click", "&Point", "Point", "click to place", key="P",
                icon='<circle cx="12" cy="12" r="3" fill="#2b2f36"/><path d="M12 3 v4 M12 17 v4 M3 12 h4 M17 12 h4"/>')

    def region(self):
        return Point(self.position)

    def outline(self):
        return Outline("marker", self.position)

    def rings(self):
        p = np.asarray(self.position, dtype=float)
        return [np.stack([p, p])]

    @classmethod
    def from_click(cls, point):
        return cls(position=point)


KIND = PointObstacle
