"""The letter U."""

from __future__ import annotations

from dataclasses import dataclass

from robpath.model.obstacles.base import Tool
from robpath.model.obstacles.letters import LetterObstacle


@dataclass(frozen=True)
class UObstacle(LetterObstacle):
    """The letter U, open toward +y at angle 0; ``size`` is the outer size, ``thickness`` the bar width."""

    type = "u"
    TOOL = Tool("drag", "&U Shape", "U shape", "drag it out", key="U",
                icon='<path d="M4 4 H20 V8 H8 V16 H20 V20 H4 Z" fill="#9aa3ad"/>')

    def vertices(self, x0, y0, x1, y1, t):
        return [(x0, y0), (x1, y0), (x1, y1), (x1 - t, y1), (x1 - t, y0 + t), (x0 + t, y0 + t), (x0 + t, y1),
                (x0, y1)]


KIND = UObstacle
