"""Pure data: the scenario as frozen dataclasses (no Qt, no engine)."""

from robpath.model.entities import GROUP_KINDS, RobotGroup, RobotSpec, Target
from robpath.model.obstacles import (
    OBSTACLE_TYPES,
    CircleObstacle,
    LObstacle,
    MapObstacle,
    Motion,
    Obstacle,
    PathMotion,
    PointObstacle,
    PolygonObstacle,
    RectObstacle,
    UObstacle,
    VelocityMotion,
    WallObstacle,
)
from robpath.model.params import PRIORITY_RULES, ConflictParams, FieldParams, RobotDefaults, SimParams, World
from robpath.model.scenario import DEFAULT_TECHNIQUE, FORMAT_VERSION, Scenario

__all__ = [
    "GROUP_KINDS", "RobotGroup", "RobotSpec", "Target", "OBSTACLE_TYPES", "CircleObstacle", "LObstacle", "MapObstacle",
    "Motion",
    "Obstacle", "PathMotion", "PointObstacle", "PolygonObstacle", "RectObstacle", "UObstacle", "VelocityMotion",
    "WallObstacle", "PRIORITY_RULES", "ConflictParams", "FieldParams", "RobotDefaults", "SimParams", "World",
    "DEFAULT_TECHNIQUE", "FORMAT_VERSION", "Scenario",
]
