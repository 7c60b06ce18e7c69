"""Obstacle shapes as shapely geometry: the one place that turns an obstacle's parameters into a region.

The engine takes boundary edges from these polygons; validation and placement use them for overlap tests.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely import affinity
from shapely.geometry import LineString, Point, Polygon, box
from shapely.geometry.polygon import orient

from robpath.model.obstacles import (
    CircleObstacle, LObstacle, MapObstacle, Obstacle, PointObstacle, PolygonObstacle, RectObstacle, UObstacle, WallObstacle,
)

CIRCLE_QUAD_SEGMENTS = 16   # only for overlap tests; the engine treats circles exactly


def _rotated(geom, angle_deg: float, center) -> Polygon:
    if angle_deg == 0:
        return geom
    return affinity.rotate(geom, angle_deg, origin=center, use_radians=False)


def obstacle_region(obstacle: Obstacle):
    """The closed region the obstacle occupies: a Polygon (or Point for a point obstacle).

    Parameters
    ----------
    obstacle : Obstacle

    Returns
    -------
    shapely.Polygon or shapely.Point
        A circle is its circumscribed polygon, so that "clear of the polygon" implies clear of the circle. A map
        is a raster, not a region: it gives an empty polygon, and its cells are checked by ``robpath.io.maps``.

    Examples
    --------
    >>> from robpath.model.obstacles import RectObstacle
    >>> obstacle_region(RectObstacle(id="r", center=(5.0, 5.0), size=(2.0, 1.0))).area
    2.0
    """
    if isinstance(obstacle, MapObstacle):
        return Polygon()
    if isinstance(obstacle, RectObstacle):
        (cx, cy), (w, h) = obstacle.center, obstacle.size
        return _rotated(box(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2), obstacle.angle, (cx, cy))
    if isinstance(obstacle, CircleObstacle):
        # circumscribed, so that "clear of the polygon" implies clear of the true circle
        grown = obstacle.radius / math.cos(math.pi / (4 * CIRCLE_QUAD_SEGMENTS))
        return Point(obstacle.center).buffer(grown, quad_segs=CIRCLE_QUAD_SEGMENTS)
    if isinstance(obstacle, PointObstacle):
        return Point(obstacle.position)
    if isinstance(obstacle, PolygonObstacle):
        return orient(Polygon(obstacle.points), sign=1.0)
    if isinstance(obstacle, WallObstacle):
        return LineString(obstacle.points).buffer(obstacle.thickness / 2, cap_style="flat", join_style="mitre",
                                                  mitre_limit=4.0)
    if isinstance(obstacle, (UObstacle, LObstacle)):
        return _rotated(_letter(obstacle), obstacle.angle, obstacle.center)
    raise TypeError(f"unknown obstacle {obstacle!r}")


def _letter(obstacle: UObstacle | LObstacle) -> Polygon:
    """U or L at angle 0 as one simple polygon (counter-clockwise), so that it is one repulsive term."""
    (cx, cy), (w, h), t = obstacle.center, obstacle.size, obstacle.thickness
    x0, y0, x1, y1 = cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2
    if isinstance(obstacle, UObstacle):
        pts = [(x0, y0), (x1, y0), (x1, y1), (x1 - t, y1), (x1 - t, y0 + t), (x0 + t, y0 + t), (x0 + t, y1),
               (x0, y1)]
    else:
        pts = [(x0, y0), (x1, y0), (x1, y0 + t), (x0 + t, y0 + t), (x0 + t, y1), (x0, y1)]
    return Polygon(pts)


def obstacle_rings(obstacle: Obstacle) -> list[np.ndarray]:
    """The boundary rings of a non-circle obstacle, each a closed ``(k, 2)`` float array (first == last).

    A point obstacle is one ring of a single repeated point: one zero-length edge, whose distance is to the point.

    Parameters
    ----------
    obstacle : Obstacle
        Not a CircleObstacle (the engine treats circles exactly, as one capsule).

    Returns
    -------
    list of ndarray, each shape (k, 2)

    Examples
    --------
    >>> from robpath.model.obstacles import RectObstacle
    >>> obstacle_rings(RectObstacle(id="r", center=(5.0, 5.0), size=(2.0, 1.0)))[0].tolist()
    [[6.0, 4.5], [6.0, 5.5], [4.0, 5.5], [4.0, 4.5], [6.0, 4.5]]
    """
    if isinstance(obstacle, PointObstacle):
        p = np.asarray(obstacle.position, dtype=float)
        return [np.stack([p, p])]
    if isinstance(obstacle, MapObstacle):
        return []
    region = obstacle_region(obstacle)
    polygons = list(region.geoms) if hasattr(region, "geoms") else [region]
    rings = []
    for poly in polygons:
        rings.append(np.asarray(poly.exterior.coords, dtype=float))
        rings.extend(np.asarray(r.coords, dtype=float) for r in poly.interiors)
    return rings


def bounding_box(obstacle: Obstacle) -> tuple[float, float, float, float]:
    """(xmin, ymin, xmax, ymax) of the obstacle [m].

    Parameters
    ----------
    obstacle : Obstacle

    Returns
    -------
    (float, float, float, float)

    Examples
    --------
    >>> from robpath.model.obstacles import CircleObstacle
    >>> bounding_box(CircleObstacle(id="c", center=(1.0, 2.0), radius=0.5))
    (0.5, 1.5, 1.5, 2.5)
    """
    if isinstance(obstacle, CircleObstacle):
        (cx, cy), r = obstacle.center, obstacle.radius
        return (cx - r, cy - r, cx + r, cy + r)
    if isinstance(obstacle, MapObstacle):
        (x0, y0), grid = obstacle.origin, obstacle.grid
        w, h = grid.size if grid is not None else (0.0, 0.0)
        return (x0, y0, x0 + w, y0 + h)
    return obstacle_region(obstacle).bounds


def clear_discs(regions, xy: np.ndarray, radius: np.ndarray | float) -> np.ndarray:
    """Which discs keep clear of every region.

    Parameters
    ----------
    regions : sequence of shapely geometries
        As from ``obstacle_region``.
    xy : array_like, shape (N, 2)
        Disc centres [m].
    radius : float or array_like, shape (N,)
        Disc radii [m].

    Returns
    -------
    ndarray of bool, shape (N,)
        True where the disc touches nothing.

    Examples
    --------
    >>> from robpath.model.obstacles import RectObstacle
    >>> box = obstacle_region(RectObstacle(id="r", center=(5.0, 5.0), size=(2.0, 1.0)))
    >>> clear_discs([box], np.array([[5.0, 5.0], [8.0, 5.0]]), 0.5).tolist()
    [False, True]
    """
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    ok = np.ones(len(xy), dtype=bool)
    if not regions or len(xy) == 0:
        return ok
    union = shapely.union_all(list(regions))
    points = shapely.points(xy)
    radius = np.broadcast_to(np.asarray(radius, dtype=float), (len(xy),))
    return ~shapely.dwithin(union, points, np.maximum(radius, 0.0)) & ~shapely.intersects(union, points)
