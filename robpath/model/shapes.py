"""Obstacle shapes as shapely geometry, for overlap tests, placement and drawing; each kind gives its own.

The engine takes boundary edges from these polygons (``ObstacleBase.capsules``); validation and placement use
them for overlap tests.
"""

from __future__ import annotations

import numpy as np
import shapely

from robpath.model.obstacles import Obstacle
from robpath.model.obstacles.circle import CIRCLE_QUAD_SEGMENTS

__all__ = ["CIRCLE_QUAD_SEGMENTS", "obstacle_region", "obstacle_rings", "bounding_box", "clear_discs"]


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
    return obstacle.region()


def obstacle_rings(obstacle: Obstacle) -> list[np.ndarray]:
    """The boundary rings of an obstacle, each a closed ``(k, 2)`` float array (first == last).

    A point obstacle is one ring of a single repeated point: one zero-length edge, whose distance is to the point.

    Parameters
    ----------
    obstacle : Obstacle
        (The engine treats circles exactly, as one capsule: see ``CircleObstacle.capsules``.)

    Returns
    -------
    list of ndarray, each shape (k, 2)

    Examples
    --------
    >>> from robpath.model.obstacles import RectObstacle
    >>> obstacle_rings(RectObstacle(id="r", center=(5.0, 5.0), size=(2.0, 1.0)))[0].tolist()
    [[6.0, 4.5], [6.0, 5.5], [4.0, 5.5], [4.0, 4.5], [6.0, 4.5]]
    """
    return obstacle.rings()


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
    return obstacle.bounds()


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
