"""``wavefront``: the attractive potential replaced by the distance to the target through free space.

A navigation field per target (``robpath.engine.wavefront_field``) over the whole world, shapes and maps
included: the robot is pulled along the field's steepest descent with the attraction of its geodesic distance
(δ·d for m = 2), and the modified repulsion and the Petri net act as before, with the geodesic distance as ρ_g
and the descent direction as n_RG. The field's only minimum is the target, so no dead end traps a robot.

The fields are built when the technique is bound and again when the obstacles change, except for moving
obstacles, which are left to the repulsion (a field rebuilt every step would cost more than the step). Close to
its target (within CLOSE_CELLS grid cells) a robot goes straight, as the grid cannot resolve less.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from robpath.engine.techniques import register
from robpath.engine.techniques.escape import ModifiedEscape

if TYPE_CHECKING:
    from robpath.engine.simulation import Simulation

CLOSE_CELLS = 1.5


@register
class Wavefront(ModifiedEscape):
    name = "wavefront"
    summary = ("the attractive potential replaced by the distance to the target through free space (one "
               "wavefront field per target, shapes and maps included): its only minimum is the target")
    repulsion = "modified"
    needs_global_map = True

    def __init__(self) -> None:
        super().__init__()
        self.fields = None
        self._key = None

    def bind(self, sim: "Simulation") -> None:
        super().bind(sim)
        self._ensure(sim)

    def obstacles_changed(self, sim: "Simulation") -> None:
        super().obstacles_changed(sim)
        self._ensure(sim)

    def _ensure(self, sim: "Simulation") -> None:
        """Build the fields unless the static obstacles, the targets and the radius are those they were built for."""
        static = tuple(o for o in getattr(sim, "obstacles", ()) if o.motion is None)
        radius = float(np.max(sim.radius, initial=0.0))
        key = (static, sim.target_pos.tobytes(), radius, sim.scenario.field.rho0, sim.scenario.world)
        if key == self._key:
            return
        from robpath.engine.wavefront_field import NavigationFields

        self._key = key
        f = sim.scenario.field
        self.fields = NavigationFields(sim.scenario.world, static, sim.target_pos, radius, f.rho0, f.alpha)

    def goal_frame(self, sim: "Simulation", to_goal: np.ndarray, rho_g: np.ndarray, goal_unit: np.ndarray):
        """The geodesic distance and the field's descent direction instead of the straight line."""
        self._ensure(sim)          # targets edited since the last step
        fields = self.fields
        has = np.flatnonzero((sim.target_index >= 0) & (rho_g > CLOSE_CELLS * fields.h))
        if len(has) == 0 or len(fields.fields) == 0:
            return to_goal, rho_g, goal_unit
        dist, direction, known = fields.sample(sim.pos.take(has, axis=0), sim.target_index.take(has))
        rows = has[known]
        rho = np.maximum(dist[known], rho_g[rows])          # never nearer than the straight line
        rho_g, goal_unit, to_goal = rho_g.copy(), goal_unit.copy(), to_goal.copy()
        rho_g[rows] = rho
        goal_unit[rows] = direction[known]
        to_goal[rows] = direction[known] * rho[:, None]
        return to_goal, rho_g, goal_unit
