"""The technique protocol and the contexts the simulation hands to it: what a technique may read."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from robpath.engine.geometry import ObstacleGeometry, ObstaclePairs
from robpath.model.params import FieldParams, World

if TYPE_CHECKING:
    from robpath.engine.simulation import Simulation

MODE_DESCENDING = 0      # following the potential field
MODE_WALL_FOLLOWING = 1
MODE_RANDOM_WALK = 2
MODE_NAMES = ("descending", "wall-following", "random-walk")


@dataclass
class Surroundings:
    """What a technique may read of the run at any moment: when it is bound, when the obstacles change, and in
    ``goal_frame``. Every array has the robot index on axis 0 and is the engine's own (read it, do not write it).

    n_robots : int; pos (N, 2) [m]; radius, max_speed [m/s], sensor_range [m] : (N,); dt [s]; step_count : int
    arrived : (N,) bool; target_index : (N,) int (−1: none); target_pos : (T, 2) [m]
    enabled : (N,) bool, False for a robot that takes no command (a lost real robot); manual : (N,) bool, driven
    by hand
    field : the scenario's field parameters (ρ0, α, ρ0,r, ...); world : the scenario's world (size, walls)
    obstacle_shapes : the obstacles as the scenario holds them (at their start positions)
    geometry : their capsules as the engine measures them (``ObstacleGeometry``: ids, bounds, edges, owners)
    obstacles_near(points (K, 2), reach (K,)) : the (point, obstacle) pairs within reach of each point, as
    ``ObstaclePairs`` (the engine's obstacle index, maps included)
    """

    n_robots: int
    pos: np.ndarray
    radius: np.ndarray
    max_speed: np.ndarray
    sensor_range: np.ndarray
    dt: float
    step_count: int
    arrived: np.ndarray
    target_index: np.ndarray
    target_pos: np.ndarray
    enabled: np.ndarray
    manual: np.ndarray
    field: FieldParams
    world: World
    obstacle_shapes: tuple
    geometry: ObstacleGeometry
    obstacles_near: Callable[[np.ndarray, np.ndarray], ObstaclePairs]


@dataclass
class StepContext(Surroundings):
    """What a technique may read in one step: the ``Surroundings``, the robots' motion, what they sense and the
    forces on them. Every array has the robot index on axis 0.

    heading_unit : ((N,), (N,)) cos and sin of the headings; speed : (N,) [m/s] of the last step
    force : (N, 2) total potential-field force (attractive + obstacle + robot repulsion)
    attractive : (N, 2); to_goal : (N, 2) q_g − q [m]; rho_g : (N,) [m]
    obstacles : the sensed (robot, obstacle) pairs; nearest_obstacle : (N,) index or −1, nearest_clearance (N,)
    [m] (inf when none is sensed), nearest_normal (N, 2) unit vector away from it, nearest_point (N, 2)
    clearance : (N,) the smallest sensed clearance to obstacles and robots [m]
    stuck_steps : (N,) steps since the robot last made net progress; active : (N,) bool robots that navigate
    held : (N,) bool robots the Petri net holds still this step (not parked ones)
    robot_pairs : (2, P) robot pairs i < j within the engine's robot reach (ρ0,r + 2r);
    robot_clearance : (P,) rim to rim [m]; robot_unit : (P, 2) unit vector from robot j to robot i
    rng_for(rows) : the random stream that draws for the robots ``rows`` (ascending), one draw each, in row order
    robots_within(rows, reach) : every pair (a, b) of a robot a in ``rows`` and a robot b ≠ a with centres within
    ``reach`` [m], as arrays (a, b, distance), from the engine's neighbour tree
    unpark(rows) : parked robots ``rows`` leave their targets and navigate again (a technique sends them to make
    way); they park again when next inside their targets, unless ``Technique.may_arrive`` holds them back
    """

    heading_unit: tuple[np.ndarray, np.ndarray]
    speed: np.ndarray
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
    rng_for: Callable[[np.ndarray], np.random.Generator]
    robots_within: Callable[[np.ndarray, float], tuple[np.ndarray, np.ndarray, np.ndarray]]
    unpark: Callable[[np.ndarray], None]


class Technique:
    """A navigation technique. Subclasses set ``name``, ``summary`` and ``repulsion``.

    ``steer_force`` returns the (N, 2) vector each robot steers by; the default is the field force itself.
    ``mode`` is (N,) int8 of MODE_* values, readable by a view.

    A technique reads the run only through what its hooks are handed: the ``Surroundings`` (``bind``,
    ``obstacles_changed``, ``goal_frame``) and the ``StepContext`` (``steer_force``), which name everything it
    may use. ``steer_force`` is handed the Simulation too, as it always was, so that techniques written against
    it keep working; the built-in techniques do not read it.
    """

    name: ClassVar[str] = ""
    summary: ClassVar[str] = ""
    repulsion: ClassVar[str] = "modified"     # "classic" or "modified"
    #: the modes the values of ``mode`` name, in value order: (name, colour of the view's Colour by Escape Mode)
    #: each; a technique with modes of its own lists them here, and the window's legend and colours follow
    modes: ClassVar[tuple[tuple[str, str], ...]] = (("descending", "#1f77b4"),)
    #: whether the robot–robot repulsion gets the scenario's rotational term (``field.robot_vortex``); a technique
    #: whose own steering already decides the side robots pass on turns it off
    robot_vortex: ClassVar[bool] = True
    #: whether robots parked on their targets step aside for a robot they block: then no order of parking walls a
    #: robot out of its target for good, and every target of one robot is open (``docs/crowds.md`` §12)
    parked_make_way: ClassVar[bool] = False

    def __init__(self) -> None:
        self.mode = np.zeros(0, np.int8)

    def bind(self, around: Surroundings) -> None:
        """Allocate per-robot state for the run's robots (also on Start Again)."""
        self.mode = np.zeros(around.n_robots, np.int8)

    def steer_force(self, sim: "Simulation", ctx: StepContext) -> np.ndarray:
        return ctx.force

    def goal_frame(self, around: Surroundings, to_goal: np.ndarray, rho_g: np.ndarray, goal_unit: np.ndarray):
        """(to_goal (N, 2), ρ_g (N,), n_RG (N, 2)) the attraction and the modified repulsion use: the straight line
        to the target by default; a technique may put a distance through free space in its place (wavefront)."""
        return to_goal, rho_g, goal_unit

    def may_arrive(self, around: Surroundings) -> np.ndarray | None:
        """(N,) bool: the robots that may park on reaching their targets now (None: all). Asked only when some robot
        not yet parked is inside its target: a technique that sends parked robots off their targets to make way
        (``StepContext.unpark``) keeps them from parking again on their way out."""
        return None

    def obstacles_changed(self, around: Surroundings) -> None:
        """Obstacles were moved, added or removed (a drag in the editor, a moving obstacle's new position)."""
