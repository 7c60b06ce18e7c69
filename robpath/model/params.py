"""Scenario parameters: the world and the tunable numbers, with the defaults of the file format."""

from __future__ import annotations

from dataclasses import dataclass

PRIORITY_RULES = ("closer-to-target", "lower-id", "farther-from-target")


@dataclass(frozen=True)
class World:
    """The rectangular world, origin at the bottom-left corner.

    width, height : float [m], > 0
    walls : bool, whether the border is an obstacle
    """

    width: float = 100.0
    height: float = 70.0
    walls: bool = True


@dataclass(frozen=True)
class FieldParams:
    """Potential-field parameters (``field:``).

    delta : attractive gain δ [1/s]
    m : attractive exponent (2 gives the linear spring δ(q_g − q))
    alpha : obstacle repulsive gain α
    rho0 : obstacle influence distance ρ0 [m], measured from the robot's rim
    n : exponent of the target factor (ρ_g / L_g)^n of the modified repulsion
    length_scale : L_g [m]
    robot_alpha : repulsive gain between robots
    robot_rho0 : influence distance between robots [m], rim to rim
    robot_vortex : weight of the rotational part of the robot–robot repulsion (its push turned 90° to the
      right of a robot heading at the other), so that robots pass on the same side; 0 gives the paper's field
    robot_bounded_push : True: in the modified form, a robot not parked pushes a robot bound for an open target
      with ρ_g no larger than L_g or the push's reach ρ0,r + r_i + r_j, whichever is smaller, so the factor is at
      most 1 (``docs/crowds.md`` §9, §10, §12); False gives the paper's factor (ρ_g / L_g)^n
    robot_horizon : look-ahead τ [s] of the reciprocal avoidance between robots bound for open targets
      (``docs/crowds.md`` §11, §12); 0 turns it off
    """

    delta: float = 1.0
    m: float = 2.0
    alpha: float = 1.0
    rho0: float = 2.0
    n: float = 2.0
    length_scale: float = 1.0
    robot_alpha: float = 1.0
    robot_rho0: float = 1.0
    robot_vortex: float = 4.0
    robot_bounded_push: bool = True
    robot_horizon: float = 1.5


@dataclass(frozen=True)
class SimParams:
    """Simulation clock, randomness and arrival (``sim:``).

    dt : step [s]; max_steps : headless step budget; seed : seed of every random choice; settle : robots that share
    a target go on toward its centre before they park (False: they park where they enter it, as in the paper)
    """

    dt: float = 0.05
    max_steps: int = 20000
    seed: int = 0
    settle: bool = True


@dataclass(frozen=True)
class ConflictParams:
    """The Petri-net conflict resolver (``conflicts:``).

    priority : one of PRIORITY_RULES
    horizon : look-ahead of the predicted closest approach [s]
    margin : extra safety distance [m]; None means one robot radius
    give_way : True: a Task 4 loser and a Task 6 waiter give way (they never move toward the robots they wait
      for, but may step aside); False: they stand still, as in the paper
    """

    enabled: bool = True
    priority: str = "closer-to-target"
    horizon: float = 2.0
    margin: float | None = None
    give_way: bool = True


@dataclass(frozen=True)
class RobotDefaults:
    """Values every robot takes unless it sets its own (``robot_defaults:``).

    radius : [m], >= 0 (0 is the paper's mass point)
    max_speed : [m/s]
    max_turn_rate : [deg/s]
    sensor_range : [m]; obstacles and robots farther than this are unknown to the robot
    """

    radius: float = 0.25
    max_speed: float = 1.0
    max_turn_rate: float = 120.0
    sensor_range: float = 3.0
