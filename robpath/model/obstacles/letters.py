"""What the letter kinds (U, L) share: an outer box, a bar thickness, a rotation, one simple polygon."""

from __future__ import annotations

from dataclasses import dataclass

from shapely.geometry import Polygon

from robpath.model.obstacles.base import ANGLE, CENTRE, SIZE, Field, ObstacleBase, Problem, Vec2, box_of_drag, rotated

DEFAULT_BAR_THICKNESS = 0.5      # [m] of a drawn letter, at most a third of its smaller side
THICKNESS = Field("thickness", "positive", ("Thickness",), ("Thickness of the bars",))


@dataclass(frozen=True)
class LetterObstacle(ObstacleBase):
    """A letter of outer ``size`` and bar ``thickness``; a kind gives its vertices at angle 0 (``vertices``)."""

    center: Vec2 = (0.0, 0.0)
    size: Vec2 = (4.0, 4.0)
    thickness: float = 0.5
    angle: float = 0.0
    FIELDS = (CENTRE, SIZE, THICKNESS, ANGLE)

    def vertices(self, x0: float, y0: float, x1: float, y1: float, t: float) -> list[Vec2]:
        """The counter-clockwise vertices at angle 0 within the box (x0, y0)–(x1, y1), bars ``t`` thick."""
        raise NotImplementedError

    def region(self):
        # one simple polygon, so that the letter is one repulsive term
        (cx, cy), (w, h), t = self.center, self.size, self.thickness
        outline = Polygon(self.vertices(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2, t))
        return rotated(outline, self.angle, self.center)

    def problem(self):
        limit = min(self.size) / 2
        if self.thickness >= limit:
            return Problem("thickness", f"expected a thickness smaller than half the size ({limit:g}) of the "
                                        f"{self.type}, got {self.thickness:g}")
        return None

    @classmethod
    def from_drag(cls, start, end):
        centre, size = box_of_drag(start, end)
        if min(size) <= 0:
            return None
        return cls(center=centre, size=size, thickness=min(DEFAULT_BAR_THICKNESS, min(size) / 3))
