"""A circle: one capsule of its radius for the engine, which measures it exactly."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Point

from robpath.model.obstacles.base import CENTRE, Capsules, Field, ObstacleBase, Outline, Tool, Vec2

CIRCLE_QUAD_SEGMENTS = 16   # only for overlap tests; the engine treats circles exactly


@dataclass(frozen=True)
class CircleObstacle(ObstacleBase):
    center: Vec2 = (0.0, 0.0)
    radius: float = 1.0
    type = "circle"
    FIELDS = (CENTRE, Field("radius", "positive", ("Radius",), ("Radius of the circle",), required=True))
    TOOL = Tool("drag", "&Circle", "Circle", "drag from the centre", key="C",
                icon='<circle cx="12" cy="12" r="8" fill="#9aa3ad"/>')

    def region(self):
        # circumscribed, so that "clear of the polygon" implies clear of the true circle
        grown = self.radius / math.cos(math.pi / (4 * CIRCLE_QUAD_SEGMENTS))
        return Point(self.center).buffer(grown, quad_segs=CIRCLE_QUAD_SEGMENTS)

    def capsules(self) -> Capsules:
        c = np.asarray(self.center, dtype=np.float64)
        return Capsules(c[None], c[None], np.array([self.radius], dtype=np.float64), False)

    def outline(self):
        return Outline("circle", self.center, self.radius)

    def bounds(self):
        (cx, cy), r = self.center, self.radius
        return (cx - r, cy - r, cx + r, cy + r)

    @classmethod
    def from_drag(cls, start, end):
        radius = math.hypot(end[0] - start[0], end[1] - start[1])
        return cls(center=start, radius=radius) if radius > 0 else None


KIND = CircleObstacle
