"""A map: an occupancy grid from a file, kept as a raster; the engine measures it by its cells, not by edges.

``ENGINE = "raster"``: it has no capsules, and ``robpath.engine.raster`` gives the distances near it (from the
distance transform). It has no region either (an empty polygon): ``robpath.io.maps`` checks robots and targets
against its cells. It is imported (File ▸ Import Map, ``robpath import``), not drawn: it has no drawing tool.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from shapely.geometry import Polygon

from robpath.model.obstacles.base import Capsules, Field, ObstacleBase, Vec2


@dataclass(frozen=True)
class MapObstacle(ObstacleBase):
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
    FIELDS = (Field("file", "text", required=True, what="a map file name (.yaml or .map)"),
              Field("cell_size", "positive", ("Cell size",), ("Metres per cell",), panel=False),
              Field("origin", "pair", ("Origin x", "Origin y"),
                    ("x of the map's bottom-left corner", "y of the map's bottom-left corner")),
              Field("unknown", "choice", choices=("occupied", "free")))
    ENGINE = "raster"

    def region(self):
        return Polygon()

    def rings(self):
        return []

    def capsules(self) -> Capsules:
        empty = np.empty((0, 2))
        return Capsules(empty, empty.copy(), np.empty(0), False)

    def bounds(self):
        (x0, y0), grid = self.origin, self.grid
        w, h = grid.size if grid is not None else (0.0, 0.0)
        return (x0, y0, x0 + w, y0 + h)


KIND = MapObstacle
