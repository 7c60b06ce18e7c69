"""Obstacle kinds of the scenario format, and how an obstacle moves.

All coordinates are world metres; angles are degrees, as in the file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Union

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


@dataclass(frozen=True)
class _Common:
    id: str = ""
    alpha: float | None = None     # own repulsive gain; None = field.alpha
    motion: Motion | None = None


@dataclass(frozen=True)
class RectObstacle(_Common):
    center: Vec2 = (0.0, 0.0)
    size: Vec2 = (1.0, 1.0)        # [w, h]
    angle: float = 0.0             # [deg] counter-clockwise about the centre
    type = "rect"


@dataclass(frozen=True)
class CircleObstacle(_Common):
    center: Vec2 = (0.0, 0.0)
    radius: float = 1.0
    type = "circle"


@dataclass(frozen=True)
class PointObstacle(_Common):
    position: Vec2 = (0.0, 0.0)
    type = "point"


@dataclass(frozen=True)
class PolygonObstacle(_Common):
    points: tuple[Vec2, ...] = ()
    type = "polygon"


@dataclass(frozen=True)
class WallObstacle(_Common):
    points: tuple[Vec2, ...] = ()
    thickness: float = 0.3
    type = "wall"


@dataclass(frozen=True)
class UObstacle(_Common):
    """The letter U, open toward +y at angle 0; ``size`` is the outer size, ``thickness`` the bar width."""

    center: Vec2 = (0.0, 0.0)
    size: Vec2 = (4.0, 4.0)
    thickness: float = 0.5
    angle: float = 0.0
    type = "u"


@dataclass(frozen=True)
class LObstacle(_Common):
    """The letter L at angle 0: a vertical bar on the left and a horizontal bar at the bottom."""

    center: Vec2 = (0.0, 0.0)
    size: Vec2 = (4.0, 4.0)
    thickness: float = 0.5
    angle: float = 0.0
    type = "l"


@dataclass(frozen=True)
class MapObstacle(_Common):
    """An occupancy grid from a file (a ROS map's ``.yaml`` or a MovingAI ``.map``), kept as a raster.

    file : the map file, relative to the scenario's folder (or absolute); cell_size : [m] per cell (required for a
    MovingAI map; a ROS map's default is its ``resolution``); origin : [m] where the map's bottom-left corner lies
    in the world; unknown : what a ROS map's unknown cells count as, "occupied" or "free".
    ``grid`` is the loaded raster (``robpath.io.occupancy.OccupancyGrid``), filled in by the loader; it takes no
    part in comparisons, as it is what ``file`` says.
    """

    file: str = ""
    cell_size: float | None = None
    origin: Vec2 = (0.0, 0.0)
    unknown: str = "occupied"
    grid: Any = field(default=None, compare=False, repr=False)
    type = "map"


Obstacle = Union[RectObstacle, CircleObstacle, PointObstacle, PolygonObstacle, WallObstacle, UObstacle, LObstacle,
                 MapObstacle]

OBSTACLE_TYPES: dict[str, type] = {
    cls.type: cls
    for cls in (RectObstacle, CircleObstacle, PointObstacle, PolygonObstacle, WallObstacle, UObstacle, LObstacle,
                MapObstacle)
}


def reference_point(obstacle: Obstacle) -> Vec2:
    """The point that moves with the obstacle: its centre, position or first vertex [m].

    Parameters
    ----------
    obstacle : Obstacle

    Returns
    -------
    (float, float)

    Examples
    --------
    >>> reference_point(WallObstacle(id="w", points=((0.0, 0.0), (4.0, 0.0))))
    (0.0, 0.0)
    >>> reference_point(RectObstacle(id="r", center=(5.0, 5.0), size=(2.0, 1.0)))
    (5.0, 5.0)
    """
    if isinstance(obstacle, PointObstacle):
        return obstacle.position
    if isinstance(obstacle, (PolygonObstacle, WallObstacle)):
        return obstacle.points[0]
    if isinstance(obstacle, MapObstacle):
        return obstacle.origin
    return obstacle.center


def translated(obstacle: Obstacle, dx: float, dy: float) -> Obstacle:
    """The same obstacle moved by (dx, dy) [m]; its motion is moved along so that a path stays attached.

    Parameters
    ----------
    obstacle : Obstacle
    dx, dy : float
        [m].

    Returns
    -------
    Obstacle
        A new obstacle of the same kind (obstacles are frozen).

    Examples
    --------
    >>> translated(WallObstacle(id="w", points=((0.0, 0.0), (4.0, 0.0))), 1.0, 2.0).points
    ((1.0, 2.0), (5.0, 2.0))
    """
    from dataclasses import replace

    def move(p: Vec2) -> Vec2:
        return (p[0] + dx, p[1] + dy)

    if isinstance(obstacle, PointObstacle):
        moved = replace(obstacle, position=move(obstacle.position))
    elif isinstance(obstacle, (PolygonObstacle, WallObstacle)):
        moved = replace(obstacle, points=tuple(move(p) for p in obstacle.points))
    elif isinstance(obstacle, MapObstacle):
        moved = replace(obstacle, origin=move(obstacle.origin))
    else:
        moved = replace(obstacle, center=move(obstacle.center))
    if isinstance(obstacle.motion, PathMotion):
        moved = replace(moved, motion=replace(obstacle.motion, path=tuple(move(p) for p in obstacle.motion.path)))
    return moved
