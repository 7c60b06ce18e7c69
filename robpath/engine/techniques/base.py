"""The technique protocol and the per-step context the simulation hands to it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from robpath.engine.geometry import ObstaclePairs

if TYPE_CHECKING:
    from robpath.engine.simulation import Simulation

MODE_DESCENDING = 0      # following the potential field
MODE_WALL_FOLLOWING = 1
MODE_RANDOM_WALK = 2
MODE_NAMES = ("descending", "wall-following", "random-walk")


@dataclass
class StepContext:
    """What a technique may read in one step; every array has the robot index on axis 0.

    force : (N, 2) total potential-field force (attractive + obstacle + robot repulsion)
    attractive : (N, 2); to_goal : (N, 2) q_g − q [m]; rho_g : (N,) [m]
    obstacles : the sensed (robot, obstacle) pairs; nearest_obstacle : (N,) index or −1, nearest_clearance (N,)
    [m] (inf when none is sensed), nearest_normal (N, 2) unit vector away from it, nearest_point (N, 2)
    clearance : (N,) the smallest sensed clearance to obstacles and robots [m]
    stuck_steps : (N,) steps since the robot last made net progress; active : (N,) bool robots that navigate
    held : (N,) bool robots the Petri net holds still this step (not parked ones)
    robot_pairs : (2, P) robot pairs i < j within the engine's robot reach (ρ0,r + 2r);
    robot_clearance : (P,) rim to rim [m]; robot_unit : (P, 2) unit vector from robot j to robot i
    """

    force: np.ndarray
    attractive: np.ndarray
    to_goal: np.ndarray
    rho_g: np.ndarray
    obstacles: ObstaclePairs
    nearest_obstacle: np.ndarray
    nearest_clearance: np.ndarray
    nearest_normal: np.ndarray
    nearest_point: np.ndarray
    clearance: np.ndarray
    stuck_steps: np.ndarray
    active: np.ndarray
    held: np.ndarray
    robot_pairs: np.ndarray
    robot_clearance: np.ndarray
    robot_unit: np.ndarray


class Technique:
    """A navigation technique. Subclasses set ``name``, ``summary`` and ``repulsion``.

    ``steer_force`` returns the (N, 2) vector each robot steers by; the default is the field force itself.
    ``mode`` is (N,) int8 of MODE_* values, readable by a view.
    """

    name: ClassVar[str] = ""
    summary: ClassVar[str] = ""
    repulsion: ClassVar[str] = "modified"     # "classic" or "modified"
    #: whether the robot–robot repulsion gets the scenario's rotational term (``field.robot_vortex``); a technique
    #: whose own steering already decides the side robots pass on turns it off
    robot_vortex: ClassVar[bool] = True

    def __init__(self) -> None:
        self.mode = np.zeros(0, np.int8)

    def bind(self, sim: "Simulation") -> None:
        """Allocate per-robot state for the simulation's robots (also on Start Again)."""
        self.mode = np.zeros(sim.n_robots, np.int8)

    def steer_force(self, sim: "Simulation", ctx: StepContext) -> np.ndarray:
        return ctx.force

    def goal_frame(self, sim: "Simulation", to_goal: np.ndarray, rho_g: np.ndarray, goal_unit: np.ndarray):
        """(to_goal (N, 2), ρ_g (N,), n_RG (N, 2)) the attraction and the modified repulsion use: the straight line
        to the target by default; a technique may put a distance through free space in its place (wavefront)."""
        return to_goal, rho_g, goal_unit

    def obstacles_changed(self, sim: "Simulation") -> None:
        """Obstacles were moved, added or removed (a drag in the editor, a moving obstacle's new position)."""
