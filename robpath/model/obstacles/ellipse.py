"""An ellipse: centre, semi-axes and rotation; the worked example of ``docs/extending.md``.

The engine measures polygons' edges, so the ellipse is a polygon that circumscribes it: the image of a regular
polygon circumscribing the unit circle under the ellipse's own affine map, whose edges are then tangent to the
ellipse. Its vertices lie within ``max(a, b) · (sec(π/n) − 1)`` of the ellipse (the affine map stretches the unit
polygon's gap ``sec(π/n) − 1`` by at most its largest semi-axis), so with ``n`` chosen for it, every distance the
engine measures to the outline is at most TOLERANCE short of the true distance to the ellipse, and never long:
a robot clear of the polygon is clear of the ellipse.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Polygon

from robpath.model.obstacles.base import ANGLE, CENTRE, Field, ObstacleBase, Tool, Vec2, box_of_drag

TOLERANCE = 0.01          # [m] the most the outline lies outside the ellipse (up to semi-axes of about 2 km)
MIN_SEGMENTS = 16         # a small ellipse still looks like one
MAX_SEGMENTS = 1024       # beyond about 2 km semi-axes the gap grows as max(a, b) · 4.7e-6


def segments_for(largest_semi_axis: float) -> int:
    """How many edges keep the outline within TOLERANCE of an ellipse of this largest semi-axis.

    Parameters
    ----------
    largest_semi_axis : float
        max(a, b) [m], > 0.

    Returns
    -------
    int
        A multiple of 4 from MIN_SEGMENTS to MAX_SEGMENTS.

    Examples
    --------
    >>> segments_for(1.0), segments_for(10.0), segments_for(1e6)
    (24, 72, 1024)
    """
    wanted = math.pi / math.acos(1.0 / (1.0 + TOLERANCE / largest_semi_axis))
    n = 4 * math.ceil(wanted / 4)         # a multiple of four: the outline is as symmetric as the ellipse
    return min(max(n, MIN_SEGMENTS), MAX_SEGMENTS)


@dataclass(frozen=True)
class EllipseObstacle(ObstacleBase):
    """An ellipse of semi-axes ``semi_axes`` = (a, b) [m] along its own x and y, rotated by ``angle`` [deg]
    counter-clockwise about ``center``.

    Examples
    --------
    >>> e = EllipseObstacle(id="e", center=(5.0, 5.0), semi_axes=(3.0, 1.0), angle=90.0)
    >>> [round(v, 3) for v in e.bounds()]
    [3.997, 1.991, 6.003, 8.009]
    """

    center: Vec2 = (0.0, 0.0)
    semi_axes: Vec2 = (1.0, 0.5)
    angle: float = 0.0
    type = "ellipse"
    FIELDS = (CENTRE,
              Field("semi_axes", "size", ("Semi-axis a", "Semi-axis b"),
                    ("Half the width along the ellipse's own x axis",
                     "Half the height along the ellipse's own y axis"), required=True),
              ANGLE)
    TOOL = Tool("drag", "&Ellipse", "Ellipse", "drag its bounding box", key="E",
                icon='<ellipse cx="12" cy="12" rx="9" ry="6" fill="#9aa3ad"/>')

    def region(self):
        a, b = self.semi_axes
        n = segments_for(max(a, b))
        t = 2 * math.pi * np.arange(n) / n
        grown = 1.0 / math.cos(math.pi / n)          # the regular n-gon around the unit circle
        x, y = a * grown * np.cos(t), b * grown * np.sin(t)
        c, s = math.cos(math.radians(self.angle)), math.sin(math.radians(self.angle))
        cx, cy = self.center
        return Polygon(np.column_stack([cx + c * x - s * y, cy + s * x + c * y]))

    @classmethod
    def from_drag(cls, start, end):
        centre, size = box_of_drag(start, end)
        return cls(center=centre, semi_axes=(size[0] / 2, size[1] / 2)) if min(size) > 0 else None


KIND = EllipseObstacle
