"""``modified-escape``: the modified repulsion with a dead-end escape layer (``docs/model.md`` §4).

Every robot is in one of three modes, kept as arrays over robots:

* **descending** — it steers by the potential-field force, like ``modified``.
* **wall following** — entered when the robot is stuck (no net progress for W = PROGRESS_WINDOW active steps, no
  gain in target distance for a long while, a heading that stays against the force while the robot stands still,
  or, alone, held on a static obstacle by the pull of a goal behind it for PRESSED_WINDOW steps).
  It steers along the tangent of the nearest obstacle (its outward normal turned by ±90°) with a proportional
  term that holds the rim clearance at ½·ρ0, so it neither touches the wall nor loses it. The direction is the
  tangent closer to the target bearing; a seeded coin decides when both are about as close. It leaves
  (Bug2-like) once it is closer to the target than at the hit point by a margin *and* the target lies on the
  free side of the wall (to_goal · n > 0), and descends again. Found stuck again at the same hit point, it left
  too early (still in the local minimum's basin): the margin doubles. Along robots parked on its own target it
  keeps closer, is pulled toward the target, and keeps going round until a gap between them lets it in.
* **random walk** — after K failed follow cycles (a cycle fails when it lasts longer than a time proportional to
  the followed obstacle's perimeter, or comes back to its hit point), the robot drives in random headings for a
  duration that doubles on every walk, then descends again.

Everything is vectorised over robots; the escape state is reset for robots whose followed obstacle is dragged,
removed or no longer sensed (``obstacles_changed``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from robpath.engine.constants import PROGRESS_WINDOW
from robpath.engine.geometry import TINY, first_of_each, length, unit_rows
from robpath.engine.techniques import register
from robpath.engine.techniques.base import (
    MODE_DESCENDING,
    MODE_NAMES,
    MODE_RANDOM_WALK,
    MODE_WALL_FOLLOWING,
    StepContext,
    Surroundings,
    Technique,
)

if TYPE_CHECKING:
    from robpath.engine.simulation import Simulation

NO_GAIN_WINDOW = 160         # [steps] without beating the best target distance by GAIN_MARGIN: stuck, even while
                             # the robot chatters along a crease far enough to keep resetting the progress anchor
GAIN_MARGIN = 0.1            # [m]
MISALIGNED_WINDOW = 30       # [steps] heading against the force (cos e ≤ 0) while standing still: stuck
PRESSED_WINDOW = 8           # [steps] held within ρ0 of a static obstacle by the pull of a goal behind it, with
                             # neither progress nor gain: stuck. The field's minimum in front of a wall is plain
                             # to see, and the other detectors wait W or NO_GAIN_WINDOW steps for it
PRESSED_COS = -0.7           # the goal lies behind the obstacle: cos(goal direction, outward normal) below this
PRESSED_ALONE = 10.0         # [m] rim to rim: only with no other robot this near. In a crowd the robots, not the
                             # wall, hold a robot (a wall beside a door, the crowd pressing through it)
CLEARANCE_SHARE = 0.5        # hold the rim clearance at this share of ρ0 while following a wall
ROBOT_CLEARANCE = 0.3        # [m] the clearance held along standing robots: small, so a robot slips into the
                             # gaps of a crowd parked round a target instead of circling the whole crowd
HOME_CLEARANCE = 0.05        # [m] along robots parked on the robot's own target: close enough that the first
                             # gap wider than the robot lets it in
HOME_PULL = 0.5              # weight of the unit pull to the target against the unit escape direction there
CLEARANCE_GAIN = 1.5         # weight of the clearance error (relative to ρ*) against the unit tangent
LEAVE_MARGIN = 0.5           # [m] closer to the target than at the hit point before leaving the wall
LEAVE_GROWTH = 2.0           # stuck again at the same hit point: the leave margin grows by this factor ...
LEAVE_MARGIN_MAX = 8.0       # [m] ... up to this
FLIP_COS = -0.3              # the tangent turned back on itself: the nearest wall switched across a corridor
RETURN_AWAY = 3.0            # [m] a cycle counts as "back at the hit point" only after leaving it by this much
RETURN_NEAR = 1.0            # [m] ... and coming back within this distance
CYCLE_PERIMETERS = 2.5       # a follow cycle fails after this many perimeters of the hit obstacle ...
CYCLE_MIN_STEPS = 600        # ... and never before this many steps
CYCLE_MAX_STEPS = 8000       # the most a cycle grows to as it reaches further obstacles of one boundary
HOME_HELD_CYCLES = 2         # follow cycles round its own target's parked robots without getting RETURN_NEAR away: held
MAX_FAILED_CYCLES = 2        # K: failed cycles before a random walk
WALK_FIRST_STEPS = 60        # first random-walk duration [steps]; it doubles on every walk
WALK_MAX_STEPS = 1920
WALK_SEGMENT = 20            # [steps] a random walk draws a new heading this often
TIE_COS = 0.15               # |cos| gap between the two tangents' goal bearings below which the coin decides
ROBOT_GAIN = 2.0             # weight of the push away from nearby robots against the unit escape direction
STALE_MOVE = 0.05            # [m] a followed obstacle displaced by more than this is stale


@register
class ModifiedEscape(Technique):
    name = "modified-escape"
    summary = ("the paper's modified repulsion plus dead-end escape: stuck detection, wall following with a "
               "Bug2-like leave rule, random walk after repeated failures")
    repulsion = "modified"
    modes = tuple(zip(MODE_NAMES, ("#1f77b4", "#ff7f0e", "#d62728")))     # indexed by MODE_* value
    held_on_walls = True     # the goal direction is the straight line: a wall with the goal behind it is a minimum

    def __init__(self) -> None:
        super().__init__()
        self._allocate(0)
        self._ids: list[str] = []
        self._bounds = np.zeros((0, 4))
        self._perimeter = np.zeros(0)

    # ------------------------------------------------------------------ state
    def _allocate(self, n: int) -> None:
        """Per-robot escape state, robot index on axis 0."""
        self.mode = np.zeros(n, np.int8)
        self.follow_dir = np.ones(n)                  # ±1: which way round the tangent is taken
        self.hit_point = np.zeros((n, 2))             # [m] where the current follow episode started
        self.hit_distance = np.full(n, np.inf)        # [m] target distance at the hit point
        self.follow_start = np.zeros(n, np.int64)     # step of the start of the current follow cycle
        self.followed = np.full(n, -1, np.intp)       # obstacle index being followed (−1: none)
        self.followed_bounds = np.zeros((n, 4))       # [m] its bounding box when last seen
        self.cycle_limit = np.zeros(n, np.int64)      # [steps] length of a follow cycle before it fails
        self.farthest = np.zeros(n)                   # [m] farthest from the hit point in this cycle
        self.best_point = np.zeros((n, 2))            # [m] where this cycle last came GAIN_MARGIN nearer the target
        self.best_rho = np.full(n, np.inf)            # [m] the target distance there
        self.best_step = np.zeros(n, np.int64)        # the step it came there
        self.from_best = np.zeros(n)                  # [m] farthest from best_point since
        self.prev_tangent = np.zeros((n, 2))
        self.failed_cycles = np.zeros(n, np.int64)
        self.walk_left = np.zeros(n, np.int64)        # [steps] remaining in the random walk
        self.walk_length = np.full(n, WALK_FIRST_STEPS, np.int64)
        self.walk_heading = np.zeros(n)               # [rad]
        self.idle = np.zeros(n, np.int64)             # active steps since the last net progress
        self.best_distance = np.full(n, np.inf)       # [m] best target distance since descending began
        self.no_gain = np.zeros(n, np.int64)          # active steps since best_distance last improved
        self.misaligned = np.zeros(n, np.int64)
        self.pressed = np.zeros(n, np.int64)          # active steps held on a static obstacle (PRESSED_*)
        self.leave_margin = np.full(n, LEAVE_MARGIN)  # [m] closer than at the hit point before leaving the wall

    def bind(self, around: Surroundings) -> None:
        self._allocate(around.n_robots)
        self._cache_geometry(around)

    def _cache_geometry(self, around: Surroundings) -> None:
        g = around.geometry
        self._moving = np.zeros(g.n_obstacles, bool)          # the obstacles that move (the border walls do not)
        self._moving[:len(around.obstacle_shapes)] = [o.motion is not None for o in around.obstacle_shapes]
        self._ids = list(g.ids)
        self._bounds = g.bounds() if g.n_obstacles else np.zeros((0, 4))
        edge = np.hypot(*(g.b - g.a).T) + 2 * np.pi * g.cap
        self._perimeter = np.bincount(g.owner, weights=edge, minlength=g.n_obstacles)

    # ------------------------------------------------------------------ steering
    def steer_force(self, sim: "Simulation", ctx: StepContext) -> np.ndarray:
        """(N, 2) steering vector: the field force while descending, an escape vector of length v_max [m/s]
        while following a wall or walking at random."""
        act = ctx.active
        self.mode[~act & ctx.arrived] = MODE_DESCENDING
        self._sense_neighbours(ctx)
        stuck = self._stuck(ctx)
        self._standing_robots_as_walls(ctx, stuck | (act & (self.mode == MODE_WALL_FOLLOWING)))
        self._escape(ctx, stuck)
        self._update_following(ctx)
        self._update_walk(ctx)

        out = ctx.force.copy()
        follow = act & (self.mode == MODE_WALL_FOLLOWING)
        if follow.any():
            out[follow] = self._follow_vector(ctx, follow)
        walk = act & (self.mode == MODE_RANDOM_WALK)
        if walk.any():
            out[walk] = self._walk_vector(ctx, walk)
        return out

    def _stuck(self, ctx: StepContext) -> np.ndarray:
        """(N,) bool: descending robots the detector finds stuck this step (it also updates its counters)."""
        act = ctx.active
        progressed = ctx.stuck_steps == 0
        self.idle = np.where(progressed, 0, self.idle + act)
        gained = ctx.rho_g < self.best_distance - GAIN_MARGIN
        self.best_distance = np.where(gained, ctx.rho_g, self.best_distance)
        # a robot the net makes wait or give way is waiting in traffic, not stuck: its counts restart
        waiting = ctx.held
        self.no_gain = np.where(gained | waiting, 0, self.no_gain + act)
        cos_h, sin_h = ctx.heading_unit
        against = cos_h * ctx.force[:, 0] + sin_h * ctx.force[:, 1] <= 0
        self.misaligned = np.where(against & (ctx.stuck_steps > 0) & ~waiting, self.misaligned + act, 0)
        self.pressed = np.where(self._held_on_wall(ctx, act & ~gained & (ctx.stuck_steps > 0) & ~waiting),
                                self.pressed + act, 0)

        descending = act & (self.mode == MODE_DESCENDING)
        pressed = descending & (self.pressed >= PRESSED_WINDOW)
        if pressed.any():               # asked once the window is full: a robot in company is asked again a
            company = self._in_company(ctx, pressed)            # window later
            self.pressed[company] = 0
            pressed &= ~company
        return descending & ((self.idle >= PROGRESS_WINDOW) | (self.no_gain >= NO_GAIN_WINDOW)
                             | (self.misaligned >= MISALIGNED_WINDOW) | pressed)

    def _held_on_wall(self, ctx: StepContext, still: np.ndarray) -> np.ndarray:
        """(N,) bool: the robots of ``still`` (neither progress nor gain this step) within ρ0 of a static obstacle
        whose goal lies behind it: the field's pull holds them against the wall."""
        held = np.zeros(ctx.n_robots, bool)
        if not self.held_on_walls:
            return held
        k = self._wall_obstacle
        rows = np.flatnonzero(still & (k >= 0) & (self._wall_clearance < ctx.field.rho0))
        rows = rows[~self._moving[k[rows]]]                         # a moving obstacle goes away: wait for it
        to_goal = ctx.to_goal[rows]
        goal = unit_rows(to_goal, length(to_goal[:, 0], to_goal[:, 1]))
        held[rows[np.einsum("ij,ij->i", goal, self._wall_normal[rows]) < PRESSED_COS]] = True
        return held

    @staticmethod
    def _in_company(ctx: StepContext, who: np.ndarray) -> np.ndarray:
        """(N,) bool: the robots of ``who`` with another robot within PRESSED_ALONE of them, rim to rim."""
        company = np.zeros(ctx.n_robots, bool)
        a, b, dist = ctx.robots_within(np.flatnonzero(who), PRESSED_ALONE + 2 * float(np.max(ctx.radius)))
        company[a[dist - ctx.radius[a] - ctx.radius[b] < PRESSED_ALONE]] = True
        return company

    def _escape(self, ctx: StepContext, stuck: np.ndarray) -> None:
        # wall following needs a wall; a robot stuck in the open (robots around it) walks at random instead
        walled = stuck & (self._wall_clearance < np.inf)
        if walled.any():
            self._start_following(ctx, walled, new_hit=True)
        blind = stuck & ~walled
        if blind.any():
            self._start_walk(ctx, blind)

    def _start_following(self, ctx: StepContext, start: np.ndarray, new_hit: bool) -> None:
        idx = np.flatnonzero(start)
        n_out = self._wall_normal[idx]
        tangent = _rot90(n_out)
        goal = _unit(ctx.to_goal[idx])
        gap = np.einsum("ij,ij->i", tangent, goal)        # cos to the goal of +tangent; −tangent has −gap
        coin = np.where(ctx.rng_for(idx).random(len(idx)) < 0.5, 1.0, -1.0)
        choose = np.where(np.abs(gap) < TIE_COS, coin, np.sign(gap))
        if new_hit:
            self._widen_leave_margin(ctx, idx)
            self.follow_dir[idx] = choose
            self.hit_point[idx] = ctx.pos[idx]
            self.hit_distance[idx] = ctx.rho_g[idx]
            self.failed_cycles[idx] = 0
        else:                                           # the next cycle goes the other way round
            self.follow_dir[idx] = -self.follow_dir[idx]
        self.mode[idx] = MODE_WALL_FOLLOWING
        self.follow_start[idx] = ctx.step_count
        obstacle = self._wall_obstacle[idx]
        self.followed[idx] = obstacle
        on_obstacle = obstacle >= 0
        self.followed_bounds[idx[on_obstacle]] = self._bounds[obstacle[on_obstacle]]
        speed = np.maximum(ctx.max_speed[idx] * ctx.dt, TINY)
        perimeter = np.zeros(len(idx))          # a standing robot as the wall has no perimeter (and there may
        perimeter[on_obstacle] = self._perimeter[obstacle[on_obstacle]]     # be no obstacle at all)
        steps = CYCLE_PERIMETERS * perimeter / speed
        self.cycle_limit[idx] = np.maximum(CYCLE_MIN_STEPS, np.ceil(steps)).astype(np.int64)
        self.farthest[idx] = 0.0
        self.best_point[idx] = ctx.pos[idx]
        self.best_rho[idx] = ctx.rho_g[idx]
        self.best_step[idx] = ctx.step_count
        self.from_best[idx] = 0.0
        self.prev_tangent[idx] = self.follow_dir[idx, None] * tangent
        self.idle[idx] = 0
        self.misaligned[idx] = 0
        self.pressed[idx] = 0

    def _widen_leave_margin(self, ctx: StepContext, idx: np.ndarray) -> None:
        """A robot found stuck again where its last follow episode began had left the wall inside the basin of
        the same local minimum (the mouth of a gate between parked robots, where the modified repulsion is stiff,
        holds one in a basin wider than LEAVE_MARGIN), so its next leave margin doubles; stuck anywhere else, it
        starts afresh."""
        again = (self.hit_distance[idx] < np.inf) & (length(*(ctx.pos[idx] - self.hit_point[idx]).T) < RETURN_NEAR)
        self.leave_margin[idx] = np.where(again, np.minimum(LEAVE_GROWTH * self.leave_margin[idx], LEAVE_MARGIN_MAX),
                                          LEAVE_MARGIN)

    def _update_following(self, ctx: StepContext) -> None:
        follow = ctx.active & (self.mode == MODE_WALL_FOLLOWING)
        if not follow.any():
            return
        lost = follow & ~(self._wall_clearance < np.inf)
        seen = follow & ~lost
        # a boundary made of several obstacles (walls meeting at corners) is as long as all of them together:
        # each newly reached obstacle extends the cycle by its own share
        switched = seen & (self._wall_obstacle >= 0) & (self._wall_obstacle != self.followed)
        if switched.any():
            speed = np.maximum(ctx.max_speed[switched] * ctx.dt, TINY)
            extra = np.ceil(CYCLE_PERIMETERS * self._perimeter[self._wall_obstacle[switched]] / speed)
            self.cycle_limit[switched] = np.minimum(self.cycle_limit[switched] + extra.astype(np.int64),
                                                    CYCLE_MAX_STEPS)
        self.followed[seen] = self._wall_obstacle[seen]
        on_obstacle = seen & (self._wall_obstacle >= 0)
        self.followed_bounds[on_obstacle] = self._bounds[self._wall_obstacle[on_obstacle]]
        away = length(*(ctx.pos - self.hit_point).T)
        self.farthest = np.where(follow, np.maximum(self.farthest, away), self.farthest)
        nearer = follow & (ctx.rho_g < self.best_rho - GAIN_MARGIN)
        self.best_point[nearer] = ctx.pos[nearer]
        self.best_rho[nearer] = ctx.rho_g[nearer]
        self.best_step[nearer] = ctx.step_count
        from_best = length(*(ctx.pos - self.best_point).T)
        self.from_best = np.where(nearer, 0.0, np.where(follow, np.maximum(self.from_best, from_best), self.from_best))
        closer = ctx.rho_g < self.hit_distance - self.leave_margin
        goal_free = ctx.to_goal[:, 0] * self._wall_normal[:, 0] + ctx.to_goal[:, 1] * self._wall_normal[:, 1] > 0
        leave = seen & closer & goal_free
        self._descend(leave | lost)

        follow &= ~(leave | lost)
        too_long = ctx.step_count - self.follow_start > self.cycle_limit
        # back where it began, or back where it last came nearer the target CYCLE_MIN_STEPS ago: round a block of
        # a map (one obstacle, with the whole map's perimeter for a cycle limit) a robot circled for thousands of
        # steps; sooner, it may be coming back out of a dead-end corridor, as wall following does in a maze
        looped = (self.from_best > RETURN_AWAY) & (from_best < RETURN_NEAR) \
            & (ctx.step_count - self.best_step > CYCLE_MIN_STEPS)
        back = ((self.farthest > RETURN_AWAY) & (away < RETURN_NEAR)) | looped
        # blocked on the wall (by robots, mostly): going round the other way is the cheaper bet
        blocked = self.idle >= PROGRESS_WINDOW
        # round the robots parked on its own target, a robot keeps going: every lap passes every gap among them;
        # but one that never got a metre from where it began in HOME_HELD_CYCLES cycles is held in place
        held_home = (self.farthest <= RETURN_NEAR) & (ctx.step_count - self.follow_start
                                                      > HOME_HELD_CYCLES * self.cycle_limit)
        failed = follow & (((too_long | back) & ~self._wall_home) | (self._wall_home & held_home) | blocked)
        if failed.any():
            self.failed_cycles[failed] += 1
            give_up = failed & (self.failed_cycles >= MAX_FAILED_CYCLES)
            if give_up.any():
                self._start_walk(ctx, give_up)
            retry = failed & ~give_up
            if retry.any():
                self._start_following(ctx, retry, new_hit=False)

    def _follow_vector(self, ctx: StepContext, follow: np.ndarray) -> np.ndarray:
        """(F, 2) [m/s]: along the wall's tangent, corrected toward the clearance ρ* = CLEARANCE_SHARE·ρ0."""
        idx = np.flatnonzero(follow)
        n_out = self._wall_normal[idx]
        tangent = self.follow_dir[idx, None] * _rot90(n_out)
        # the nearest wall jumped to the opposite side of a passage: keep going the same way along the new one
        flipped = np.einsum("ij,ij->i", tangent, self.prev_tangent[idx]) < FLIP_COS
        self.follow_dir[idx[flipped]] *= -1
        tangent[flipped] *= -1
        self.prev_tangent[idx] = tangent
        target_clearance = np.where(self._wall_obstacle[idx] >= 0, CLEARANCE_SHARE * ctx.field.rho0,
                                    np.where(self._wall_home[idx], HOME_CLEARANCE, ROBOT_CLEARANCE))
        error = np.clip((self._wall_clearance[idx] - target_clearance) / target_clearance, -1.0, 1.0)
        direction = _unit(tangent - CLEARANCE_GAIN * error[:, None] * n_out)
        direction = _unit(direction + ROBOT_GAIN * self._robot_push[idx])
        # along the robots parked on its own target, the pull of the target takes it into the first gap that
        # is wide enough (the directional cap keeps it off the parked robots)
        home = self._wall_home[idx]
        if home.any():
            direction[home] = _unit(direction[home] + HOME_PULL * _unit(ctx.to_goal[idx[home]]))
        return ctx.max_speed[idx, None] * direction

    # ------------------------------------------------------------------ random walk
    def _start_walk(self, ctx: StepContext, start: np.ndarray) -> None:
        idx = np.flatnonzero(start)
        self.mode[idx] = MODE_RANDOM_WALK
        self.walk_left[idx] = self.walk_length[idx]
        self.walk_length[idx] = np.minimum(2 * self.walk_length[idx], WALK_MAX_STEPS)
        self.walk_heading[idx] = ctx.rng_for(idx).uniform(-np.pi, np.pi, len(idx))
        self.failed_cycles[idx] = 0
        self.followed[idx] = -1

    def _update_walk(self, ctx: StepContext) -> None:
        walk = ctx.active & (self.mode == MODE_RANDOM_WALK)
        if not walk.any():
            return
        self.walk_left[walk] -= 1
        done = walk & (self.walk_left <= 0)
        self._descend(done)
        redraw = walk & ~done & (self.walk_left % WALK_SEGMENT == 0)
        if redraw.any():
            rows = np.flatnonzero(redraw)
            self.walk_heading[rows] = ctx.rng_for(rows).uniform(-np.pi, np.pi, len(rows))

    def _walk_vector(self, ctx: StepContext, walk: np.ndarray) -> np.ndarray:
        """(R, 2) [m/s]: the random heading, pushed off a wall closer than ρ*."""
        idx = np.flatnonzero(walk)
        heading = np.column_stack([np.cos(self.walk_heading[idx]), np.sin(self.walk_heading[idx])])
        target_clearance = CLEARANCE_SHARE * ctx.field.rho0
        push = np.clip(1.0 - ctx.nearest_clearance[idx] / target_clearance, 0.0, 1.0)
        away = heading + 2.0 * push[:, None] * ctx.nearest_normal[idx] + ROBOT_GAIN * self._robot_push[idx]
        return ctx.max_speed[idx, None] * _unit(away)

    def _sense_neighbours(self, ctx: StepContext) -> None:
        """The boundary to follow and the push away from robots, for this step.

        ``_wall_normal`` (N, 2), ``_wall_clearance`` (N,) [m] (inf: nothing sensed), ``_wall_obstacle`` (N,)
        (−1 when the boundary is a robot or nothing): the nearest sensed obstacle, or the nearest robot that
        stands still (parked, waiting, or a negotiation's loser) when that is nearer; a standing robot is a
        static disc, so a crowd of them is a boundary to go round like any other.
        ``_robot_push`` (N, 2): Σ (1 − c/ρ0,r)² · unit vector away from every robot within ρ0,r (rim clearance
        c), 1 at contact and fading out at the influence distance. The escape vectors replace the field force,
        which carried the robot–robot repulsion, so it is put back with this.
        """
        n = ctx.n_robots
        self._wall_normal = ctx.nearest_normal.copy()
        self._wall_clearance = ctx.nearest_clearance.copy()
        self._wall_obstacle = ctx.nearest_obstacle.copy()
        self._wall_home = np.zeros(n, bool)
        self._robot_push = np.zeros((n, 2))
        i, j = ctx.robot_pairs
        if len(i) == 0:
            return
        f = ctx.field
        a = np.concatenate([i, j])
        unit = np.concatenate([ctx.robot_unit, -ctx.robot_unit])
        clearance = np.concatenate([ctx.robot_clearance, ctx.robot_clearance])
        weight = np.clip(1.0 - clearance / f.robot_rho0, 0.0, 1.0) ** 2
        self._robot_push[:, 0] = np.bincount(a, weights=weight * unit[:, 0], minlength=n)
        self._robot_push[:, 1] = np.bincount(a, weights=weight * unit[:, 1], minlength=n)

    def _standing_robots_as_walls(self, ctx: StepContext, who: np.ndarray) -> None:
        """For the robots in ``who`` (stuck or following), a standing robot nearer than the nearest obstacle is
        the wall. Only these few robots look that far, through the engine's neighbour tree."""
        rows_of = np.flatnonzero(who)
        if len(rows_of) == 0 or ctx.n_robots < 2:
            return
        r_max = float(np.max(ctx.radius))
        reach = 2 * r_max + 2 * CLEARANCE_SHARE * ctx.field.rho0
        a, b, dist = ctx.robots_within(rows_of, reach)
        keep = ~ctx.active[b]
        a, b, dist = a[keep], b[keep], dist[keep]
        clearance = dist - ctx.radius[a] - ctx.radius[b]
        seen = clearance <= ctx.sensor_range[a]
        a, b, clearance, dist = a[seen], b[seen], clearance[seen], dist[seen]
        if len(a) == 0:
            return
        unit = (ctx.pos[a] - ctx.pos[b]) / np.maximum(dist, TINY)[:, None]
        pick = first_of_each(a, clearance)
        nearer = clearance[pick] < self._wall_clearance[a[pick]]
        rows, pick = a[pick][nearer], pick[nearer]
        self._wall_normal[rows] = unit[pick]
        self._wall_clearance[rows] = clearance[pick]
        self._wall_obstacle[rows] = -1
        k = ctx.target_index[rows]
        self._wall_home[rows] = ctx.arrived[b[pick]] & (k >= 0) & (ctx.target_index[b[pick]] == k)

    # ------------------------------------------------------------------ transitions
    def _descend(self, mask: np.ndarray) -> None:
        """Back to the field: the progress bookkeeping starts afresh so the detector gives the field a chance."""
        if not mask.any():
            return
        self.mode[mask] = MODE_DESCENDING
        self.followed[mask] = -1
        self.idle[mask] = 0
        self.no_gain[mask] = 0
        self.misaligned[mask] = 0
        self.pressed[mask] = 0
        self.best_distance[mask] = np.inf

    def obstacles_changed(self, around: Surroundings) -> None:
        """Drop wall following whose obstacle was removed, displaced by more than STALE_MOVE or is out of sight."""
        old_ids = self._ids
        self._cache_geometry(around)
        if len(self.mode) != around.n_robots:
            return
        follow = (self.mode == MODE_WALL_FOLLOWING) & (self.followed >= 0)
        if not follow.any():
            return
        new_index = {oid: k for k, oid in enumerate(self._ids)}
        remap = np.array([new_index.get(oid, -1) for oid in old_ids], np.intp)
        idx = np.flatnonzero(follow)
        now = remap[self.followed[idx]] if len(remap) else np.full(len(idx), -1, np.intp)
        gone = now < 0
        moved = np.zeros(len(idx), bool)
        ok = ~gone
        moved[ok] = np.abs(self._bounds[now[ok]] - self.followed_bounds[idx[ok]]).max(axis=1) > STALE_MOVE
        far = np.zeros(len(idx), bool)
        keep = ok & ~moved
        if keep.any():
            rows = idx[keep]
            pairs = around.obstacles_near(around.pos[rows], around.sensor_range[rows] + around.radius[rows])
            seen_keys = pairs.robot * max(len(self._ids), 1) + pairs.obstacle
            want = np.arange(len(rows)) * max(len(self._ids), 1) + now[keep]
            far[np.flatnonzero(keep)] = ~np.isin(want, seen_keys)
        stale = gone | moved | far
        self.followed[idx[~stale]] = now[~stale]
        drop = np.zeros(around.n_robots, bool)
        drop[idx[stale]] = True
        self._descend(drop)
        self.failed_cycles[drop] = 0


def _rot90(v: np.ndarray) -> np.ndarray:
    """(P, 2) vectors turned by +90° (counter-clockwise)."""
    return np.column_stack([-v[:, 1], v[:, 0]])


def _unit(v: np.ndarray) -> np.ndarray:
    """(P, 2) unit vectors; zero rows stay zero."""
    return unit_rows(v, length(v[:, 0], v[:, 1]))
