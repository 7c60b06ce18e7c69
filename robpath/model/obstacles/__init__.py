"""The obstacle kinds of the scenario format: one module each, and ``KINDS``, the one list every layer reads.

The file format's keys, its checks, the engine's geometry, the editor's drawing tools, its Obstacle menu, toolbar
and property panel all iterate ``KINDS``; a new kind is a new module here and one line in ``_KIND_MODULES``
(``docs/extending.md`` shows how, with the ellipse).

All coordinates are world metres; angles are degrees, as in the file.
"""

from __future__ import annotations

from importlib import import_module

from robpath.model.obstacles.base import (
    Capsules,
    Field,
    Motion,
    ObstacleBase,
    Outline,
    PathMotion,
    Problem,
    Tool,
    Vec2,
    VelocityMotion,
)

# The registry: one module a kind, each naming its class ``KIND``, in the order of the Obstacle menu and toolbar.
_KIND_MODULES = (
    "rect",
    "circle",
    "point",
    "polygon",
    "wall",
    "u",
    "l",
    "ellipse",
    "map",
)


def registry(kinds) -> dict[str, type[ObstacleBase]]:
    """``{type name: kind}`` of ``kinds``, in their order; a name given twice is an error.

    Parameters
    ----------
    kinds : iterable of ObstacleBase subclasses
        Each with its ``type`` name.

    Returns
    -------
    dict of str to type

    Raises
    ------
    ValueError
        When a kind has no type name, or a name is given twice.

    Examples
    --------
    >>> list(registry([RectObstacle, CircleObstacle]))
    ['rect', 'circle']
    >>> registry([RectObstacle, RectObstacle])
    Traceback (most recent call last):
    ...
    ValueError: obstacle kind 'rect' is registered twice (RectObstacle and RectObstacle)
    """
    table: dict[str, type[ObstacleBase]] = {}
    for kind in kinds:
        if not kind.type:
            raise ValueError(f"obstacle kind {kind.__name__} has no type name")
        if kind.type in table:
            raise ValueError(f"obstacle kind {kind.type!r} is registered twice "
                             f"({table[kind.type].__name__} and {kind.__name__})")
        table[kind.type] = kind
    return table


KINDS: dict[str, type[ObstacleBase]] = registry(import_module(f"{__name__}.{name}").KIND for name in _KIND_MODULES)
globals().update({kind.__name__: kind for kind in KINDS.values()})     # RectObstacle, ... as before
OBSTACLE_TYPES = KINDS            # the name the rest of the code and its users know
Obstacle = ObstacleBase           # for annotations: any obstacle kind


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
    return obstacle.reference_point()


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
    return obstacle.translated(dx, dy)


__all__ = [
    "KINDS", "OBSTACLE_TYPES", "Obstacle", "ObstacleBase", "Field", "Tool", "Problem", "Capsules", "Outline", "Vec2",
    "Motion", "VelocityMotion", "PathMotion", "registry", "reference_point", "translated",
    *(kind.__name__ for kind in KINDS.values()),
]
