"""Keeping a running Simulation in step with the edited scenario: what changed, and patching the engine for it.

Obstacles, targets, field parameters and the technique are patched into the running engine (robots keep their
poses); anything that defines the robots themselves (robot entries, defaults, the world, the clock, the seed, the
Petri net settings) needs a new Simulation. No Qt here.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from robpath.engine.geometry import ObstacleIndex
from robpath.model.scenario import Scenario

REBUILD_FIELDS = ("world", "robots", "robot_defaults", "sim", "conflicts")


@dataclass(frozen=True)
class SyncPlan:
    """What a change ``before → after`` asks of the engine."""

    rebuild: bool = False
    obstacles: bool = False
    targets: bool = False
    field: bool = False
    technique: bool = False

    @property
    def anything(self) -> bool:
        return self.rebuild or self.obstacles or self.targets or self.field or self.technique


def plan_sync(before: Scenario, after: Scenario) -> SyncPlan:
    if any(getattr(before, name) != getattr(after, name) for name in REBUILD_FIELDS):
        return SyncPlan(rebuild=True)
    return SyncPlan(obstacles=before.obstacles != after.obstacles, targets=before.targets != after.targets,
                    field=before.field != after.field, technique=before.technique != after.technique)


def _motion_state(sim) -> dict:
    """obstacle id → (offset (2,), velocity (2,)) of every moving obstacle now."""
    motion = sim.motion
    return {sim.obstacles[k].id: (motion.offset[k].copy(), motion.velocity[k].copy())
            for k in motion.moving if sim.obstacles[k].id}


def _restore_motion(sim, state: dict) -> None:
    """Put moving obstacles back where they had moved to: ``set_obstacles`` restarts velocity motions."""
    moved = False
    for k in sim.motion.moving:
        kept = state.get(sim.obstacles[k].id)
        if kept is None:
            continue
        offset, velocity = kept
        sim.motion.offset[k] = offset
        sim.motion.velocity[k] = velocity
        if offset.any():
            sim.geometry.translate(k, float(offset[0]), float(offset[1]))
            moved = True
    if moved:
        sim.index = ObstacleIndex(sim.geometry, sim.index.reach)
        sim.technique.obstacles_changed(sim)


def set_obstacles(sim, obstacles) -> None:
    """``sim.set_obstacles`` keeping the moving obstacles where they are (matched by id)."""
    state = _motion_state(sim)
    sim.set_obstacles(tuple(obstacles))
    _restore_motion(sim, state)


def set_field(sim, field_params) -> None:
    """Every changed field parameter applied live with ``sim.with_field``, moving obstacles kept in place."""
    changes = {f.name: getattr(field_params, f.name) for f in fields(field_params)
               if getattr(field_params, f.name) != getattr(sim.scenario.field, f.name)}
    if changes:
        state = _motion_state(sim)
        sim.with_field(**changes)
        _restore_motion(sim, state)


def set_targets(sim, scenario: Scenario, robot_targets) -> None:
    """New target regions for the running robots. ``robot_targets`` : N target ids (or None), one per robot, as
    ``expand_robots`` assigns them; robots whose target moved, shrank or changed are no longer arrived."""
    old = {tid: (tuple(sim.target_pos[k]), float(sim.target_radius[k])) for k, tid in enumerate(sim.target_ids)}
    old_of_robot = [sim.target_ids[k] if k >= 0 else None for k in sim.target_index]
    sim.target_ids = [t.id for t in scenario.targets]
    sim.target_pos = np.array([t.position for t in scenario.targets], float).reshape(-1, 2)
    sim.target_radius = np.array([t.radius for t in scenario.targets], float)
    index_of = {tid: k for k, tid in enumerate(sim.target_ids)}
    new_index = np.array([index_of.get(t, -1) for t in robot_targets], np.intp)
    if len(new_index) != sim.n_robots:
        new_index = np.array([index_of.get(t, -1) for t in old_of_robot], np.intp)
    same = {t.id for t in scenario.targets if old.get(t.id) == (tuple(map(float, t.position)), float(t.radius))}
    unchanged = np.array([a == b and a in same for a, b in zip(old_of_robot, (sim.target_ids[k] if k >= 0 else None
                                                                              for k in new_index))], bool)
    sim.target_index[:] = new_index
    sim.arrived &= unchanged.reshape(sim.arrived.shape)
    sim.scenario = sim.scenario.with_(targets=scenario.targets)
