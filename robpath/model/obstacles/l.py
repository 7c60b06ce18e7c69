"""The letter L."""

from __future__ import annotations

from dataclasses import dataclass

from robpath.model.obstacles.base import Tool
from robpath.model.obstacles.letters import LetterObstacle


@dataclass(frozen=True)
class LObstacle(LetterObstacle):
    """The letter L at angle 0: a vertical bar on the left and a horizontal bar at the bottom."""

    type = "l"
    TOOL = Tool("drag", "&L Shape", "L shape", "drag it out", key="L",
                icon='<path d="M5 4 H9 V16 H20 V20 H5 Z" fill="#9aa3ad"/>')

    def vertices(self, x0, y0, x1, y1, t):
        return [(x0, y0), (x1, y0), (x1, y0 + t), (x0 + t, y0 + t), (x0 + t, y1), (x0, y1)]


KIND = LObstacle
