"""A small kinematic world for testing the conflict net on its own (it is not the engine).

Robots are discs that move toward their goals at a constant speed v. Held robots (``ConflictNet.hold``) and
arrived robots stand still. A moving robot whose straight path is blocked by a robot within a short look-ahead
steers along the tangent of a clearance circle around it (always on the same side), so that a winner can get
past a static loser. The look-ahead is shorter than the conflict radius R_c, so two free robots on a collision
course are seen by the net before they start to steer. A velocity cap stops every robot whose next position
would be closer than r_i + r_j to any other robot's current or next position, which keeps the discs apart
exactly (checking both positions makes one pass enough: a robot that stops stays where it was checked).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from robpath.engine.conflicts import ConflictNet, ConflictSettings

#: Distance to the goal [m] at which a robot counts as arrived.
ARRIVE_RADIUS = 1e-3

#: Decrease of the goal distance [m] per step below which a step makes no progress.
PROGRESS_EPS = 1e-9


def jittered_grid(rng: np.random.Generator, n: int, spacing: float, jitter: float) -> np.ndarray:
    """(n, 2) [m] points on a square grid of ``spacing`` [m], each moved by up to ``jitter`` [m] per axis.

    Any two points are at least ``spacing − 2·jitter`` apart.
    """
    side = int(np.ceil(np.sqrt(n)))
    cells = rng.permutation(side * side)[:n]
    base = np.stack((cells % side, cells // side), axis=1) * spacing
    return base + rng.uniform(-jitter, jitter, size=(n, 2))


class KinematicHarness:
    """N disc robots driven toward goals, with a :class:`ConflictNet` deciding who holds.

    start, goal : (N, 2) float [m]; radius : float or (N,) float [m]; speed : v [m/s]; dt : step [s]
    skirt : whether moving robots steer around blocking robots (off gives a pure straight-line world, in
    which a head-on pair blocks itself physically)
    """

    def __init__(self, start, goal, radius=0.25, speed: float = 1.0, dt: float = 0.05,
                 settings: ConflictSettings | None = None, skirt: bool = True):
        self.pos = np.array(start, dtype=float)
        self.goal = np.array(goal, dtype=float)
        n = len(self.pos)
        self.radius = np.broadcast_to(np.asarray(radius, dtype=float), (n,)).copy()
        self.speed = float(speed)
        self.dt = float(dt)
        self.settings = settings if settings is not None else ConflictSettings()
        self.skirt = skirt
        self.vel = np.zeros((n, 2))
        self.stuck = np.zeros(n, dtype=np.int64)
        self.step_count = 0
        self.net = ConflictNet(n, self.settings)
        self.net.start()
        r_max = float(self.radius.max()) if n else 0.0
        margin = r_max if self.settings.margin is None else self.settings.margin
        # The clearance circle the tangent rule keeps: outside d_safe + h, so clear() can hold while passing.
        self.skirt_clearance = 2 * r_max + margin + self.settings.hysteresis_factor * r_max + 0.05
        self.look_ahead = self.skirt_clearance + 0.1
        self.query_radius = max(self.settings.rho0 + 2 * r_max, self.look_ahead,
                                2 * r_max + 2 * self.speed * self.dt) + 1e-9
        self.history: list[dict] = []

    @property
    def n(self) -> int:
        return len(self.pos)

    def rho_g(self) -> np.ndarray:
        """(N,) [m] distance of each robot to its goal."""
        d = self.goal - self.pos
        return np.hypot(d[:, 0], d[:, 1])

    def candidate_pairs(self) -> np.ndarray:
        """(2, P) robot pairs i < j closer than the query radius (≥ max R_c)."""
        if self.n < 2:
            return np.empty((2, 0), dtype=np.intp)
        return cKDTree(self.pos).query_pairs(self.query_radius, output_type="ndarray").T

    def _directions(self, pairs: np.ndarray, moving: np.ndarray, rho_g: np.ndarray) -> np.ndarray:
        """(N, 2) unit headings: toward the goal, or along the tangent around the nearest blocking robot."""
        to_goal = self.goal - self.pos
        heading = to_goal / np.maximum(rho_g, 1e-12)[:, None]
        if not self.skirt or pairs.shape[1] == 0:
            return heading
        me = np.concatenate((pairs[0], pairs[1]))
        other = np.concatenate((pairs[1], pairs[0]))
        e = self.pos[other] - self.pos[me]
        dist = np.hypot(e[:, 0], e[:, 1])
        g = heading[me]
        along = np.einsum("ij,ij->i", e, g)
        cross_eg = e[:, 0] * g[:, 1] - e[:, 1] * g[:, 0]
        c = self.skirt_clearance
        blocking = moving[me] & (along > 0) & (np.abs(cross_eg) < c) & (dist < self.look_ahead)
        if not blocking.any():
            return heading
        me, e, dist, cross_eg = me[blocking], e[blocking], dist[blocking], cross_eg[blocking]
        order = np.lexsort((dist, me))
        first = np.ones(len(order), dtype=bool)
        first[1:] = me[order][1:] != me[order][:-1]
        pick = order[first]
        me, e, dist, cross_eg = me[pick], e[pick], dist[pick], cross_eg[pick]
        side = np.where(cross_eg >= 0, 1.0, -1.0)
        inside = dist <= c
        angle = np.where(inside, np.pi / 2 + np.minimum((c - dist) / c, 1.0) * np.pi / 4,
                         np.arcsin(np.minimum(c / dist, 1.0)))
        angle = side * angle
        unit = e / dist[:, None]
        cos, sin = np.cos(angle), np.sin(angle)
        heading = heading.copy()
        heading[me] = np.stack((cos * unit[:, 0] - sin * unit[:, 1], sin * unit[:, 0] + cos * unit[:, 1]), axis=1)
        return heading

    def step(self) -> None:
        """Update the net on the current state, then move every robot the net does not hold."""
        rho_g = self.rho_g()
        arrived = rho_g <= ARRIVE_RADIUS
        pairs = self.candidate_pairs()
        self.net.update(self.step_count, self.pos, self.vel, self.radius, rho_g, arrived, self.stuck, pairs)
        held = self.net.hold()
        moving = ~held & ~arrived
        heading = self._directions(pairs, moving, rho_g)
        speed = np.where(moving, np.minimum(self.speed, rho_g / self.dt), 0.0)
        nxt = self.pos + (speed * self.dt)[:, None] * heading
        # Velocity cap: compare each tentative position with every neighbour's current and next position.
        if pairs.shape[1]:
            i, j = pairs
            r_sum = self.radius[i] + self.radius[j]

            def too_close(p, q):
                d = p - q
                return np.hypot(d[:, 0], d[:, 1]) < r_sum

            both = too_close(nxt[i], nxt[j])
            stop = np.zeros(self.n, dtype=bool)
            stop[i[both | too_close(nxt[i], self.pos[j])]] = True
            stop[j[both | too_close(nxt[j], self.pos[i])]] = True
            stop &= moving
            nxt[stop] = self.pos[stop]
        self.vel = (nxt - self.pos) / self.dt
        self.pos = nxt
        new_rho = self.rho_g()
        progressed = rho_g - new_rho > PROGRESS_EPS
        self.stuck = np.where(progressed, 0, self.stuck + 1)
        self.step_count += 1

    def run(self, steps: int, check: bool = True, record: bool = False, until_arrived: bool = False) -> list[str]:
        """Run ``steps`` steps; with ``check`` return the first step's invariant violations (empty when none)."""
        for _ in range(steps):
            self.step()
            if record:
                self.history.append({
                    "step": self.step_count - 1,
                    "place": self.net.place.copy(),
                    "winner": self.net.winner.copy(),
                    "fired": self.net.fired.copy(),
                    "speed": np.hypot(self.vel[:, 0], self.vel[:, 1]),
                    "records": self.net.n_records,
                })
            if check:
                problems = self.net.check_invariants(self.pos, self.vel, self.radius)
                if problems:
                    return [f"step {self.step_count - 1}: {p}" for p in problems]
            if until_arrived and np.all(self.rho_g() <= ARRIVE_RADIUS) and np.all(self.net.place == 0):
                break
        return []
