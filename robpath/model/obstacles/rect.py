"""A rectangle, rotated about its centre."""

from __future__ import annotations

from dataclasses import dataclass

from shapely.geometry import box

from robpath.model.obstacles.base import ANGLE, CENTRE, SIZE, ObstacleBase, Tool, Vec2, box_of_drag, rotated


@dataclass(frozen=True)
class RectObstacle(ObstacleBase):
    center: Vec2 = (0.0, 0.0)
    size: Vec2 = (1.0, 1.0)        # [w, h]
    angle: float = 0.0             # [deg] counter-clockwise about the centre
    type = "rect"
    FIELDS = (CENTRE, SIZE, ANGLE)
    TOOL = Tool("drag", "&Rectangle", "Rectangle", "drag it out", key="R",
                icon='<rect x="4" y="6" width="16" height="12" fill="#9aa3ad"/>')

    def region(self):
        (cx, cy), (w, h) = self.center, self.size
        return rotated(box(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2), self.angle, (cx, cy))

    @classmethod
    def from_drag(cls, start, end):
        centre, size = box_of_drag(start, end)
        return cls(center=centre, size=size) if min(size) > 0 else None


KIND = RectObstacle
