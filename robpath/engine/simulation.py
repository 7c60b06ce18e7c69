"""Simulation: owns the robots' state arrays and advances them one step at a time.

One step is ``advance(plan())`` once the moving obstacles have moved, and ``plan`` reads top to bottom: the goal
frame → sense (obstacles and robots within each robot's reach) → record contacts → forces → the Petri net
decides who must stand still → the technique's steering vector, from its context → heading-angle steering with
the speed law → the half-gap cap on the motion toward each contact (a robot bound for an open target that the cap
would hold back, or whose plan leaves a half-plane of its reciprocal avoidance, steers again, to the nearest velocity
its contacts and half-planes allow). ``advance`` integrates the plan, then arrivals and metrics.
Everything is deterministic for a scenario and seed. Angles are radians inside, degrees in the model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np
from scipy.spatial import cKDTree

from robpath.engine import fields
from robpath.engine.avoidance import HalfPlanes, half_planes, least_change
from robpath.engine.budget import check_robot_pairs
from robpath.engine.constants import PROGRESS_WINDOW
from robpath.engine.geometry import DTYPE, ObstaclePairs, build_geometry, first_of_each, length, max_moved, unit_rows
from robpath.engine.heap import keep_freed_heap
from robpath.engine.metrics import Metrics
from robpath.engine.motion import ObstacleMotion
from robpath.engine.raster import obstacle_index
from robpath.engine.steering import steer, wrap_angle, wrap_turned
from robpath.engine.techniques import StepContext, Surroundings, make_technique
from robpath.engine.techniques.base import MODE_DESCENDING
from robpath.model.obstacles import translated
from robpath.model.parking import open_targets, spaced_targets
from robpath.model.placement import expand_robots
from robpath.model.scenario import Scenario
from robpath.model.shapes import bounding_box

SPEED_GAIN = 1.0          # k_v [m/s per unit force]: v ≤ k_v|F|, so robots slow where the field flattens
SAFETY_FRACTION = 0.5     # v·Δt ≤ ½·c_min: two robots closing on each other each cover at most half the gap
CONTACT_FLOOR = 1e-6      # [m] the cap keeps gaps above this; at or below it a robot may only move along or away
NEIGHBOUR_SKIN = 0.5      # [m] margin of the robot-pair list, rebuilt once some robot has moved half of it
STUCK_FRACTION = 1 / 30   # net displacement below this share of v_max·W·Δt is no progress (W = PROGRESS_WINDOW)
HELD_SHARE = 0.9          # a robot bound for an open target that the cap would slow below this share of its
                          # planned speed takes the nearest velocity its contacts allow (docs/crowds.md §10)
SPACED_VORTEX_SHARE = 0.5  # without the avoidance, the share of field.robot_vortex that turns a robot bound for
                          # an open target (§10, §12)
AVOIDING_VORTEX_SHARE = 0.25  # with the avoidance, the share of field.robot_vortex that turns such a robot (§11)
AVOIDANCE_SHARE = 0.5     # the share of the reciprocal avoidance a robot takes against one that avoids too (§11)
MAKE_WAY_GAP = 1.0        # [m] a robot giving way this near the robot it waits for and a parked robot ...
HELD_UP_SHARE = 0.5       # ... while that one moves at under this share of its planned speed makes way for it (§13)
SETTLE_WINDOW = 20        # [steps] a robot inside a target it shares parks once it has come no nearer the centre ...
SETTLE_GAIN = 0.05        # [m] ... by this much for that long: the target fills from its centre, not its rim
PROJECTION_SWEEPS = 8     # averaged projections onto the contacts' half-planes (Cimmino's method)


@dataclass(frozen=True)
class Event:
    """Something that happened to a robot at a step: kind is "arrived" or "collided"."""

    step: int
    kind: str
    robot: int
    other: str = ""


@dataclass(frozen=True)
class StepPlan:
    """The commands ``plan`` computed for the current poses, which ``advance`` integrates.

    speed (N,) [m/s] and omega (N,) [rad/s]: the commands; heading_unit: (cos, sin) (N,) of the headings after
    the turn (``advance`` needs no trigonometry for them); context: what the technique read; held (N,) bool: robots
    the Petri net holds still (not parked ones); pinned (N,) bool or None: held again by the same partner after
    their record timed out; events: the contacts found at the planned poses; avoiding (N,) bool: the robots that
    avoided the others reciprocally, and so gave way by avoidance, not by never closing (``docs/crowds.md`` §11).
    """

    speed: np.ndarray
    omega: np.ndarray
    heading_unit: tuple[np.ndarray, np.ndarray]
    context: StepContext
    held: np.ndarray
    pinned: np.ndarray | None
    events: tuple[Event, ...]
    avoiding: np.ndarray


class Simulation:
    """N robots navigating one scenario.

    State arrays (read them, do not resize them): pos (N, 2) [m], heading (N,) [rad], vel (N, 2) [m/s] of the
    last step, speed (N,) [m/s], radius (N,) [m], arrived (N,) bool, target_index (N,) int (−1: none),
    path_length (N,) [m]; ``place`` (N,) the Petri-net place, ``mode`` (N,) the technique's mode.
    """

    def __init__(self, scenario: Scenario, technique: str | None = None, seed: int | None = None):
        keep_freed_heap()       # a step's temporary arrays reuse the last step's memory (robpath.engine.heap)
        self.scenario = scenario
        self.technique_name = technique or scenario.technique
        self.seed = scenario.sim.seed if seed is None else seed
        self.dt = float(scenario.sim.dt)
        robots = expand_robots(scenario)        # per-robot objects: read into arrays here, not kept
        self.ids = [r.id for r in robots]
        self.n_robots = len(robots)
        n = self.n_robots
        self._initial_pos = np.array([r.position for r in robots], DTYPE).reshape(n, 2)
        self._initial_heading = np.radians(np.array([r.heading for r in robots], DTYPE))
        self.radius = np.array([r.radius for r in robots], DTYPE)
        self.max_speed = np.array([r.max_speed for r in robots], DTYPE)
        self.max_turn_rate = np.radians(np.array([r.max_turn_rate for r in robots], DTYPE))
        self.sensor_range = np.array([r.sensor_range for r in robots], DTYPE)
        turn_limit = self.max_turn_rate * self.dt        # cos and sin of the largest turn in a step, for steering
        self._turn_limit_unit = (np.cos(turn_limit), np.sin(turn_limit))
        self.target_ids = [t.id for t in scenario.targets]
        self.target_pos = np.array([t.position for t in scenario.targets], DTYPE).reshape(-1, 2)
        self.target_radius = np.array([t.radius for t in scenario.targets], DTYPE)
        index_of = {tid: k for k, tid in enumerate(self.target_ids)}
        self.target_index = np.array([index_of.get(r.target, -1) for r in robots], np.intp)
        self._kinds: TargetKinds | None = None        # _target_kinds(), found again when the targets change
        # the clearance cap needs to see everything within one step's reach, whatever the sensor range
        self.step_reach = 2 * self.max_speed * self.dt + 1e-6
        self.safety_range = np.maximum(self.sensor_range, self.step_reach)
        self.technique = make_technique(self.technique_name)
        check_robot_pairs(self._initial_pos, self._pair_list_reach(self.robot_pair_reach()) + NEIGHBOUR_SKIN)
        self.notes: list[str] = []
        self._heading_unit: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None   # (headings, cos, sin)
        self._obstacle_velocity: np.ndarray | None = None    # (M, 2) [m/s] this step's, None: no obstacle moves
        # the obstacles, their geometry, motion and index: set by set_obstacles
        self.obstacles: tuple = ()
        self.geometry = None
        self.motion: ObstacleMotion | None = None
        self._motion_ids: tuple = ()           # the obstacles the motion's offsets belong to
        self._map_exact = self._map_precise = 0.0
        self.index = None
        self._reset_state()
        self.set_obstacles(scenario.obstacles)
        self.reset()

    # ----------------------------------------------------------------- state
    def reset(self) -> None:
        """Back to the initial state exactly (the GUI's Start Again): robots at their starts, moving obstacles
        back at their start positions; edits made to the obstacles and targets are kept."""
        if self.motion.moving:
            self.set_obstacles(self.obstacles, keep_motion=False)
        self._reset_state()
        self.technique.bind(self._surroundings())
        self._arrive(self.events)

    def _reset_state(self) -> None:
        """The robots' state, the counters and the bookkeeping of a run, as at its start."""
        n = self.n_robots
        self.pos = self._initial_pos.copy()
        self.heading = self._initial_heading.copy()
        self.vel = np.zeros((n, 2), DTYPE)
        self.speed = np.zeros(n, DTYPE)
        self.turn_rate = np.zeros(n, DTYPE)
        self.arrived = np.zeros(n, bool)
        self.arrival_step = np.full(n, -1, np.int64)
        self._settle_best = np.full(n, np.inf)           # [m] nearest to the centre of a shared target, inside it
        self._settle_since = np.zeros(n, np.int64)       # steps since that last came SETTLE_GAIN nearer
        self.manual = np.zeros(n, bool)
        self.manual_command = np.zeros((n, 2), DTYPE)   # (v [m/s], ω [rad/s]) of hand-driven robots
        self.enabled = np.ones(n, bool)                 # False: the robot takes no command (a lost real robot)
        self.step_count = 0
        self.time = 0.0
        self.rng = np.random.default_rng(self.seed)
        self._pairs_at = None          # robot-pair list: positions it was built at, its reach, its pairs
        self._pairs_reach = -1.0
        self._pairs: np.ndarray | None = None
        self._pairs_tree: cKDTree | None = None        # the tree the pair list was found with
        self._tree: cKDTree | None = None              # robot_tree, built at step _tree_step
        self._tree_step = None
        self.metrics = Metrics(n)
        self._anchor = self.pos.copy()
        self._anchor_step = np.zeros(n, np.int64)
        self.events: list[Event] = []
        self.last_plan: StepPlan | None = None      # the plan of the last step (its context, the net's holds)
        self.conflicts = None
        if self.scenario.conflicts.enabled:
            from robpath.engine.conflicts import ConflictNet, ConflictSettings
            settings = ConflictSettings.from_params(self.scenario.conflicts, self.scenario.field.robot_rho0, self.dt)
            self.conflicts = ConflictNet(n, settings)
            self.conflicts.start()

    def rng_for(self, rows: np.ndarray) -> np.random.Generator:
        """The random stream that draws for the robots ``rows`` (ascending), one draw each, in row order: the
        run's one stream. A batch of worlds (``engine/batch.py``) draws each world's share from its own stream."""
        return self.rng

    @property
    def path_length(self) -> np.ndarray:
        return self.metrics.path_length

    @property
    def place(self) -> np.ndarray:
        """(N,) int8 Petri-net place of every robot (Task 2 for all when the net is off)."""
        if self.conflicts is None:
            return np.where(self.arrived, 0, 1).astype(np.int8)     # Task 1 (parked) or Task 2 (moving)
        return self.conflicts.place

    @property
    def mode(self) -> np.ndarray:
        return self.technique.mode

    @property
    def all_arrived(self) -> bool:
        reachable = self.target_index >= 0
        return bool(np.all(self.arrived[reachable])) and bool(reachable.any())

    # ------------------------------------------------------------- obstacles
    def set_obstacles(self, obstacles, keep_motion: bool = True) -> None:
        """Replace the obstacles (an edit in the GUI); the robots react from the next step on.

        ``obstacles`` are at their start positions; moving obstacles keep how far they have got (matched by id)
        unless ``keep_motion`` is False.
        """
        self.obstacles = tuple(obstacles)
        f = self.scenario.field
        self.geometry = build_geometry(self.obstacles, self.scenario.world, f.alpha)
        old = self.motion
        bounds = np.array([bounding_box(o) for o in self.obstacles], DTYPE).reshape(-1, 4)
        self.motion = ObstacleMotion([o.motion for o in self.obstacles], bounds,
                                     (self.scenario.world.width, self.scenario.world.height))
        if old is not None and keep_motion:
            self.motion.time = old.time
            was = {o.id: k for k, o in enumerate(self._motion_ids)}
            for k, o in enumerate(self.obstacles):
                j = was.get(o.id)
                if j is not None and o.motion is not None and o.motion == self._motion_ids[j].motion:
                    self.motion.offset[k] = old.offset[j]
                    self.motion.velocity[k] = old.velocity[j]
                    self.geometry.translate(k, *old.offset[j])
        self._motion_ids = self.obstacles
        reach = float(np.max(self.radius + np.maximum(self.safety_range, 0), initial=0.0))
        reach = max(reach, f.rho0 + float(np.max(self.radius, initial=0.0)))
        # maps measure exactly within what a robot's rim may cover in a step (the speed cap's clearance)
        self._map_exact = float(np.max(self.radius + 2 * self.max_speed * self.dt, initial=0.0)) + 1e-6
        self._map_precise = f.rho0 + float(np.max(self.radius, initial=0.0))     # where the repulsion acts
        self.index = obstacle_index(self.geometry, reach, self._map_exact, self._map_precise)
        self.technique.obstacles_changed(self._surroundings())

    def set_targets(self, targets, robot_targets: list[str | None] | None = None) -> None:
        """Replace the targets (an edit in the GUI) and, optionally, every robot's target id (None: none).

        Robots keep their poses; a robot whose target changed, or that no longer lies inside its target, is no
        longer parked.
        """
        old_names = list(self.target_ids)
        self.target_ids = [t.id for t in targets]
        self.target_pos = np.array([t.position for t in targets], DTYPE).reshape(-1, 2)
        self.target_radius = np.array([t.radius for t in targets], DTYPE)
        if robot_targets is None:       # the same target names as before
            robot_targets = [old_names[k] if k >= 0 else None for k in self.target_index]
        index_of = {tid: k for k, tid in enumerate(self.target_ids)}
        new_index = np.array([index_of.get(t, -1) if t is not None else -1 for t in robot_targets], np.intp)
        changed = new_index != self.target_index
        self.target_index = new_index
        self._kinds = None
        has = new_index >= 0
        rho = np.full(self.n_robots, np.inf)
        rho[has] = np.hypot(*(self.target_pos[new_index[has]] - self.pos[has]).T)
        # no target left: nothing to be inside (the gather below would index an empty array)
        reach = self.target_radius[np.maximum(new_index, 0)] if len(self.target_radius) else np.zeros(self.n_robots)
        still_in = has & (rho <= reach)
        unpark = self.arrived & (changed | ~still_in)
        self.arrived[unpark] = False
        self.arrival_step[unpark] = -1
        self._arrive(self.events)

    def move_obstacle(self, obstacle_id: str, dx: float, dy: float) -> None:
        """Translate one obstacle by (dx, dy) [m] at once (a drag)."""
        k = self._obstacle_index(obstacle_id)
        obstacles = list(self.obstacles)
        obstacles[k] = translated(obstacles[k], dx, dy)
        self.set_obstacles(obstacles)

    def remove_obstacle(self, obstacle_id: str) -> None:
        k = self._obstacle_index(obstacle_id)
        self.set_obstacles(self.obstacles[:k] + self.obstacles[k + 1:])

    def _obstacle_index(self, obstacle_id: str) -> int:
        for k, o in enumerate(self.obstacles):
            if o.id == obstacle_id:
                return k
        raise KeyError(obstacle_id)

    # --------------------------------------------------------------- control
    def drive(self, robot: int, v: float, omega_deg: float) -> None:
        """Drive robot by hand: speed v [m/s] and turn rate [deg/s], within its limits and the safety cap."""
        self.manual[robot] = True
        self.manual_command[robot] = (v, math.radians(omega_deg))

    def release(self, robot: int) -> None:
        """Hand a hand-driven robot back to the technique."""
        self.manual[robot] = False
        self.manual_command[robot] = 0.0
        if self.target_index[robot] >= 0:
            self.arrived[robot] = False
            self._arrive(self.events)

    def unpark(self, rows: np.ndarray) -> None:
        """Parked robots ``rows`` leave their targets (a technique sends them to make way): they navigate again,
        and park again once the technique lets them (``Technique.may_arrive``)."""
        self.arrived[rows] = False
        self.arrival_step[rows] = -1

    def with_field(self, **changes) -> None:
        """Change field parameters live (δ, α, ρ0, n, ...)."""
        self.scenario = self.scenario.with_(field=replace(self.scenario.field, **changes))
        self.set_obstacles(self.obstacles)

    def set_technique(self, name: str) -> None:
        """Switch technique live; per-robot escape state starts afresh."""
        self.technique = make_technique(name)
        self.technique_name = name
        self.technique.bind(self._surroundings())

    # ------------------------------------------------------------------ step
    def step(self) -> list[Event]:
        """Advance one Δt; returns the events of this step."""
        self._move_obstacles()
        return self.advance(self.plan())

    def _move_obstacles(self) -> None:
        """The moving obstacles' motion over this step, and the index found again round their new places."""
        moved = self.motion.advance(self.dt)
        self._obstacle_velocity = np.zeros((self.geometry.n_obstacles, 2)) if moved else None
        for k, dx, dy in moved:
            self.geometry.translate(k, dx, dy)
            self._obstacle_velocity[k] = (dx / self.dt, dy / self.dt)
        if moved:      # the index keeps the edges it found near each robot: find them again
            self.index = obstacle_index(self.geometry, self.index.reach, self._map_exact, self._map_precise)
            self.technique.obstacles_changed(self._surroundings())

    def plan(self) -> StepPlan:
        """Commands for the current poses: speed (N,) [m/s] and turn rate (N,) [rad/s], in a plan that ``advance``
        takes. Changes no pose; records the contacts of the current poses in the metrics.

        In real-robot mode the poses are measured and these commands are sent instead of integrated.
        """
        events: list[Event] = []
        to_goal, rho_g, goal_unit = self._goal_frame()
        sensed = self._sense()
        self._record_contacts(sensed, events)
        force, attractive = self._forces(sensed, to_goal, rho_g, goal_unit)
        standing, held, pinned, give_way = self._hold(sensed, rho_g)
        active = ~standing & ~self.arrived & (self.target_index >= 0) & self.enabled & ~self.manual
        avoiding = self._avoiding(active)
        if pinned is not None:
            # a robot that gives way by avoiding steers by the field: it is navigating, not waiting, so the stuck
            # detector counts it as it counts any robot (three robots knotted at a block's corner renegotiated
            # among themselves for 460 s without ever being found stuck)
            held = held & ~avoiding
            pinned = pinned & held
        ctx = self._context(sensed, force, attractive, to_goal, rho_g, active, held)
        steer_by = self.technique.steer_force(self, ctx)
        speed, omega, (new_cos, new_sin) = self._steer(steer_by, rho_g, active)
        contacts = self._cap_contacts(sensed, _without_sources(give_way, avoiding))
        capped = self._directional_cap(speed, new_cos, new_sin, contacts)
        planned = _planned_velocity(steer_by, speed)
        planes = self._avoidance(sensed, avoiding, give_way, planned)
        rows, allowed = self._nearest_allowed_velocity(planned, speed, contacts, planes,
                                                       active & (capped < HELD_SHARE * speed))
        if len(rows):
            # steering is row by row: only these robots steer again, the others' commands stand; the speed law
            # v ≤ k_v|F| makes the velocity's length the speed
            speed[rows], omega[rows], (new_cos[rows], new_sin[rows]) = self._heading_steer(
                allowed / SPEED_GAIN, rho_g, rows)
            capped = self._directional_cap(speed, new_cos, new_sin, contacts)
        speed = capped
        plan = StepPlan(speed, omega, (new_cos, new_sin), ctx, held, pinned, tuple(events), avoiding)
        self.last_plan = plan
        return plan

    def _hold(self, sensed: "_Sensed", rho_g: np.ndarray):
        """The Petri net's say for this step: (standing, held, pinned, give_way).

        standing (N,) bool: robots that take no step (parked ones included); held (N,) bool: robots waiting in the
        net (standing or giving way, not parked); pinned (N,) bool or None (no net): held again by the same
        partner after a record with it timed out, pinned together, not in traffic; give_way (2, E) or None: the
        edges (robot, robot it waits for) along which a robot giving way may not close at all.
        """
        if self.conflicts is None:
            standing = self.arrived.copy()
            return standing, standing & ~self.arrived, None, None
        self.conflicts.update(self.step_count, self.pos, self.vel, self.radius, rho_g, self.arrived,
                              self.stuck_steps(), sensed.pairs)
        standing = self.conflicts.hold()
        held = standing & ~self.arrived
        pinned = held & self.conflicts.renegotiated
        give_way = None
        if self.conflicts.settings.give_way:
            standing = self.conflicts.standing()
            give_way = self.conflicts.waits_for_edges()
        return standing, held, pinned, give_way

    def _steer(self, steer_by: np.ndarray, rho_g: np.ndarray, active: np.ndarray):
        """Heading-angle steering toward ``steer_by`` (N, 2) with the speed law, for the robots that navigate, and
        the commands of the hand-driven ones: (speed (N,) [m/s], omega (N,) [rad/s], (cos, sin) after the turn)."""
        speed, omega, (new_cos, new_sin) = self._heading_steer(steer_by, rho_g, slice(None))
        cos_h, sin_h = self.heading_unit
        speed = np.where(active, speed, 0.0)
        omega = np.where(active, omega, 0.0)
        new_cos = np.where(active, new_cos, cos_h)      # what does not steer does not turn
        new_sin = np.where(active, new_sin, sin_h)
        if self.manual.any():
            m = self.manual & self.enabled
            limit = self.max_turn_rate[m]
            omega[m] = np.clip(self.manual_command[m, 1], -limit, limit)
            speed[m] = np.clip(self.manual_command[m, 0], -self.max_speed[m], self.max_speed[m])
            turned = self.heading[m] + omega[m] * self.dt
            new_cos[m], new_sin[m] = np.cos(turned), np.sin(turned)
        return speed, omega, (new_cos, new_sin)

    def _heading_steer(self, steer_by: np.ndarray, rho_g: np.ndarray, rows):
        """Heading-angle steering with the speed law of the robots ``rows`` (an index array, or slice(None) for
        all) toward ``steer_by`` (R, 2): (speed, omega, (cos, sin) after the turn), each (R,)."""
        speed_cap = np.minimum(self.max_speed[rows], SPEED_GAIN * length(steer_by[:, 0], steer_by[:, 1]))
        speed_cap = np.minimum(speed_cap, rho_g[rows] / self.dt)
        cos_h, sin_h = self.heading_unit
        limit_cos, limit_sin = self._turn_limit_unit
        return steer(cos_h[rows], sin_h[rows], steer_by, self.max_turn_rate[rows], self.dt, speed_cap,
                     limit_unit=(limit_cos[rows], limit_sin[rows]))

    def _directional_cap(self, speed: np.ndarray, cos_h: np.ndarray, sin_h: np.ndarray, contacts) -> np.ndarray:
        """The hard safety cap, per contact and along the motion: for every sensed obstacle and robot, with n the
        unit normal pointing away from it and c the gap, the closing speed v·(−n) ≤ ½·(c − floor)/Δt (less what
        a moving obstacle closes itself). Motion along or away from a contact is never held back, so a robot at
        the floor can still leave it, and one touching a neighbour is still capped toward all the others.

        speed (N,) [m/s] signed (a hand-driven robot may reverse); cos_h, sin_h (N,) the heading it will move
        along; contacts: ``_cap_contacts``, the giving-way edges (robot, robot it waits for) among them, along
        which a robot may not close at all. Returns the capped speeds. Two robots closing on each other each cover
        at most half their gap, and |q + δ| ≥ |q| + δ·q̂ makes that a bound on the new distance whatever the
        tangential motion.
        """
        robot, normal, allow = contacts
        # closing speed of each contact at the planned speed: v·(−n) = −s (h·n)
        closing = -speed.take(robot) * (cos_h.take(robot) * normal[:, 0] + sin_h.take(robot) * normal[:, 1])
        over = np.flatnonzero(closing > allow)
        if len(over) == 0:
            return speed
        factor = np.ones(self.n_robots)
        np.minimum.at(factor, robot.take(over), allow.take(over) / closing.take(over))
        return speed * factor

    def _cap_contacts(self, sensed: "_Sensed", give_way: np.ndarray | None):
        """Every contact the directional cap holds a robot to: (robot (C,), unit normal away from the obstacle or
        robot (C, 2), closing speed allowed (C,) [m/s], at least 0). The sensed obstacles and robot pairs (half the
        gap less the floor in a step), and the edges of giving way (``give_way`` (2, E) or None), which allow none."""
        o_robot, o_normal, o_allow = self._obstacle_contacts(sensed)
        i, j = sensed.pairs
        r_allow = SAFETY_FRACTION * (sensed.robot_clearance - CONTACT_FLOOR) / self.dt
        robot = np.concatenate([o_robot, i, j])
        normal = np.concatenate([o_normal, sensed.robot_unit, -sensed.robot_unit])
        allow = np.maximum(np.concatenate([o_allow, r_allow, r_allow]), 0.0)
        if give_way is not None and give_way.shape[1]:
            # giving way (Petri net): no closing at all on a robot waited for
            src, dst = give_way
            d = self.pos.take(src, axis=0) - self.pos.take(dst, axis=0)
            robot = np.concatenate([robot, src])
            normal = np.concatenate([normal, unit_rows(d, length(d[:, 0], d[:, 1]))])
            allow = np.concatenate([allow, np.zeros(len(src))])
        return robot, normal, allow

    def _avoiding(self, active: np.ndarray) -> np.ndarray:
        """(N,) bool: the robots that avoid the others reciprocally this step (``docs/crowds.md`` §11), unless
        ``field.robot_horizon`` is 0: the navigating ones bound for open targets that follow the field. A robot
        that follows a wall or walks at random escapes by the escape layer's rules, and the avoidance only held
        it back: two robots swapping through a corridor with the net off never both got home."""
        if self.scenario.field.robot_horizon <= 0 or len(self.target_pos) == 0 or self.n_robots < 2:
            return np.zeros(self.n_robots, bool)
        return active & self._bound_for_open(self.target_index) & (self.mode == MODE_DESCENDING)

    def _avoidance_reach(self) -> float:
        """[m] the centre distance within which two robots could touch within the horizon of the reciprocal
        avoidance at top speed, or 0 when no robot avoids (no horizon, or no robot bound for an open target)."""
        horizon = self.scenario.field.robot_horizon
        if (horizon <= 0 or self.n_robots < 2 or len(self.target_pos) == 0
                or not self._bound_for_open(self.target_index).any()):
            return 0.0
        return 2 * float(self.radius.max()) + 2 * float(self.max_speed.max()) * horizon

    def _avoidance(self, sensed: "_Sensed", avoiding: np.ndarray, give_way: np.ndarray | None,
                   planned: np.ndarray | None = None) -> HalfPlanes:
        """The half-planes of reciprocal avoidance of the robots ``avoiding`` (N,) bool, against every robot
        that could reach them within the horizon τ (``field.robot_horizon``) at top speed.

        A robot takes half of the avoidance of a robot that avoids too, and the whole of it against any other
        (parked, standing, hand-driven or bound for a target that is not open) and against a robot it gives way to in the
        Petri net (``give_way`` (2, E), robot → robot it waits for, or None): a loser or a waiter keeps out of
        the way of the robots it waits for over τ, while they go on as if it were not waiting. Each pair's
        change is found once and shared by its two robots (their normals are opposite); the pairs are those
        the step sensed with (``sensed.listed``). A robot that makes way (``_makes_way``, ``_in_gate``) avoids
        the velocity the robot it waits for plans (``planned`` (N, 2) [m/s], or None for none) rather than the one
        it has.
        """
        if not avoiding.any():
            empty = np.empty(0, np.intp)
            return HalfPlanes(empty, np.empty((0, 2)), np.empty(0))
        i, j, d_ij, dist = sensed.listed
        radius = self.radius.take(i) + self.radius.take(j)
        # pairs in contact are the cap's
        keep = np.flatnonzero((avoiding.take(i) | avoiding.take(j)) & (dist > radius)
                              & (dist <= self._avoidance_reach()))
        i, j, radius = i.take(keep), j.take(keep), radius.take(keep)
        vel_i, vel_j = self.vel.take(i, axis=0), self.vel.take(j, axis=0)
        change, normal = least_change(-d_ij.take(keep, axis=0), vel_i - vel_j, radius,
                                      float(self.scenario.field.robot_horizon))
        waited = _waited_for(give_way, self.n_robots)
        in_gate = self._in_gate(sensed) if planned is not None and (waited >= 0).any() else None
        gap = dist.take(keep) - radius if in_gate is not None else None
        planes = []
        for me, other, my_vel, sign in ((i, j, vel_i, 1.0), (j, i, vel_j, -1.0)):
            share = np.where(avoiding.take(other), AVOIDANCE_SHARE, 1.0)
            waits = (waited[:, 0].take(me) == other) | (waited[:, 1].take(me) == other)
            share[waits] = 1.0
            mine = np.flatnonzero(avoiding.take(me))
            mine_change, mine_normal = change.take(mine), sign * normal.take(mine, axis=0)
            if in_gate is not None and waits.any():
                way = np.flatnonzero(self._makes_way(me, other, gap, waits & in_gate.take(me), planned).take(mine))
                k = mine.take(way)
                mine_change[way], mine_normal[way] = least_change(
                    self.pos.take(other.take(k), axis=0) - self.pos.take(me.take(k), axis=0),
                    my_vel.take(k, axis=0) - planned.take(other.take(k), axis=0), radius.take(k),
                    float(self.scenario.field.robot_horizon))
            planes.append(half_planes(me.take(mine), my_vel.take(mine, axis=0), mine_change, mine_normal,
                                      share.take(mine)))
        return HalfPlanes(*(np.concatenate(parts) for parts in zip(*planes)))

    def _makes_way(self, me: np.ndarray, other: np.ndarray, gap: np.ndarray, waits: np.ndarray,
                   planned: np.ndarray) -> np.ndarray:
        """(P,) bool: of the pairs (``me``, ``other``) (P,) with rim gaps ``gap`` (P,) [m] in which me gives way to
        other in a gate (``waits`` (P,) bool, ``_in_gate``), those in which me holds other up: the two are within
        MAKE_WAY_GAP, and other moves at under HELD_UP_SHARE of the speed it plans (``planned`` (N, 2) [m/s];
        ``docs/crowds.md`` §13).

        Avoiding other's actual velocity, such a robot stood still in the gate: other, held up by it, hardly
        moved, so there was nothing to avoid, and the two danced there for 70 s in the random swaps.
        """
        moving = length(self.vel[:, 0].take(other), self.vel[:, 1].take(other))
        wants = length(planned[:, 0].take(other), planned[:, 1].take(other))
        return waits & (gap < MAKE_WAY_GAP) & (moving < HELD_UP_SHARE * wants)

    def _in_gate(self, sensed: "_Sensed") -> np.ndarray:
        """(N,) bool: the robots within MAKE_WAY_GAP of a parked robot and of no obstacle, where a robot makes way
        (§13). Among walls backing away cost more than it saved: the corridor swap and the maps' agents lost by
        it."""
        pi, pj = sensed.pairs
        close = sensed.robot_clearance < MAKE_WAY_GAP
        in_gate = np.zeros(self.n_robots, bool)
        in_gate[pi.compress(close & self.arrived.take(pj))] = True
        in_gate[pj.compress(close & self.arrived.take(pi))] = True
        in_gate[sensed.obstacles.robot.compress(sensed.obstacle_clearance < MAKE_WAY_GAP)] = False
        return in_gate

    def _nearest_allowed_velocity(self, planned: np.ndarray, speed: np.ndarray, contacts, planes: HalfPlanes,
                                  held_back: np.ndarray):
        """(rows (R,), velocities (R, 2) [m/s]): for the robots bound for open targets that are ``held_back``
        (N,) bool (those the cap would slow a lot) or whose plan leaves one of their half-planes of avoidance
        ``planes`` (``_avoidance``), the velocity nearest the planned one (``planned`` (N, 2) [m/s], of length
        ``speed`` (N,), ``_planned_velocity``), that keeps to every half-plane and that the directional cap allows
        toward every contact (``_cap_contacts``): −v·n ≤ allow for each, and no faster than the plan
        (``docs/crowds.md`` §10, §11).

        The cap scales a robot's whole speed by its tightest contact, so a robot whose steering points even a
        little into a neighbour at the floor stands still, and in the random swaps robots stood pressed
        together for 20 s at a time. The nearest allowed velocity keeps the motion along the contacts and drops
        only the part into them: the robot slides round its neighbours as ORCA's agents do. It is found by
        PROJECTION_SWEEPS averaged projections onto the violated half-planes and the disc of the planned speed
        (Cimmino's method, all robots at once), which need not land exactly inside them: safety does not rest on
        it, the cap still acts on the heading the robot turns to. Among packed targets that are not open (a
        lattice) the order in which robots park decides which targets stay reachable, and changing how robots pass
        there lost doorway robots, so robots bound for them steer as before (``docs/crowds.md`` §12).
        """
        none = np.empty(0, np.intp), planned[:0]
        if len(self.target_pos) == 0 or not (held_back.any() or len(planes.robot)):
            return none
        leaves = np.zeros(self.n_robots, bool)
        if len(planes.robot):
            outside = -(planned[:, 0].take(planes.robot) * planes.normal[:, 0]
                        + planned[:, 1].take(planes.robot) * planes.normal[:, 1]) > planes.allow
            leaves[planes.robot.compress(outside)] = True
        rows = np.flatnonzero((held_back & self._bound_for_open(self.target_index)) | leaves)
        if len(rows) == 0:
            return none
        robot = np.concatenate([contacts[0], planes.robot])
        normal = np.concatenate([contacts[1], planes.normal])
        allow = np.concatenate([contacts[2], planes.allow])
        slot = np.full(self.n_robots, -1, np.intp)
        slot[rows] = np.arange(len(rows))
        # v is kept within the planned speed, so a half-plane that allows the planned speed toward its normal
        # is never left and is left out
        limit = speed.take(rows)
        mine = np.flatnonzero((slot.take(robot) >= 0) & (allow < speed.take(robot)))
        who = slot.take(robot.take(mine))
        nx, ny, allow = normal[:, 0].take(mine), normal[:, 1].take(mine), allow.take(mine)
        v = planned.take(rows, axis=0)
        for _ in range(PROJECTION_SWEEPS):
            excess = np.maximum(-(v[:, 0].take(who) * nx + v[:, 1].take(who) * ny) - allow, 0.0)
            if not excess.any():
                break
            count = np.maximum(np.bincount(who, weights=excess > 0, minlength=len(rows)), 1.0)
            v[:, 0] += np.bincount(who, weights=excess * nx, minlength=len(rows)) / count
            v[:, 1] += np.bincount(who, weights=excess * ny, minlength=len(rows)) / count
            v *= np.minimum(1.0, limit / np.maximum(length(v[:, 0], v[:, 1]), 1e-300))[:, None]
        return rows, v

    def _obstacle_contacts(self, sensed: "_Sensed") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The obstacle contacts the cap holds each robot to: (robot (C,), unit normal away from the obstacle
        (C, 2), closing speed allowed (C,) [m/s], before the floor at 0)."""
        obs = sensed.obstacles
        sensed_obs = np.flatnonzero(sensed.obstacle_clearance <= self.safety_range.take(obs.robot))
        o_robot = obs.robot.take(sensed_obs)
        o_obstacle = obs.obstacle.take(sensed_obs)
        o_normal = obs.normal.take(sensed_obs, axis=0)
        o_clear = sensed.obstacle_clearance.take(sensed_obs)
        # an obstacle gives one pair (its nearest point, a map its nearest cell); the cap needs every edge and cell
        # a step could reach: the other wall of a concave corner, the next cell
        m_robot, m_obstacle, m_dist, m_normal = self.index.cap_contacts(self.pos, self.radius + self.step_reach)
        if len(m_robot):
            o_robot = np.concatenate([o_robot, m_robot])
            o_obstacle = np.concatenate([o_obstacle, m_obstacle])
            o_normal = np.concatenate([o_normal, m_normal])
            o_clear = np.concatenate([o_clear, m_dist - self.radius.take(m_robot)])
        o_allow = SAFETY_FRACTION * (o_clear - CONTACT_FLOOR) / self.dt
        moving = self._obstacle_velocity
        if moving is not None and len(o_robot):
            # a moving obstacle closes the gap by its own normal speed: leave that much of it to the obstacle
            u = moving.take(o_obstacle, axis=0)
            o_allow = o_allow - np.maximum(u[:, 0] * o_normal[:, 0] + u[:, 1] * o_normal[:, 1], 0.0)
        return o_robot, o_normal, o_allow

    def advance(self, plan: StepPlan) -> list[Event]:
        """Integrate the plan's commands over Δt (turn first, then move), then arrivals and metrics; returns the
        step's events (the plan's contacts, then the arrivals)."""
        self.heading[:] = wrap_turned(self.heading + plan.omega * self.dt)
        self._heading_unit = (self.heading.copy(), *plan.heading_unit)
        cos_h, sin_h = self.heading_unit
        self.vel = np.empty((self.n_robots, 2), DTYPE)
        np.multiply(plan.speed, cos_h, out=self.vel[:, 0])
        np.multiply(plan.speed, sin_h, out=self.vel[:, 1])
        step = self.vel * self.dt
        self.pos += step             # in place: a view may hold this array
        self.speed = plan.speed
        self.turn_rate = plan.omega
        return self._finish_step(step, plan.held, plan.pinned, list(plan.events))

    def observe(self, pos: np.ndarray, heading: np.ndarray, lost: np.ndarray | None = None,
                found: np.ndarray | None = None) -> list[Event]:
        """Real-robot mode: take measured poses instead of integrating, then arrivals and metrics.

        pos (N, 2) [m]; heading (N,) [rad]; lost (N,) bool: robots whose pose is stale. A lost robot takes no
        command and stays where it was last seen, a static obstacle to the others. found (N,) bool: robots whose
        pose is their first, which replaces the scenario's start (the way there is no path and no speed). The
        poses are the outcome of the last plan's commands, so the net's holds of that plan go into the stuck
        detector.
        """
        pos = np.asarray(pos, DTYPE)
        if lost is not None:
            self.enabled = ~np.asarray(lost, bool)
            pos = np.where(self.enabled[:, None], pos, self.pos)
            heading = np.where(self.enabled, heading, self.heading)
        moved = pos - self.pos
        if found is not None:
            moved[np.asarray(found, bool)] = 0.0
        self.vel = moved / self.dt
        self.speed = length(self.vel[:, 0], self.vel[:, 1])
        self.pos[:] = pos
        self.heading[:] = wrap_angle(np.asarray(heading, DTYPE))
        last = self.last_plan
        held = np.zeros(self.n_robots, bool) if last is None else last.held
        return self._finish_step(moved, held, None if last is None else last.pinned, [])

    def _finish_step(self, moved: np.ndarray, held: np.ndarray, pinned: np.ndarray | None,
                     events: list[Event]) -> list[Event]:
        """The end of every step, simulated or measured: moved (N, 2) [m] this step; held and pinned the net's
        holds (``StepPlan``); events the step's so far, which the arrivals join."""
        self.metrics.path_length += length(moved[:, 0], moved[:, 1])
        self.step_count += 1
        self.time = self.step_count * self.dt
        self._update_progress(held, pinned)
        self._arrive(events)
        self.events.extend(events)
        return events

    @property
    def heading_unit(self) -> tuple[np.ndarray, np.ndarray]:
        """(cos θ, sin θ) of the current headings, each (N,). Kept until the headings change: steering, the
        integration and the escape layer share it, and cos and sin are the dearest calls of a step."""
        cached = self._heading_unit
        if cached is None or not np.array_equal(cached[0], self.heading):
            cached = (self.heading.copy(), np.cos(self.heading), np.sin(self.heading))
            self._heading_unit = cached
        return cached[1], cached[2]

    @property
    def last_clearance(self) -> np.ndarray | None:
        """(N,) each robot's smallest sensed clearance [m] in the last planned step (inf: nothing sensed; None
        before the first): what the live clearance chart reads."""
        return None if self.last_plan is None else self.last_plan.context.clearance

    @property
    def last_context(self) -> StepContext | None:
        """The context the technique read in the last planned step (None before the first)."""
        return None if self.last_plan is None else self.last_plan.context

    def stuck_steps(self) -> np.ndarray:
        """(N,) steps since each robot last moved more than the progress threshold."""
        return self.step_count - self._anchor_step

    def measure(self) -> None:
        """Record contacts and clearances of the current state (the last step's result) into the metrics."""
        events: list[Event] = []
        self._record_contacts(self._sense(), events)
        self.events.extend(events)

    # --------------------------------------------------------------- helpers
    def _update_progress(self, held: np.ndarray, pinned: np.ndarray | None) -> None:
        """The stuck detector's anchor: a robot the net holds still is waiting, not stuck, so its count restarts.

        Except when the net holds it again by the same partner after their last record timed out: two robots
        pinned against each other (and parked robots) that take turns to win record after record would
        otherwise restart their counts for ever, and neither would ever be found stuck and escape. Their held
        steps then pause the count instead: they neither add to it nor wipe it out.
        """
        d = self.pos - self._anchor
        moved = length(d[:, 0], d[:, 1]) > STUCK_FRACTION * self.max_speed * PROGRESS_WINDOW * self.dt
        if pinned is None:
            pinned = np.zeros(self.n_robots, bool)
        moved |= held & ~pinned
        rows = np.flatnonzero(moved)        # row indices: boolean masks on (N, 2) arrays are far slower
        self._anchor[rows] = self.pos.take(rows, axis=0)
        self._anchor_step[rows] = self.step_count
        self._anchor_step[np.flatnonzero(pinned & ~moved)] += 1

    def _arrive(self, events: list[Event]) -> None:
        """Park the robots now inside their targets; an "arrived" event for each joins ``events``."""
        if len(self.target_pos) == 0:
            return
        has = self.target_index >= 0
        k = np.maximum(self.target_index, 0)          # no boolean-mask gathers: this runs every step
        d = self.target_pos.take(k, axis=0) - self.pos
        d2 = d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]
        within = has & (d2 <= self.target_radius.take(k) ** 2)
        new = ~self.arrived & ~self.manual & within & ~self._settling(k, d2, within)
        if new.any():
            allowed = self.technique.may_arrive(self._surroundings())     # asked only when a robot is in reach
            if allowed is not None:
                new &= allowed
        if new.any():
            self.arrived |= new
            self.arrival_step[new] = self.step_count
            self.speed[new] = 0.0
            self.vel[new] = 0.0
            for i in np.flatnonzero(new):
                events.append(Event(self.step_count, "arrived", int(i), self.target_ids[self.target_index[i]]))

    def _settling(self, k: np.ndarray, d2: np.ndarray, within: np.ndarray) -> np.ndarray:
        """(N,) bool: robots inside a target that several robots share (``k`` (N,) their target indices, ``d2``
        (N,) their squared distances to its centre [m²], ``within`` (N,) bool whether they are inside it) that are
        still coming nearer its centre, and do not park yet. Called once a step, from ``_arrive``: it keeps each
        robot's nearest distance and the steps since it last gained.

        A robot parks once it has come no SETTLE_GAIN nearer the centre for SETTLE_WINDOW steps (robots parked
        deeper, or an obstacle, hold it), or lies within its own radius of the centre. A robot that parked where it
        entered walled the rim off for those still coming: twenty robots sent to one target on a map got eight
        home (``docs/model.md`` §3.3). A target of one robot is reached on entering it, as in the paper, and so is
        every target with ``sim.settle: false``."""
        kinds = self._target_kinds()
        inside = within & ~self.arrived & ~kinds.single.take(k) & self.scenario.sim.settle
        if not inside.any():
            self._settle_best.fill(np.inf)
            self._settle_since.fill(0)
            return inside
        d = np.sqrt(d2)
        gained = d < self._settle_best - SETTLE_GAIN
        self._settle_best = np.where(inside, np.where(gained, d, self._settle_best), np.inf)
        self._settle_since = np.where(inside & ~gained, self._settle_since + 1, 0)
        centre = d <= np.minimum(self.radius, self.target_radius.take(k))
        return inside & ~centre & (self._settle_since < SETTLE_WINDOW)

    @property
    def robot_tree(self) -> cKDTree:
        """A KD-tree of the robots' current positions, built at most once per step (techniques query it)."""
        if self._tree_step != (self.step_count, id(self.pos)):
            # unbalanced, uncompacted: about twice as fast to build, and queries on spread robots cost the same
            self._tree = cKDTree(self.pos, balanced_tree=False, compact_nodes=False)
            self._tree_step = (self.step_count, id(self.pos))
        return self._tree

    def robot_pair_reach(self) -> float:
        """The reach [m] of the robot pairs a step needs: that of the field, the conflict predicate or one step."""
        r_max = float(self.radius.max(initial=0.0))
        step_reach = 2 * float(self.max_speed.max(initial=0.0)) * self.dt
        return 2 * r_max + max(self.scenario.field.robot_rho0, step_reach) + 1e-9

    def _pair_list_reach(self, reach: float) -> float:
        """[m] the reach of the robot-pair list: one list serves the step's pairs (``robot_pair_reach``) and the
        reciprocal avoidance's, so it reaches as far as the farther of the two."""
        return max(reach, self._avoidance_reach())

    def _robot_pairs(self, reach: float):
        """Robot pairs i < j with centres within ``reach`` [m]: (i, j, p_i − p_j (P, 2), distance (P,)).

        A Verlet list: candidates within the list's reach (``_pair_list_reach``) + NEIGHBOUR_SKIN are found with
        a KD-tree, then reused while no robot has moved more than half the skin since, which keeps every pair
        within reach in the list.
        """
        n = self.n_robots
        if n < 2:
            empty = np.empty(0, np.intp)
            return empty, empty, np.empty((0, 2)), np.empty(0)
        listed = self._pair_list_reach(reach)
        moved = max_moved(self.pos, self._pairs_at) if self._pairs_at is not None else np.inf
        if moved > NEIGHBOUR_SKIN / 2 or listed != self._pairs_reach:
            self._pairs_tree = self.robot_tree
            self._pairs = self._pairs_tree.query_pairs(listed + NEIGHBOUR_SKIN, output_type="ndarray").T
            self._pairs_at = self.pos.copy()
            self._pairs_reach = listed
        i, j = self._pairs
        d_ij = self.pos.take(i, axis=0) - self.pos.take(j, axis=0)
        dist_ij = length(d_ij[:, 0], d_ij[:, 1])
        near = dist_ij <= reach
        return i.compress(near), j.compress(near), d_ij.compress(near, axis=0), dist_ij.compress(near)

    def robots_within(self, rows: np.ndarray, reach: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every pair (a, b) of robot a ∈ rows and robot b ≠ a with centres within ``reach`` [m]: (a, b, distance).

        Asks the KD-tree of the robot-pair list (built at most NEIGHBOUR_SKIN / 2 of motion ago) with that much
        more reach, then measures at the current positions: no tree is built for the question.
        """
        if self.n_robots < 2 or len(rows) == 0:
            empty = np.empty(0, np.intp)
            return empty, empty, np.empty(0)
        if self._pairs_at is None:
            self._robot_pairs(self._pairs_reach if self._pairs_reach >= 0 else reach)
        slack = max_moved(self.pos, self._pairs_at)
        found = cKDTree(self.pos.take(rows, axis=0)).sparse_distance_matrix(
            self._pairs_tree, reach + slack, output_type="ndarray")
        a, b = rows.take(found["i"]), found["j"].astype(np.intp)
        d = self.pos.take(a, axis=0) - self.pos.take(b, axis=0)
        dist = length(d[:, 0], d[:, 1])
        keep = (dist <= reach) & (a != b)
        return a.compress(keep), b.compress(keep), dist.compress(keep)

    def _goal_frame(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(to_goal (N, 2) [m], ρ_g (N,) [m], n_RG (N, 2)) toward each robot's target, zero for a robot without
        one, as the technique frames it (``Technique.goal_frame``)."""
        if len(self.target_pos):
            to_goal = self.target_pos.take(np.maximum(self.target_index, 0), axis=0) - self.pos
            to_goal[np.flatnonzero(self.target_index < 0)] = 0.0
        else:
            to_goal = np.zeros((self.n_robots, 2), DTYPE)
        rho_g = length(to_goal[:, 0], to_goal[:, 1])
        goal_unit = unit_rows(to_goal, rho_g)
        return self.technique.goal_frame(self._surroundings(), to_goal, rho_g, goal_unit)

    def _sense(self) -> "_Sensed":
        """The obstacles within each robot's reach (its sensor range or one step, whichever is larger) and the
        robot pairs within the robot reach, with their clearances, at the current poses."""
        obs = self.index.pairs(self.pos, self.radius + self.safety_range)
        obs_clear = obs.distance - self.radius.take(obs.robot)
        reach = self.robot_pair_reach()
        listed = self._robot_pairs(self._pair_list_reach(reach))
        near = listed[3] <= reach
        i, j, d_ij, dist_ij = (a.compress(near, axis=0) for a in listed)
        rr_clear = dist_ij - self.radius.take(i) - self.radius.take(j)
        clearance = self._smallest_clearance(obs.robot, obs_clear, i, j, rr_clear)
        return _Sensed(obs, obs_clear, clearance, np.array((i, j)), rr_clear, unit_rows(d_ij, dist_ij), listed)

    def _smallest_clearance(self, o_robot: np.ndarray, o_clear: np.ndarray, i: np.ndarray, j: np.ndarray,
                            rr_clear: np.ndarray) -> np.ndarray:
        """(N,) [m] each robot's smallest clearance to the obstacles within its safety range and to the robots
        of its pairs (inf: none)."""
        clearance = np.full(self.n_robots, np.inf)
        sensed_obs = o_clear <= self.safety_range.take(o_robot)
        np.minimum.at(clearance, o_robot.compress(sensed_obs), o_clear.compress(sensed_obs))
        np.minimum.at(clearance, i, rr_clear)
        np.minimum.at(clearance, j, rr_clear)
        return clearance

    def _record_contacts(self, sensed: "_Sensed", events: list[Event]) -> None:
        """Contacts and clearances into the metrics; a "collided" event joins ``events`` for every robot that
        starts a new contact episode (with an obstacle, a robot, or the world's border walls)."""
        world = self.scenario.world
        x, y = self.pos[:, 0], self.pos[:, 1]
        outside = ((x < 0) | (y < 0) | (x > world.width) | (y > world.height)) if world.walls \
            else np.zeros(self.n_robots, bool)
        obs = sensed.obstacles
        i, j = sensed.pairs
        new_obs, new_rr = self.metrics.record_contacts(obs.robot, obs.obstacle, sensed.obstacle_clearance,
                                                       self.geometry.n_obstacles, i, j, sensed.robot_clearance,
                                                       outside)
        if len(new_obs) or len(new_rr):
            for r in np.unique(np.concatenate([new_obs, new_rr])):
                events.append(Event(self.step_count, "collided", int(r)))

    def _forces(self, sensed: "_Sensed", to_goal: np.ndarray, rho_g: np.ndarray,
                goal_unit: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(force, attractive), each (N, 2): the total potential-field force and its attractive part. Each robot
        sees the obstacles and robots within its sensor range only; a robot without a target feels no force."""
        n = self.n_robots
        f = self.scenario.field
        n_exp = f.n if self.technique.repulsion == "modified" else None
        attractive = fields.attractive_force(to_goal, f.delta, f.m)
        force = attractive.copy()
        obs = sensed.obstacles
        obs_clear = sensed.obstacle_clearance
        use = np.flatnonzero(obs_clear <= np.minimum(f.rho0, self.sensor_range.take(obs.robot)))
        r_idx = obs.robot.take(use)
        force += fields.repulsion_sum(r_idx, obs_clear.take(use), obs.normal.take(use, axis=0), f.rho0,
                                      self.geometry.alpha.take(obs.obstacle.take(use)), n, rho_g=rho_g.take(r_idx),
                                      goal_unit=goal_unit.take(r_idx, axis=0), n=n_exp, length_scale=f.length_scale)
        i, j = sensed.pairs
        if len(i):
            # both ends of every pair at once: robot i is pushed along +unit_ij, robot j along −unit_ij
            a = np.concatenate([i, j])
            a_clear = np.concatenate([sensed.robot_clearance, sensed.robot_clearance])
            seen = np.flatnonzero(a_clear <= np.minimum(f.robot_rho0, self.sensor_range.take(a)))
            a_seen = a.take(seen)
            away = np.concatenate([sensed.robot_unit, -sensed.robot_unit]).take(seen, axis=0)
            other = np.concatenate([j, i]).take(seen)
            vortex = self._vortex_weight(a_seen, other)
            force += fields.repulsion_sum(a_seen, a_clear.take(seen), away, f.robot_rho0, f.robot_alpha, n,
                                          rho_g=self._goal_distance_past(a_seen, other, rho_g),
                                          goal_unit=goal_unit.take(a_seen, axis=0), n=n_exp,
                                          length_scale=f.length_scale, vortex=vortex)
        force[np.flatnonzero(self.target_index < 0)] = 0.0
        return force, attractive

    def _vortex_weight(self, robot: np.ndarray, other: np.ndarray) -> np.ndarray | None:
        """(P,) the weight of the rotational part of ``other``'s push on ``robot``, or None for none.

        Round each other, not round a robot already home: circling a parked robot only orbits it. A robot bound
        for an open target turns with AVOIDING_VORTEX_SHARE of the weight while it avoids the others
        reciprocally (``field.robot_horizon`` > 0): the avoidance picks the side to pass on, and half the weight
        only swung it wide, but with none two robots met exactly head on slow down toward each other for ever
        (``docs/crowds.md`` §11). Without the avoidance, in the modified form, whose push is bounded to the
        paper's (``field.robot_bounded_push``), it turns with SPACED_VORTEX_SHARE of the weight (§10).
        """
        f = self.scenario.field
        if not (f.robot_vortex and self.technique.robot_vortex):
            return None
        weight = np.where(self.arrived.take(other), 0.0, f.robot_vortex)
        if not len(self.target_pos):
            return weight
        bound = self._bound_for_open(self.target_index.take(robot))
        if f.robot_horizon > 0:
            return np.where(bound, AVOIDING_VORTEX_SHARE * weight, weight)
        if f.robot_bounded_push and self.technique.repulsion == "modified":
            return np.where(bound, SPACED_VORTEX_SHARE * weight, weight)
        return weight

    def _goal_distance_past(self, robot: np.ndarray, other: np.ndarray, rho_g: np.ndarray) -> np.ndarray:
        """(P,) [m] the goal distance ρ_g that scales the modified repulsion of ``other`` on ``robot``.

        A robot parked on the robot's own target is part of that target's region: a robot is home once it
        enters the region, so what matters is its distance to the region, ρ_g − R, not to the centre. Without
        this, the factor (ρ_g/L_g)^n of a 9 m target magnifies the push of the robots parked on its rim about
        eighty-fold, and the robots still coming cannot slip into the gaps between them. Safety does not rest
        on the repulsion: the directional cap keeps every gap above the contact floor.

        A robot parked on another, spaced target (``_bound_for_spaced``) is a post in a gate the robot must pass.
        Its push uses how much farther from the goal the robot is than the post, max(ρ_g − d, L_g) with d the
        post's distance from the robot's goal, so beside it the push is about the paper's, not (ρ_g/L_g)^n
        times it: that magnification made shallow minima in the gates of a parked lattice (``docs/crowds.md``
        §8). Among packed targets the parked robots form a wall with no gate to pass, and the stiff push stays.

        The push of a robot that is not parked, on a robot bound for an open target (``_bound_for_open``), uses ρ_g no larger than
        L_g or the centre distance within which robots push at all, ρ0,r + r_i + r_j, whichever is smaller: its
        factor is at most 1, the paper's push, and at most a post's, not hundreds of times the paper's far from
        the goal, where robots passing each other in a crowd bounced from side to side (``docs/crowds.md`` §9,
        §10, §12). Robots bound for the other packed targets keep the whole factor: softer traffic there changed
        which targets filled first. ``field.robot_bounded_push: false`` gives the paper's factor.
        """
        rho = rho_g.take(robot)
        k = self.target_index.take(robot)
        if len(self.target_radius) == 0:
            return rho
        parked = self.arrived.take(other) & (k >= 0)
        f = self.scenario.field
        bound = self._bound_for_open(k) & ~self.arrived.take(other)
        if f.robot_bounded_push and bound.any():
            reach = f.robot_rho0 + self.radius.take(robot) + self.radius.take(other)
            rho = np.where(bound, np.minimum(rho, np.minimum(reach, f.length_scale)), rho)
        if not parked.any():
            return rho
        k_other = self.target_index.take(other)
        own = parked & (k_other == k)
        past = np.maximum(rho - self.target_radius.take(np.maximum(k, 0)), 0.0)
        post = parked & (k_other != k) & self._bound_for_spaced(k_other)
        d = self.pos.take(other, axis=0) - self.target_pos.take(np.maximum(k, 0), axis=0)
        beyond = np.maximum(rho - length(d[:, 0], d[:, 1]), f.length_scale)
        return np.where(own, past, np.where(post, np.minimum(rho, beyond), rho))

    def _target_kinds(self) -> TargetKinds:
        """``target_kinds`` of this run's targets, found once and again when they change."""
        if self._kinds is None:
            self._kinds = target_kinds(self.target_pos, self.target_radius, self.target_index,
                                       float(self.radius.max(initial=0.0)))
        return self._kinds

    def _bound_for_spaced(self, target_index: np.ndarray) -> np.ndarray:
        """(len(target_index),) bool: the entries that name a spaced target (−1, no target, is not spaced)."""
        return (target_index >= 0) & self._target_kinds().spaced.take(np.maximum(target_index, 0))

    def _bound_for_open(self, target_index: np.ndarray) -> np.ndarray:
        """(len(target_index),) bool: the entries that name an open target, one that every order of parking
        leaves open: a spaced target, or a packed one in a row or a ring (``parking.open_targets``); with a
        technique whose parked robots step aside (``Technique.parked_make_way``), any target of one robot."""
        kinds = self._target_kinds()
        open_ = kinds.single if self.technique.parked_make_way else kinds.open
        return (target_index >= 0) & open_.take(np.maximum(target_index, 0))

    def _surroundings(self) -> Surroundings:
        """What a technique may read of the run at any moment (``Surroundings``)."""
        return Surroundings(**self._surroundings_fields())

    def _surroundings_fields(self) -> dict:
        return dict(n_robots=self.n_robots, pos=self.pos, radius=self.radius, max_speed=self.max_speed,
                    sensor_range=self.sensor_range, dt=self.dt, step_count=self.step_count, arrived=self.arrived,
                    target_index=self.target_index, target_pos=self.target_pos, enabled=self.enabled,
                    manual=self.manual, field=self.scenario.field,
                    world=self.scenario.world, obstacle_shapes=self.obstacles, geometry=self.geometry,
                    obstacles_near=self.index.pairs)

    def _context(self, sensed: "_Sensed", force: np.ndarray, attractive: np.ndarray, to_goal: np.ndarray,
                 rho_g: np.ndarray, active: np.ndarray, held: np.ndarray) -> StepContext:
        """What the technique reads in this step (``StepContext``)."""
        n = self.n_robots
        obs = sensed.obstacles
        nearest = np.full(n, -1, np.intp)
        near_clear = np.full(n, np.inf)
        near_normal = np.zeros((n, 2))
        near_point = np.zeros((n, 2))
        seen = sensed.obstacle_clearance <= self.sensor_range[obs.robot]
        if seen.any():
            rows = np.flatnonzero(seen)
            pick = rows[first_of_each(obs.robot[rows], sensed.obstacle_clearance[rows])]
            r = obs.robot[pick]
            nearest[r] = obs.obstacle[pick]
            near_clear[r] = sensed.obstacle_clearance[pick]
            near_normal[r] = obs.normal[pick]
            near_point[r] = obs.nearest[pick]
        return StepContext(**self._surroundings_fields(),
                           heading_unit=self.heading_unit, speed=self.speed,
                           force=force, attractive=attractive, to_goal=to_goal,
                           rho_g=rho_g, obstacles=obs, nearest_obstacle=nearest, nearest_clearance=near_clear,
                           nearest_normal=near_normal, nearest_point=near_point, clearance=sensed.clearance,
                           stuck_steps=self.stuck_steps(), active=active, held=held,
                           robot_pairs=sensed.pairs, robot_clearance=sensed.robot_clearance,
                           robot_unit=sensed.robot_unit, rng_for=self.rng_for, robots_within=self.robots_within,
                           unpark=self.unpark)

    def with_targets(self, targets, robot_targets: list[str | None] | None = None) -> None:
        """Replace the targets live as ``set_targets`` does, and in ``scenario`` too (as ``with_field`` does for
        the field), so that what reads the scenario sees the targets the robots steer to."""
        self.set_targets(targets, robot_targets)
        self.scenario = self.scenario.with_(targets=tuple(targets))


@dataclass(frozen=True)
class _Sensed:
    """What the robots sense at the current poses (``Simulation._sense``)."""

    obstacles: ObstaclePairs       # (robot, obstacle) pairs within each robot's safety range
    obstacle_clearance: np.ndarray  # (P,) rim to obstacle [m]
    clearance: np.ndarray          # (N,) the smallest of them and of the robot pairs' [m] (inf: none)
    pairs: np.ndarray              # (2, Q) robot pairs i < j within reach
    robot_clearance: np.ndarray    # (Q,) rim to rim [m]
    robot_unit: np.ndarray         # (Q, 2) unit vector from j to i
    listed: tuple                  # (i, j, p_i − p_j, distance) of every pair within the pair list's reach, which
                                   # the reciprocal avoidance reaches as far as (``_pair_list_reach``)


def _planned_velocity(steer_by: np.ndarray, speed: np.ndarray) -> np.ndarray:
    """(N, 2) [m/s]: ``speed`` (N,) along ``steer_by`` (N, 2), the velocity each robot plans before the cap."""
    return unit_rows(steer_by, length(steer_by[:, 0], steer_by[:, 1])) * speed[:, None]


def _waited_for(give_way: np.ndarray | None, n: int) -> np.ndarray:
    """(n, 2) intp: the robots each robot gives way to along the edges ``give_way`` (2, E) (or None), −1 for
    none. A robot waits for at most two: a loser for its winner, a Task 6 waiter for the pair it waits on."""
    waited = np.full((n, 2), -1, np.intp)
    if give_way is None or give_way.shape[1] == 0:
        return waited
    order = np.argsort(give_way[0], kind="stable")
    src, dst = give_way[0].take(order), give_way[1].take(order)
    second = np.concatenate(([False], src[1:] == src[:-1]))
    waited[src[~second], 0] = dst[~second]
    waited[src[second], 1] = dst[second]
    return waited


def _without_sources(edges: np.ndarray | None, sources: np.ndarray) -> np.ndarray | None:
    """The edges (2, E) (or None) whose source robot is not in ``sources`` (N,) bool."""
    if edges is None or not sources.any():
        return edges
    return edges.compress(~sources.take(edges[0]), axis=1)


class TargetKinds(NamedTuple):
    """(T,) bool each: the targets that are spaced (``parking.spaced_targets``), open (``parking.open_targets``)
    and for one robot at most (single)."""

    spaced: np.ndarray
    open: np.ndarray
    single: np.ndarray


def target_kinds(target_pos: np.ndarray, target_radius: np.ndarray, target_index: np.ndarray,
                 robot_radius: float) -> TargetKinds:
    """The kinds of the targets at ``target_pos`` (T, 2) [m] with ``target_radius`` (T,) [m] for the robots bound
    for them, ``target_index`` (N,) (−1: none), the largest of radius ``robot_radius`` [m]."""
    per_target = np.bincount(target_index.compress(target_index >= 0), minlength=len(target_pos))
    return TargetKinds(spaced_targets(target_pos, target_radius, per_target, robot_radius),
                       open_targets(target_pos, target_radius, per_target, robot_radius), per_target <= 1)
