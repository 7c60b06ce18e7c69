"""Robots (explicit ones and groups) and targets."""

from __future__ import annotations

from dataclasses import dataclass

from robpath.model.obstacles import Vec2

GROUP_KINDS = ("grid", "random")


@dataclass(frozen=True)
class RobotSpec:
    """One robot. ``None`` in a parameter means "take it from ``robot_defaults``".

    position : [m]; heading : [deg]; target : a target id, or None for the nearest at start
    radius [m], max_speed [m/s], max_turn_rate [deg/s], sensor_range [m]
    """

    id: str
    position: Vec2
    heading: float = 0.0
    target: str | None = None
    radius: float | None = None
    max_speed: float | None = None
    max_turn_rate: float | None = None
    sensor_range: float | None = None


@dataclass(frozen=True)
class RobotGroup:
    """``count`` robots filling ``area = (x0, y0, x1, y1)`` [m], on a grid or at random.

    Robot ids are ``id_prefix`` followed by 1, 2, ...; the default prefix is ``g<k>-`` for the k-th group.
    """

    kind: str
    count: int
    area: tuple[float, float, float, float]
    heading: float = 0.0
    id_prefix: str | None = None
    target: str | None = None
    radius: float | None = None
    max_speed: float | None = None
    max_turn_rate: float | None = None
    sensor_range: float | None = None


@dataclass(frozen=True)
class Target:
    """An arrival region: a robot whose centre is within ``radius`` [m] of ``position`` has arrived."""

    id: str
    position: Vec2
    radius: float = 1.0
