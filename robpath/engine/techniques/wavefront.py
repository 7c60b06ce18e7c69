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

The fields are built when the technique is bound and again when the obstacles change, except for moving
obstacles, which are left to the repulsion (a field rebuilt every step would cost more than the step). Close to
its target (within CLOSE_CELLS grid cells) a robot goes straight, as the grid cannot resolve less.
"""

from __future__ import annotations

import numpy as np

from robpath.engine.techniques import register
from robpath.engine.techniques.base import StepContext, Surroundings
from robpath.engine.techniques.escape import ModifiedEscape

CLOSE_CELLS = 1.5
STANDING_SPEED = 0.1   # a robot slower than this share of its top speed stands in a jam
JAM_REACH = 4.0        # [m] robots standing this near a stuck robot are the jam its field goes round
DETOUR_STEPS = 200     # steps a field round a jam lasts before it is solved again without the jam
KEEP_RIGHT = np.radians(30.0)    # the descent direction turned this far clockwise: robots meeting in a passage
                                 # keep to their right, so two streams pass instead of jamming head-on


@register
class Wavefront(ModifiedEscape):
    name = "wavefront"
    summary = ("the attractive potential replaced by the distance to the target through free space (one "
               "wavefront field per target, shapes and maps included): its only minimum is the target")
    repulsion = "modified"
    robot_vortex = False     # KEEP_RIGHT already sends robots past each other on their right

    def __init__(self) -> None:
        super().__init__()
        self.fields = None
        self._key = None

    def bind(self, around: Surroundings) -> None:
        super().bind(around)
        self._ensure(around)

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
        self._parked_for = np.zeros((len(around.target_pos), around.n_robots), bool)   # parked robots each knows
        self._detour_until = np.full(len(around.target_pos), -1, np.int64)   # step a field round a jam lasts to

    def _escape(self, ctx: StepContext, stuck: np.ndarray) -> None:
        """A stuck robot whose field does not know every parked robot gets its field solved again with them as
        obstacles (a robot parked in a one-way passage blocks it as a wall would) and descends that; the others
        escape as ``modified-escape`` robots do (a jam of moving robots)."""
        rows = np.flatnonzero(stuck & (ctx.target_index >= 0))
        if len(rows) and ctx.arrived.any():
            known = self._parked_for[ctx.target_index[rows]]
            stale = rows[(known != ctx.arrived[None, :]).any(axis=1)]
            if len(stale):
                targets = np.unique(ctx.target_index[stale])
                parked = np.flatnonzero(ctx.arrived)
                self.fields.replan(targets, ctx.pos[parked], ctx.radius[parked])
                self._parked_for[targets] = ctx.arrived
                replanned = np.zeros(ctx.n_robots, bool)
                replanned[stale] = True
                self._descend(replanned)
                stuck = stuck & ~replanned
        # a jam: the field is solved round the robots standing near it for a while, if it is not already
        rows = np.flatnonzero(stuck & (ctx.target_index >= 0))
        if len(rows):
            fresh = rows[self._detour_until[ctx.target_index[rows]] < 0]
            if len(fresh):
                standing = np.flatnonzero(ctx.arrived | (ctx.speed < STANDING_SPEED * ctx.max_speed))
                near = np.zeros(ctx.n_robots, bool)
                a, b, _ = ctx.robots_within(fresh, JAM_REACH)
                near[b] = True
                blocking = np.setdiff1d(np.intersect1d(standing, np.flatnonzero(near | ctx.arrived)), fresh)
                if len(blocking):
                    targets = np.unique(ctx.target_index[fresh])
                    self.fields.replan(targets, ctx.pos[blocking], ctx.radius[blocking])
                    self._parked_for[targets] = False           # solved again, parked robots included, when it ends
                    self._detour_until[targets] = ctx.step_count + DETOUR_STEPS
                    replanned = np.zeros(ctx.n_robots, bool)
                    replanned[fresh] = True
                    self._descend(replanned)
                    stuck = stuck & ~replanned
        ended = np.flatnonzero((self._detour_until >= 0) & (self._detour_until <= ctx.step_count))
        if len(ended):
            parked = np.flatnonzero(ctx.arrived)
            self.fields.replan(ended, ctx.pos[parked], ctx.radius[parked])
            self._parked_for[ended] = ctx.arrived
            self._detour_until[ended] = -1
        super()._escape(ctx, stuck)

    def goal_frame(self, around: Surroundings, to_goal: np.ndarray, rho_g: np.ndarray, goal_unit: np.ndarray):
        """The geodesic distance and the field's descent direction instead of the straight line."""
        self._ensure(around)          # targets edited since the last step
        fields = self.fields
        has = np.flatnonzero((around.target_index >= 0) & (rho_g > CLOSE_CELLS * fields.h))
        if len(has) == 0 or len(fields.fields) == 0:
            return to_goal, rho_g, goal_unit
        dist, direction, known = fields.sample(around.pos.take(has, axis=0), around.target_index.take(has))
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
