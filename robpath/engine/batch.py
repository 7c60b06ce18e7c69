"""Many small worlds stepped together: one scenario under several seeds, side by side in the same arrays.

A 10-robot step costs about as much as a 600-robot one (its time is the step's few hundred NumPy calls, not the
robots), so stepping W worlds at once costs little more than stepping one. ``WorldBatch`` is a Simulation over the
robots of all W worlds in a row (world k's robots are rows ``starts[k]:starts[k + 1]``) whose every result is the
one each world gives when it runs alone, bit for bit:

* worlds never see each other: the obstacle index finds candidates on copies of the worlds laid apart on a grid
  (and drops any pair of two worlds), while every distance is computed from the true positions; the robot pairs
  come from one KD-tree per world, rebuilt when that world's robots moved half the skin, as a lone run does, so
  the pairs come in the order a lone run has them and every force sums in the same order;
* each world draws from its own random stream (``rng_for``), its own metrics and conflict counters;
* a world whose run is over (every robot arrived, or its step budget spent) is frozen: its robots take no command,
  so nothing about it changes while the others go on.

Every scalar a step takes from the scenario (Δt, the field, the largest radius and speed) is the same in every
world because the worlds are one scenario: only the seed differs, and with it random group placement and the
escape layer's coin flips. Worlds with moving obstacles are not batched (their index is rebuilt as they move).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
from scipy.spatial import cKDTree

from robpath.engine.conflicts import ConflictNet, Transition
from robpath.engine.geometry import ObstacleGeometry, ObstacleIndex, length, max_moved
from robpath.engine.metrics import Metrics
from robpath.engine.report import metrics_dict
from robpath.engine.simulation import NEIGHBOUR_SKIN, Simulation, TargetKinds, target_kinds
from robpath.model.placement import expand_robots
from robpath.model.scenario import Scenario

WORLD_GAP = 10.0          # [m] between neighbouring worlds' copies in the obstacle index (any gap is correct)

# the conflict counters a report shows, with the transition whose firings they count (T3 fires for both robots)
_COUNTED = (("detected", Transition.T2_DETECT, 1), ("negotiated", Transition.T3_NEGOTIATE, 2),
            ("waits", Transition.T7_WAIT, 1))


def batchable(scenario: Scenario) -> str | None:
    """Why the scenario cannot be stepped in a batch, or None when it can."""
    if any(o.motion is not None for o in scenario.obstacles):
        return "it has moving obstacles"
    if not scenario.robots:
        return "it has no robots"
    return None


class WorldBatch(Simulation):
    """``scenario`` under each of ``seeds`` (its ``sim.seed``), stepped together; see the module doc.

    ``world_of`` (N,) the world of every robot; ``starts`` (W + 1,) the first row of every world; ``live`` (W,)
    the worlds still running; ``world_steps`` (W,) the steps each world ran (its step count when it stopped).
    """

    def __init__(self, scenario: Scenario, seeds: Sequence[int], technique: str | None = None):
        why = batchable(scenario)
        if why is not None:
            raise ValueError(f"cannot batch {scenario.name or 'this scenario'}: {why}")
        self.seeds = [int(s) for s in seeds]
        self.n_worlds = len(self.seeds)
        self.world_scenarios = [scenario.with_(sim=replace(scenario.sim, seed=s)) for s in self.seeds]
        per_world = [expand_robots(w) for w in self.world_scenarios]
        counts = np.array([len(r) for r in per_world], np.intp)
        self.starts = np.concatenate([[0], np.cumsum(counts)]).astype(np.intp)
        self.world_of = np.repeat(np.arange(self.n_worlds), counts)
        self.world_ids = [[r.id for r in robots] for robots in per_world]
        robots, targets = [], []
        for k, world in enumerate(per_world):
            robots += [replace(r, id=f"w{k}/{r.id}", target=None if r.target is None else f"w{k}/{r.target}")
                       for r in world]
            targets += [replace(t, id=f"w{k}/{t.id}") for t in scenario.targets]
        self._world_obstacles = scenario.obstacles
        combined = scenario.with_(robots=tuple(robots), targets=tuple(targets),
                                  obstacles=tuple(replace(o, id=f"w{k}/{o.id}") for k in range(self.n_worlds)
                                                  for o in scenario.obstacles))
        self.n_targets_per_world = len(scenario.targets)
        self.live = np.ones(self.n_worlds, bool)
        self.world_steps = np.zeros(self.n_worlds, np.int64)
        super().__init__(combined, technique=technique, seed=self.seeds[0])
        if self.n_robots and (np.any(np.maximum.reduceat(self.radius, self.starts[:-1]) != self.radius.max())
                              or np.any(np.maximum.reduceat(self.max_speed, self.starts[:-1])
                                        != self.max_speed.max())):
            raise ValueError("cannot batch worlds whose largest robot radius or speed differ")

    # ------------------------------------------------------------- set-up
    def set_obstacles(self, obstacles, keep_motion: bool = True) -> None:
        """One world's obstacles (and border walls) laid W times over, with an index that never crosses worlds."""
        super().set_obstacles(self._world_obstacles, keep_motion=False)     # one world: geometry, motion, reach
        self.obstacles = tuple(obstacles)
        one = self.geometry
        self.geometry = _tiled(one, self.n_worlds)
        self.index = _world_index(self.geometry, self.index.reach, one, self.n_worlds, self.world_of,
                                  self.scenario.world)
        self.technique.obstacles_changed(self._surroundings())

    def reset(self) -> None:
        super().reset()
        self.rng = _NoSharedStream()
        self._rngs = [np.random.default_rng(s) for s in self.seeds]
        self.metrics = _WorldMetrics(self.n_robots, self.world_of, self.n_worlds)
        if self.conflicts is not None:
            net = _WorldCountedNet(self.n_robots, self.conflicts.settings)
            net.count_for(self.world_of, self.live)
            net.start()
            self.conflicts = net
        self._world_trees: list[cKDTree | None] = [None] * self.n_worlds
        self._world_pairs = [np.empty((2, 0), np.intp)] * self.n_worlds
        self.live[:] = True
        self.world_steps[:] = 0
        self.enabled[:] = True

    # ------------------------------------------------------------- worlds
    def world_all_arrived(self) -> np.ndarray:
        """(W,) bool: ``all_arrived`` of every world."""
        reachable = self.target_index >= 0
        waiting = np.bincount(self.world_of, weights=reachable & ~self.arrived, minlength=self.n_worlds)
        return (waiting == 0) & (np.bincount(self.world_of, weights=reachable, minlength=self.n_worlds) > 0)

    def stop_worlds(self, worlds: np.ndarray) -> None:
        """Freeze the given worlds (W,) bool from now on: their robots take no command."""
        worlds = worlds & self.live
        self.world_steps[worlds] = self.step_count
        self.live &= ~worlds
        self.enabled &= self.live.take(self.world_of)

    def world_view(self, k: int) -> SimpleNamespace:
        """World k as ``metrics_dict`` reads a Simulation."""
        rows = slice(int(self.starts[k]), int(self.starts[k + 1]))
        t0 = k * self.n_targets_per_world
        index = self.target_index[rows]
        counters = self.conflicts.world_counters(k) if self.conflicts is not None else None
        steps = int(self.world_steps[k]) if not self.live[k] else self.step_count
        reachable = index >= 0
        arrived = self.arrived[rows]
        return SimpleNamespace(
            metrics=self.metrics.world(k, rows), conflicts=None if counters is None else SimpleNamespace(
                counters=counters),
            ids=self.world_ids[k], target_index=np.where(reachable, index - t0, -1),
            target_ids=[t.id for t in self.world_scenarios[k].targets], arrived=arrived,
            arrival_step=self.arrival_step[rows], pos=self.pos[rows], heading=self.heading[rows],
            technique_name=self.technique_name, seed=self.seeds[k], n_robots=rows.stop - rows.start,
            obstacles=self._world_obstacles, step_count=steps, time=steps * self.dt,
            all_arrived=bool(np.all(arrived[reachable])) and bool(reachable.any()))

    # ------------------------------------------------------------- per-world overrides
    def _target_kinds(self) -> TargetKinds:
        """Each world's targets are spaced, open and for one robot as a lone run finds them. Every world holds the
        same targets at the same places, but how many robots each takes differs where the robots are placed at
        random and go to their nearest targets, so each world's are found on its own (worlds never see each
        other's targets)."""
        if self._kinds is None:
            t = self.n_targets_per_world
            radius = float(self.radius.max(initial=0.0))
            worlds = []
            for k in range(self.n_worlds):
                index = self.target_index[self.starts[k]:self.starts[k + 1]]
                worlds.append(target_kinds(self.target_pos[:t], self.target_radius[:t],
                                           np.where(index >= 0, index - k * t, -1), radius))
            self._kinds = TargetKinds(*(np.concatenate(kind) for kind in zip(*worlds)))
        return self._kinds

    def rng_for(self, rows: np.ndarray) -> _RowStreams:
        return _RowStreams(self._rngs, np.bincount(self.world_of.take(rows), minlength=self.n_worlds))

    @property
    def robot_tree(self) -> cKDTree:
        raise RuntimeError("a batch of worlds has one robot tree per world, not one over all of them")

    def _robot_pairs(self, reach: float):
        """The Verlet list of ``Simulation._robot_pairs``, kept per world: a world's list is rebuilt from its own
        KD-tree when one of its robots moved more than half the skin, as it is in a lone run."""
        listed = self._pair_list_reach(reach)
        if self._pairs_at is None or listed != self._pairs_reach:
            stale = np.ones(self.n_worlds, bool)
        else:
            d = self.pos - self._pairs_at
            moved = np.sqrt(np.maximum.reduceat(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1], self.starts[:-1]))
            stale = moved > NEIGHBOUR_SKIN / 2
        if stale.any():
            if self._pairs_at is None:
                self._pairs_at = self.pos.copy()
            for k in np.flatnonzero(stale):
                lo, hi = self.starts[k], self.starts[k + 1]
                self._pairs_at[lo:hi] = self.pos[lo:hi]
                if hi - lo < 2:
                    continue
                tree = cKDTree(self.pos[lo:hi], balanced_tree=False, compact_nodes=False)
                self._world_trees[k] = tree
                self._world_pairs[k] = tree.query_pairs(listed + NEIGHBOUR_SKIN, output_type="ndarray").T + lo
            self._pairs_reach = listed
            self._pairs = np.concatenate(self._world_pairs, axis=1)
        i, j = self._pairs
        if len(i) == 0:
            empty = np.empty(0, np.intp)
            return empty, empty, np.empty((0, 2)), np.empty(0)
        d_ij = self.pos.take(i, axis=0) - self.pos.take(j, axis=0)
        dist_ij = length(d_ij[:, 0], d_ij[:, 1])
        near = dist_ij <= reach
        return i.compress(near), j.compress(near), d_ij.compress(near, axis=0), dist_ij.compress(near)

    def robots_within(self, rows: np.ndarray, reach: float):
        """``Simulation.robots_within`` world by world, each asking its own world's tree."""
        empty = np.empty(0, np.intp)
        if len(rows) == 0:
            return empty, empty, np.empty(0)
        if self._pairs_at is None:
            self._robot_pairs(self._pairs_reach if self._pairs_reach >= 0 else reach)
        out_a, out_b, out_d = [], [], []
        worlds = self.world_of.take(rows)
        for k in np.unique(worlds):
            lo, hi = self.starts[k], self.starts[k + 1]
            tree = self._world_trees[k]
            if hi - lo < 2 or tree is None:
                continue
            mine = rows.compress(worlds == k) - lo
            pos = self.pos[lo:hi]
            slack = max_moved(pos, self._pairs_at[lo:hi])
            found = cKDTree(pos.take(mine, axis=0)).sparse_distance_matrix(tree, reach + slack,
                                                                           output_type="ndarray")
            a, b = mine.take(found["i"]), found["j"].astype(np.intp)
            d = pos.take(a, axis=0) - pos.take(b, axis=0)
            dist = length(d[:, 0], d[:, 1])
            keep = (dist <= reach) & (a != b)
            out_a.append(a.compress(keep) + lo)
            out_b.append(b.compress(keep) + lo)
            out_d.append(dist.compress(keep))
        if not out_a:
            return empty, empty, np.empty(0)
        return np.concatenate(out_a), np.concatenate(out_b), np.concatenate(out_d)


def step_to_end(batch: WorldBatch, max_steps: int) -> None:
    """``run_to_end`` for every world: each steps until its robots have arrived or ``max_steps`` are spent."""
    while True:
        batch.stop_worlds(batch.world_all_arrived() | (batch.step_count >= max_steps))
        if not batch.live.any():
            break
        batch.step()
    batch.measure()


def run_batch(scenario: Scenario, seeds: Sequence[int], technique: str | None = None, max_steps: int | None = None,
              name: str = "") -> list[dict]:
    """The ``robpath run --json`` report of ``scenario`` under each seed (its ``sim.seed``), stepped together.

    Each report equals the lone run's (``run_to_end`` for ``max_steps``, default the scenario's), but for
    ``wall_time`` and ``steps_per_second``: the batch's wall time shared out by the steps each world ran.
    """
    budget = scenario.sim.max_steps if max_steps is None else int(max_steps)
    start = time.perf_counter()
    batch = WorldBatch(scenario, seeds, technique)
    step_to_end(batch, budget)
    wall = time.perf_counter() - start
    steps = np.maximum(batch.world_steps, 0)
    share = steps / steps.sum() if steps.sum() else np.full(batch.n_worlds, 1.0 / batch.n_worlds)
    return [metrics_dict(batch.world_view(k), name, wall * float(share[k])) for k in range(batch.n_worlds)]


# --------------------------------------------------------------------- pieces
class _NoSharedStream:
    """Stands for ``Simulation.rng`` in a batch: a draw must say whose it is (``rng_for``)."""

    def __getattr__(self, name):
        raise RuntimeError("a batch of worlds draws through rng_for(rows), one stream per world")


class _RowStreams:
    """Draws for rows of several worlds: world k's share (``counts[k]`` draws, in row order) from its stream."""

    def __init__(self, streams: list[np.random.Generator], counts: np.ndarray):
        self.streams, self.counts = streams, counts

    def _draw(self, size: int, draw) -> np.ndarray:
        if size != int(self.counts.sum()):
            raise ValueError(f"expected one draw per row ({int(self.counts.sum())}), got {size}")
        parts = [draw(self.streams[k], int(self.counts[k])) for k in np.flatnonzero(self.counts)]
        return np.concatenate(parts) if parts else np.empty(0)

    def random(self, size: int) -> np.ndarray:
        return self._draw(size, lambda g, c: g.random(c))

    def uniform(self, low: float, high: float, size: int) -> np.ndarray:
        return self._draw(size, lambda g, c: g.uniform(low, high, c))


class _WorldMetrics(Metrics):
    """``Metrics`` of all robots, with the collision counts and the minimum clearances kept per world too."""

    def __init__(self, n_robots: int, world_of: np.ndarray, n_worlds: int):
        super().__init__(n_robots)
        self.world_of = world_of
        self.obstacle_hits = np.zeros(n_worlds, np.int64)
        self.robot_hits = np.zeros(n_worlds, np.int64)
        self.min_obstacle = np.full(n_worlds, np.inf)
        self.min_robot = np.full(n_worlds, np.inf)

    def record_contacts(self, obs_robot, obs_index, obs_clearance, n_obstacles, pair_i, pair_j, pair_clearance,
                        outside_world):
        new_obs, new_rr = super().record_contacts(obs_robot, obs_index, obs_clearance, n_obstacles, pair_i,
                                                  pair_j, pair_clearance, outside_world)
        w = len(self.obstacle_hits)
        np.minimum.at(self.min_obstacle, self.world_of.take(obs_robot), obs_clearance)
        np.minimum.at(self.min_robot, self.world_of.take(pair_i), pair_clearance)
        if len(new_obs):
            self.obstacle_hits += np.bincount(self.world_of.take(new_obs), minlength=w)
        if len(new_rr):           # the first robots of the new robot-robot episodes, then their partners
            self.robot_hits += np.bincount(self.world_of.take(new_rr[:len(new_rr) // 2]), minlength=w)
        return new_obs, new_rr

    def world(self, k: int, rows: slice) -> Metrics:
        one = Metrics(rows.stop - rows.start)
        one.robot_obstacle = int(self.obstacle_hits[k])
        one.robot_robot = int(self.robot_hits[k])
        one.min_obstacle_clearance = float(self.min_obstacle[k])
        one.min_robot_clearance = float(self.min_robot[k])
        one.path_length = self.path_length[rows].copy()
        return one


class _WorldCountedNet(ConflictNet):
    """The conflict net of all robots (its pairs never cross worlds), counting the reported firings per world
    while the world runs."""

    def count_for(self, world_of: np.ndarray, live: np.ndarray) -> None:
        self._world_of, self._live = world_of, live
        self._world_counts = {name: np.zeros(len(live), np.int64) for name, _, _ in _COUNTED}

    def update(self, *args, **kwargs) -> None:
        super().update(*args, **kwargs)
        running = self._live.take(self._world_of)
        for name, transition, per in _COUNTED:
            fired = (self.fired == transition) & running
            if fired.any():
                self._world_counts[name] += np.bincount(self._world_of.compress(fired),
                                                        minlength=len(self._live)) // per

    def world_counters(self, k: int) -> dict[str, int]:
        return {name: int(counts[k]) for name, counts in self._world_counts.items()}


def _tiled(one: ObstacleGeometry, copies: int) -> ObstacleGeometry:
    """``copies`` copies of one world's obstacle geometry in a row, obstacle indices and ids made distinct."""
    s, m = len(one.a), one.n_obstacles
    ids = [f"w{k}/{name}" for k in range(copies) for name in one.ids]
    starts = np.concatenate([one.starts[:-1] + k * s for k in range(copies)] + [[copies * s]]).astype(np.intp)
    return ObstacleGeometry(
        a=np.tile(one.a, (copies, 1)), b=np.tile(one.b, (copies, 1)), cap=np.tile(one.cap, copies),
        owner=np.concatenate([one.owner + k * m for k in range(copies)]).astype(np.intp), starts=starts,
        alpha=np.tile(one.alpha, copies), solid=np.tile(one.solid, copies), ids=ids, n_user=one.n_user * copies)


def _world_index(geometry: ObstacleGeometry, reach: float, one: ObstacleGeometry, copies: int,
                 world_of: np.ndarray, world) -> ObstacleIndex:
    """An ObstacleIndex over the tiled geometry whose grids hold each world's copy at its own place on a grid of
    worlds, asked with each robot's position moved to its world's place. The grids only propose candidates (and
    pairs of two worlds are dropped); the index measures every distance on the true geometry and positions."""
    if one.n_obstacles == 0:
        return ObstacleIndex(geometry, reach)
    cols = max(1, math.ceil(math.sqrt(copies)))
    bounds = one.bounds()
    lo = np.minimum(bounds[:, :2].min(axis=0), 0.0)
    hi = np.maximum(bounds[:, 2:].max(axis=0), (world.width, world.height))
    pitch = hi - lo + 2 * reach + WORLD_GAP
    place = np.column_stack([np.arange(copies) % cols, np.arange(copies) // cols]) * pitch     # (W, 2)
    seg_world = np.repeat(np.arange(copies), len(one.a))
    shifted = replace(geometry, a=geometry.a + place[seg_world], b=geometry.b + place[seg_world])
    index = ObstacleIndex(shifted, reach)
    obstacle_world = np.repeat(np.arange(copies), one.n_obstacles)
    index.segment_grid = _ShiftedGrid(index.segment_grid, place, world_of, seg_world)
    index.solid_grid = _ShiftedGrid(index.solid_grid, place, world_of, obstacle_world.take(index.solid_ids))
    index.geometry = geometry
    index.solid_boxes = geometry.bounds()[index.solid_ids] if len(index.solid_ids) else np.empty((0, 4))
    return index


class _ShiftedGrid:
    """A BoxGrid over boxes moved to their world's place, asked at the points moved to theirs; only pairs of one
    world come back. Asked with every robot's position (the index's queries are)."""

    def __init__(self, grid, place: np.ndarray, world_of: np.ndarray, box_world: np.ndarray):
        self.grid, self.world_of, self.box_world = grid, world_of, box_world
        self.shift = place.take(world_of, axis=0)

    def query(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if len(points) != len(self.shift):
            raise ValueError("a batch's obstacle index is asked for every robot at once")
        point_of, box = self.grid.query(points + self.shift)
        same = self.world_of.take(point_of) == self.box_world.take(box)
        return point_of.compress(same), box.compress(same)
