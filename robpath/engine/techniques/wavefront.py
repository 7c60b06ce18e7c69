"""``wavefront``: the attractive potential replaced by the distance to the target through free space.

A navigation field per target (``robpath.engine.wavefront_field``) over the whole world, shapes and maps
included: the robot is pulled along the field's steepest descent with the attraction of its distance through
free space (δ·d for m = 2), and the modified repulsion and the Petri net act as before, with that distance as ρ_g
and the descent direction as n_RG. The field's only minimum is the target, so no dead end traps a robot.

The direction is turned KEEP_RIGHT clockwise from the steepest descent: it still goes downhill (its cosine with
the descent is positive), so the distance falls wherever a robot moves freely, and robots meeting in a passage
pass on their right. What the field cannot know is other robots: a robot stuck behind robots parked on their
targets gets its target's field solved again with the parked robots as obstacles; one stuck in a jam gets it
solved round the robots standing within JAM_REACH of it for DETOUR_STEPS steps (a way round the jam, if the world
has one), and after that, stuck again, escapes like a ``modified-escape`` robot (wall following round the jam, a
random walk), then descends its field again.

Those replanned fields treat standing robots as soft obstacles: crossing one costs about the world's diagonal
more, so the field goes round where the world has another way and still leads past them where it has none. Then
the standing robots must move: a robot that is stuck, or has not come GAIN_MARGIN nearer its target for
WAIT_WINDOW steps, asks the parked robots just ahead of it (nearer its target along the static field) whether
they leave it no way past. One that does (with every standing robot as a hard disc PASS_MARGIN larger, the asking
robot reaches nothing past it within WINDOW_HALF) steps aside: to the nearest spot within SPOT_STEPS that clears
the walls and the robots and opens the way, off its target (``away``: it does not park there on its way out,
``may_arrive``), and back home once no moving robot is near its target. The robots waiting round it get fields
that no longer know it as parked. A robot that waited and for which nobody steps aside counts as stuck: its field
is replanned, then it escapes.

The fields are built when the technique is bound and again when the obstacles change, except for moving
obstacles, which are left to the repulsion (a field rebuilt every step would cost more than the step). Close to
its target (within CLOSE_CELLS grid cells) a robot goes straight, as the grid cannot resolve less.
"""

from __future__ import annotations

import numpy as np

from robpath.engine.geometry import length, unit_rows
from robpath.engine.techniques import register
from robpath.engine.techniques.base import MODE_DESCENDING, StepContext, Surroundings
from robpath.engine.techniques.escape import GAIN_MARGIN, ModifiedEscape

CLOSE_CELLS = 1.5
STANDING_SPEED = 0.1   # a robot slower than this share of its top speed stands in a jam
JAM_REACH = 4.0        # [m] robots standing this near a stuck robot are the jam its field goes round
DETOUR_STEPS = 200     # steps a field round a jam lasts before it is solved again without the jam
KEEP_RIGHT = np.radians(30.0)    # the descent direction turned this far clockwise: robots meeting in a passage
                                 # keep to their right, so two streams pass instead of jamming head-on
# making way
MAKE_WAY_REACH = 1.0   # [m] rim to rim: a parked robot this near a robot asking, and ahead of it, may stand in its way
PASS_MARGIN = 0.25     # [m] standing robots are this much larger when asking whether a robot gets past them: a gap
                       # that leaves 0.18 m on either side is too narrow, their repulsion holds a robot still in it
WINDOW_HALF = 2.5      # [m] half-width of the square round a parked robot in which the way past it is looked for
SPOT_STEPS = (0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0)  # [m] how far a parked robot may step aside, the shortest tried first
SPOT_DIRECTIONS = 12   # directions tried for each step
SPOT_CLEARANCE = 0.05  # [m] the least rim clearance to walls and robots at the spot a parked robot steps to
SPOT_AHEAD = 0.0       # [m] a spot may be at most this much nearer the asking robot's target (static field) than
                       # the parked robot stands
STEP_SAMPLES = (0.25, 0.5, 0.75)  # shares of the straight step to a spot that must lie in free space
HOLD_REACH = 1.0       # [m] rim to rim: a robot stays aside while a moving robot is this near its target ...
AWAY_MIN_STEPS = 40    # ... and for at least this many steps (the robot it made way for gets going) ...
AWAY_MAX_STEPS = 1200  # ... and at most this many, then goes home whatever the traffic
WAIT_WINDOW = 100      # [steps] without coming GAIN_MARGIN nearer its target, waiting in the net or not: a robot
                       # asks the parked robots ahead of it whether they stand in its way
MAX_REQUESTS = 8       # (asking robot, parked robot) pairs weighed in one step, the nearest first


@register
class Wavefront(ModifiedEscape):
    name = "wavefront"
    summary = ("the attractive potential replaced by the distance to the target through free space (one "
               "wavefront field per target, shapes and maps included): its only minimum is the target")
    repulsion = "modified"
    robot_vortex = False     # KEEP_RIGHT already sends robots past each other on their right
    parked_make_way = True   # _make_way: a parked robot that blocks a robot's way steps aside
    held_on_walls = False    # the goal direction goes round the walls, so none holds a robot with its goal behind it

    def __init__(self) -> None:
        super().__init__()
        self.fields = None
        self._key = None
        self._clear_away(0)

    def bind(self, around: Surroundings) -> None:
        super().bind(around)
        self._ensure(around)
        self._clear_away(around.n_robots)

    def obstacles_changed(self, around: Surroundings) -> None:
        super().obstacles_changed(around)
        self._ensure(around)

    def _ensure(self, around: Surroundings) -> None:
        """Build the fields unless the static obstacles, the targets and the radius are those they were built for."""
        static = tuple(o for o in around.obstacle_shapes if o.motion is None)
        radius = float(np.max(around.radius, initial=0.0))
        key = (static, around.target_pos.tobytes(), radius, around.field.rho0, around.world)
        if key == self._key:
            return
        from robpath.engine.wavefront_field import NavigationFields

        self._key = key
        f = around.field
        self.fields = NavigationFields(around.world, static, around.target_pos, radius, f.rho0, f.alpha)
        # [m] what crossing a standing robot costs in a replanned field: more than any way round it
        self._detour = float(np.hypot(around.world.width, around.world.height))
        self._parked_for = np.zeros((len(around.target_pos), around.n_robots), bool)   # parked robots each knows
        self._detour_until = np.full(len(around.target_pos), -1, np.int64)   # step a field round a jam lasts to
        self._clear_away(around.n_robots)

    def _clear_away(self, n: int) -> None:
        """Per-robot state of making way: no robot stands aside."""
        self.away = np.zeros(n, bool)                 # off its target, making way
        self.away_spot = np.zeros((n, 2))             # [m] where it stands aside
        self.away_from = np.zeros((n, 2))             # [m] where it was parked (the place it keeps clear)
        self.away_since = np.zeros(n, np.int64)       # step it left its target
        self._best_rho = np.full(n, np.inf)           # [m] the nearest to its target a robot has come ...
        self._since_gain = np.zeros(n, np.int64)      # ... and the steps since, waiting in the net included

    def may_arrive(self, around: Surroundings) -> np.ndarray | None:
        """A robot making way does not park on its way to the spot it steps to, only once it turns back."""
        return ~self.away if len(self.away) == around.n_robots else None

    # ------------------------------------------------------------------ stuck robots
    def _escape(self, ctx: StepContext, stuck: np.ndarray) -> None:
        """Robots standing aside are not stuck; a stuck robot for which a parked robot steps aside descends
        again. A stuck robot whose field does not know every parked robot gets its field solved again with them
        (a robot parked in a one-way passage blocks it) and descends that; one stuck in a jam gets a field round
        the jam for a while; the others escape as ``modified-escape`` robots do."""
        stuck = self._ask_for_way(ctx, stuck)
        stuck = self._replan_round_parked(ctx, stuck)
        stuck = self._detour_round_jam(ctx, stuck)
        self._end_detours(ctx)
        super()._escape(ctx, stuck)

    def _ask_for_way(self, ctx: StepContext, stuck: np.ndarray) -> np.ndarray:
        """(N,) bool: the stuck robots left once robots standing aside are taken out and the robots helped by a
        parked robot that steps aside for them descend again, with the robots that waited WAIT_WINDOW steps and
        were helped by nobody: the net's waits restart the stuck detector, so they would wait for ever."""
        self._release(ctx)
        self._descend(self.away)                 # stepping aside or holding there is not being stuck
        stuck = stuck & ~self.away
        waited = self._waited(ctx)
        helped = self._make_way(ctx, stuck | waited)
        self._descend(helped)
        return (stuck | waited) & ~helped

    def _waited(self, ctx: StepContext) -> np.ndarray:
        """(N,) bool: navigating robots that have not come GAIN_MARGIN nearer their targets for WAIT_WINDOW steps,
        waiting in the net or not (the net's waits restart the stuck detector, so a robot queued behind a parked
        one would never be found stuck); each asks again after another window."""
        navigating = ~ctx.arrived & ~self.away & (ctx.target_index >= 0) & ctx.enabled & ~ctx.manual
        gained = ctx.rho_g < self._best_rho - GAIN_MARGIN
        fresh = gained | ~navigating
        self._best_rho = np.where(fresh, np.where(navigating, ctx.rho_g, np.inf), self._best_rho)
        self._since_gain = np.where(fresh, 0, self._since_gain + 1)
        waited = navigating & (self._since_gain >= WAIT_WINDOW)
        self._since_gain[waited] = 0
        # a robot escaping (following a wall, walking at random) is on its way round: asking would stop that
        return waited & (self.mode == MODE_DESCENDING)

    def _replan_parked(self, ctx: StepContext, targets: np.ndarray) -> None:
        """The fields of ``targets`` solved again with the robots parked now as soft obstacles."""
        parked = np.flatnonzero(ctx.arrived)
        self.fields.replan(targets, ctx.pos[parked], ctx.radius[parked], self._detour)
        self._parked_for[targets] = ctx.arrived

    def _replan_round_parked(self, ctx: StepContext, stuck: np.ndarray) -> np.ndarray:
        """Stuck robots whose fields do not know every parked robot get them solved again and descend: (N,) bool
        the stuck robots left."""
        rows = np.flatnonzero(stuck & (ctx.target_index >= 0))
        if len(rows) == 0 or not ctx.arrived.any():
            return stuck
        known = self._parked_for[ctx.target_index[rows]]
        stale = rows[(known != ctx.arrived[None, :]).any(axis=1)]
        if len(stale) == 0:
            return stuck
        self._replan_parked(ctx, np.unique(ctx.target_index[stale]))
        replanned = np.zeros(ctx.n_robots, bool)
        replanned[stale] = True
        self._descend(replanned)
        return stuck & ~replanned

    def _detour_round_jam(self, ctx: StepContext, stuck: np.ndarray) -> np.ndarray:
        """A jam: the field is solved round the robots standing near it for DETOUR_STEPS, if it is not already;
        (N,) bool the stuck robots left."""
        rows = np.flatnonzero(stuck & (ctx.target_index >= 0))
        if len(rows) == 0:
            return stuck
        fresh = rows[self._detour_until[ctx.target_index[rows]] < 0]
        if len(fresh) == 0:
            return stuck
        standing = np.flatnonzero(ctx.arrived | (ctx.speed < STANDING_SPEED * ctx.max_speed))
        near = np.zeros(ctx.n_robots, bool)
        _, b, _ = ctx.robots_within(fresh, JAM_REACH)
        near[b] = True
        blocking = np.setdiff1d(np.intersect1d(standing, np.flatnonzero(near | ctx.arrived)), fresh)
        if len(blocking) == 0:
            return stuck
        targets = np.unique(ctx.target_index[fresh])
        self.fields.replan(targets, ctx.pos[blocking], ctx.radius[blocking], self._detour)
        self._parked_for[targets] = False           # solved again, parked robots included, when it ends
        self._detour_until[targets] = ctx.step_count + DETOUR_STEPS
        replanned = np.zeros(ctx.n_robots, bool)
        replanned[fresh] = True
        self._descend(replanned)
        return stuck & ~replanned

    def _end_detours(self, ctx: StepContext) -> None:
        """Fields round a jam whose time is up are solved again with the parked robots alone."""
        ended = np.flatnonzero((self._detour_until >= 0) & (self._detour_until <= ctx.step_count))
        if len(ended):
            self._replan_parked(ctx, ended)
            self._detour_until[ended] = -1

    # ------------------------------------------------------------------ making way
    def _make_way(self, ctx: StepContext, asking: np.ndarray) -> np.ndarray:
        """(N,) bool: the robots in ``asking`` for which a parked robot now steps aside.

        A parked robot stands in an asking robot's way when it is near, ahead (nearer the asking robot's target
        along the static field) and, with every standing robot as a hard disc, the asking robot reaches no point
        past it within a window round it: robots parked side by side across a passage, or one in a passage too
        narrow to pass it. Then spots round the parked robot are tried, the shortest step first: free of walls
        and robots, reached by a straight step, and leaving a way past. The first that does sends the parked
        robot there, off its target, until the traffic near its target has gone."""
        helped = np.zeros(ctx.n_robots, bool)
        a, b, k = self._standing_ahead(ctx, asking)
        if len(a) == 0:
            return helped
        spots, free = self._spots(ctx, b)
        opens = self._opening_spots(ctx, a, b, k, spots, free)
        rank, pick = self._one_to_one(a, b, opens)
        if len(rank) == 0:
            return helped
        movers = b[rank]
        self._send_aside(ctx, movers, spots[rank, pick[rank]])
        self._forget_parked(ctx, movers, a[rank])
        helped[a[rank]] = True
        return helped

    def _standing_ahead(self, ctx: StepContext, asking: np.ndarray):
        """(a, b, k): pairs of an asking robot a and a robot b parked or standing aside within MAKE_WAY_REACH of
        it and ahead of it toward a's target k, the nearest MAX_REQUESTS pairs."""
        empty = np.empty(0, np.intp)
        rows = np.flatnonzero(asking & (ctx.target_index >= 0))
        standing = self._standing(ctx)
        if len(rows) == 0 or not standing.any():
            return empty, empty, empty
        r_max = float(np.max(ctx.radius))
        a, b, dist = ctx.robots_within(rows, 2 * r_max + MAKE_WAY_REACH)
        # a robot driven by hand or out of reach of commands cannot be sent anywhere; robots parked on the asking
        # robot's own target are its goal region, which it enters between them (the escape layer's HOME_PULL)
        keep = standing[b] & (ctx.target_index[b] >= 0) & ctx.enabled[b] & ~ctx.manual[b] \
            & (ctx.target_index[b] != ctx.target_index[a])
        a, b, dist = a[keep], b[keep], dist[keep]
        k = ctx.target_index[a]
        ahead = self.fields.static_at(ctx.pos[b], k) < self.fields.static_at(ctx.pos[a], k)
        a, b, dist, k = a[ahead], b[ahead], dist[ahead], k[ahead]
        order = np.argsort(dist, kind="stable")[:MAX_REQUESTS]
        return a[order], b[order], k[order]

    def _spots(self, ctx: StepContext, b: np.ndarray):
        """(spots (Q, C, 2) [m], free (Q, C) bool): the places round each robot b it may step to, the shortest
        steps first; free where the spot clears the walls and the other robots by SPOT_CLEARANCE and the straight
        step there stays in free space."""
        angle = np.arange(SPOT_DIRECTIONS) * (2 * np.pi / SPOT_DIRECTIONS)
        step = np.repeat(np.asarray(SPOT_STEPS), SPOT_DIRECTIONS)
        offsets = step[:, None] * np.column_stack([np.tile(np.cos(angle), len(SPOT_STEPS)),
                                                   np.tile(np.sin(angle), len(SPOT_STEPS))])
        q, c = len(b), len(offsets)
        origin = ctx.pos[b]
        spots = origin[:, None, :] + offsets[None, :, :]
        flat = spots.reshape(-1, 2)
        free = self.fields.clearance_at(flat) >= SPOT_CLEARANCE
        start = np.repeat(origin, c, axis=0)
        for share in STEP_SAMPLES:
            free &= self.fields.clearance_at(start * (1 - share) + flat * share) > 0
        return spots, free.reshape(q, c) & self._clear_of_robots(ctx, b, spots)

    def _clear_of_robots(self, ctx: StepContext, b: np.ndarray, spots: np.ndarray) -> np.ndarray:
        """(Q, C) bool: spots[q] at least 2·r_max + SPOT_CLEARANCE from every robot but b[q] (centre to centre)."""
        r_max = float(np.max(ctx.radius))
        least = 2 * r_max + SPOT_CLEARANCE
        pa, pb, _ = ctx.robots_within(np.unique(b), max(SPOT_STEPS) + least)
        if len(pa) == 0:
            return np.ones(spots.shape[:2], bool)
        mine = b[:, None] == pa[None, :]                       # (Q, P): the pairs of each spot's own robot
        other = ctx.pos[pb]
        d = length(spots[:, :, None, 0] - other[None, None, :, 0], spots[:, :, None, 1] - other[None, None, :, 1])
        return ~((d < least) & mine[:, None, :]).any(axis=2)

    def _opening_spots(self, ctx: StepContext, a, b, k, spots: np.ndarray, free: np.ndarray) -> np.ndarray:
        """(Q, C) bool: the free spots that open a way past b[q] for a[q] when b[q] is blocking it.

        One window as things stand (is a blocked?) and one for each free spot (b moved there), asked of the
        field at once. The way is open when a reaches a node of the static field lower than b's own by more than
        the two robots' radii and PASS_MARGIN (past b, not merely beside it)."""
        q, c = free.shape
        # aside or back, not ahead: a spot nearer a's target than b stands would be in a's way again further on
        ahead = self.fields.static_at(spots.reshape(-1, 2), np.repeat(k, c)).reshape(q, c) \
            < self.fields.static_at(ctx.pos[b], k)[:, None] - SPOT_AHEAD
        cand_q, cand_c = np.nonzero(free & ~ahead)
        win_q = np.concatenate([np.arange(q), cand_q])
        mover_at = np.concatenate([ctx.pos[b], spots[cand_q, cand_c]])
        disc_of, disc_xy, disc_r = self._window_discs(ctx, b, win_q, mover_at)
        # a robot close to a disc made PASS_MARGIN larger would start covered: it starts from the nodes near it
        lowest = self.fields.lowest_reachable(k[win_q], ctx.pos[a[win_q]], ctx.pos[b[win_q]], WINDOW_HALF,
                                              disc_of, disc_xy, disc_r, start_slack=PASS_MARGIN + self.fields.h)
        past = self.fields.static_at(ctx.pos[b], k) - ctx.radius[b] - ctx.radius[a] - PASS_MARGIN
        blocked = lowest[:q] >= past
        opens = np.zeros((q, c), bool)
        opens[cand_q, cand_c] = blocked[cand_q] & (lowest[q:] < past[cand_q])
        return opens

    def _window_discs(self, ctx: StepContext, b: np.ndarray, win_q: np.ndarray, mover_at: np.ndarray):
        """(disc_of, disc_xy, disc_r): each window's hard discs, PASS_MARGIN larger than the robots: the standing
        robots round its parked robot b[win_q] and that robot where the window puts it (``mover_at``)."""
        r_max = float(np.max(ctx.radius))
        pa, pb, _ = ctx.robots_within(np.unique(b), WINDOW_HALF * np.sqrt(2.0) + 2 * r_max)
        keep = self._standing(ctx)[pb]
        pa, pb = pa[keep], pb[keep]
        by = np.argsort(pa, kind="stable")
        pa, pb = pa[by], pb[by]
        owner = b[win_q]
        lo = np.searchsorted(pa, owner, "left")
        count = np.searchsorted(pa, owner, "right") - lo
        # the neighbours of each window's parked robot, window after window
        within = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
        neighbour = pb[np.repeat(lo, count) + within]
        disc_of = np.concatenate([np.repeat(np.arange(len(win_q)), count), np.arange(len(win_q))])
        disc_xy = np.concatenate([ctx.pos[neighbour], mover_at])
        disc_r = np.concatenate([ctx.radius[neighbour], ctx.radius[owner]]) + PASS_MARGIN
        return disc_of, disc_xy, disc_r

    def _standing(self, ctx: StepContext) -> np.ndarray:
        """(N,) bool: robots parked, or standing aside for another robot already."""
        return ctx.arrived | self.away

    @staticmethod
    def _one_to_one(a: np.ndarray, b: np.ndarray, opens: np.ndarray):
        """(rank, pick): the pairs that step aside (indices into a and b, at most one per asking robot and one
        per parked robot, the shortest steps first) and each pair's first opening spot."""
        pick = np.argmax(opens, axis=1)               # the first spot that opens the way: the shortest step
        rank = np.flatnonzero(opens.any(axis=1))
        rank = rank[np.argsort(pick[rank], kind="stable")]
        _, first_a = np.unique(a[rank], return_index=True)
        rank = rank[np.sort(first_a)]
        _, first_b = np.unique(b[rank], return_index=True)
        rank = rank[np.sort(first_b)]
        return rank, pick

    def _send_aside(self, ctx: StepContext, movers: np.ndarray, spots: np.ndarray) -> None:
        """Robots ``movers`` leave their targets for ``spots`` (M, 2) [m] and stand there (``away``)."""
        self.away[movers] = True
        self.away_spot[movers] = spots
        self.away_from[movers] = np.where(ctx.arrived[movers, None], ctx.pos[movers], self.away_from[movers])
        self.away_since[movers] = ctx.step_count
        ctx.unpark(movers)
        moving = np.zeros(ctx.n_robots, bool)
        moving[movers] = True
        self._descend(moving)

    def _forget_parked(self, ctx: StepContext, movers: np.ndarray, helped: np.ndarray) -> None:
        """The robots waiting round robots that step aside (and the robots they step aside for) descend fields
        that had them parked: those fields are solved again without them."""
        _, near, _ = ctx.robots_within(movers, WINDOW_HALF)
        waiting = near[~ctx.arrived[near] & ~self.away[near] & (ctx.target_index[near] >= 0)]
        targets = np.unique(ctx.target_index[np.union1d(waiting, helped)])
        targets = targets[self._parked_for[targets][:, movers].any(axis=1)]
        if len(targets):
            self._replan_parked(ctx, targets)
            self._detour_until[targets] = -1

    def _release(self, ctx: StepContext) -> None:
        """Robots standing aside go home once no moving robot is near the place they were parked at (and they
        have stood aside AWAY_MIN_STEPS), or after AWAY_MAX_STEPS whatever the traffic. The place, not the target's
        centre: a robot parked on the rim of a large target left its way clear there."""
        rows = np.flatnonzero(self.away)
        if len(rows) == 0:
            return
        traffic = self._traffic_near(ctx, rows, self.away_from[rows], 2 * float(np.max(ctx.radius)) + HOLD_REACH)
        since = ctx.step_count - self.away_since[rows]
        back = ((since >= AWAY_MIN_STEPS) & ~traffic) | (since >= AWAY_MAX_STEPS)
        self.away[rows[back]] = False

    def _traffic_near(self, ctx: StepContext, rows: np.ndarray, points: np.ndarray, reach: float) -> np.ndarray:
        """(R,) bool: a moving robot (neither parked nor standing aside) has its centre within ``reach`` [m] of
        points[r], asked through the neighbours of robot rows[r] (ascending), which stands near it."""
        off = length(ctx.pos[rows, 0] - points[:, 0], ctx.pos[rows, 1] - points[:, 1])
        a, b, _ = ctx.robots_within(rows, reach + float(off.max()))
        which = np.searchsorted(rows, a)
        d = length(ctx.pos[b, 0] - points[which, 0], ctx.pos[b, 1] - points[which, 1])
        moving = ~ctx.arrived[b] & ~self.away[b]
        traffic = np.zeros(len(rows), bool)
        traffic[which[moving & (d <= reach)]] = True
        return traffic

    # ------------------------------------------------------------------ goal frame
    def goal_frame(self, around: Surroundings, to_goal: np.ndarray, rho_g: np.ndarray, goal_unit: np.ndarray):
        """The geodesic distance and the field's descent direction instead of the straight line; a robot making
        way steers to its spot."""
        self._ensure(around)          # targets edited since the last step
        to_goal, rho_g, goal_unit = self._field_frame(around, to_goal, rho_g, goal_unit)
        return self._away_frame(around, to_goal, rho_g, goal_unit)

    def _field_frame(self, around: Surroundings, to_goal: np.ndarray, rho_g: np.ndarray, goal_unit: np.ndarray):
        fields = self.fields
        has = np.flatnonzero((around.target_index >= 0) & (rho_g > CLOSE_CELLS * fields.h))
        if len(has) == 0 or len(fields.fields) == 0:
            return to_goal, rho_g, goal_unit
        pos, target = around.pos.take(has, axis=0), around.target_index.take(has)
        dist, direction, known = fields.sample(pos, target)
        if fields.replanned:
            # ρ_g is the way round the obstacles alone: a field replanned round standing robots gives the
            # direction, but its surcharges are no distance (they would rank the robot last in the Petri net and
            # magnify the modified repulsion's (ρ_g / L_g)^n)
            static, _, static_known = fields.sample(pos, target, static=True)
            dist = np.where(static_known, static, dist)
        rows = has[known]
        rho = np.maximum(dist[known], rho_g[rows])          # never nearer than the straight line
        rho_g, goal_unit, to_goal = rho_g.copy(), goal_unit.copy(), to_goal.copy()
        direction = direction[known]
        if KEEP_RIGHT:
            c, s = np.cos(-KEEP_RIGHT), np.sin(-KEEP_RIGHT)
            direction = np.column_stack([c * direction[:, 0] - s * direction[:, 1],
                                         s * direction[:, 0] + c * direction[:, 1]])
        rho_g[rows] = rho
        goal_unit[rows] = direction
        to_goal[rows] = direction * rho[:, None]
        return to_goal, rho_g, goal_unit

    def _away_frame(self, around: Surroundings, to_goal: np.ndarray, rho_g: np.ndarray, goal_unit: np.ndarray):
        """A robot making way steers straight to its spot (a short step) and stands there: the spot is its goal."""
        rows = np.flatnonzero(self.away) if len(self.away) == around.n_robots else ()
        if len(rows) == 0:
            return to_goal, rho_g, goal_unit
        rho_g, goal_unit, to_goal = rho_g.copy(), goal_unit.copy(), to_goal.copy()
        d = self.away_spot[rows] - around.pos[rows]
        rho = length(d[:, 0], d[:, 1])
        to_goal[rows] = d
        rho_g[rows] = rho
        goal_unit[rows] = unit_rows(d, rho)
        return to_goal, rho_g, goal_unit
