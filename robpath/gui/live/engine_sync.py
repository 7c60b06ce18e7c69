"""Keeping a running Simulation in step with the edited scenario: what changed, and patching the engine for it.

Obstacles, targets, field parameters and the technique are patched into the running engine (robots keep their
poses); anything that defines the robots themselves (robot entries, defaults, the world, the clock, the seed, the
Petri net settings) needs a new Simulation. No Qt here.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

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


def set_obstacles(sim, obstacles) -> None:
    """The edited obstacles into the engine; moving obstacles keep how far they have got (matched by id)."""
    sim.set_obstacles(tuple(obstacles))


def set_field(sim, field_params) -> None:
    """Every changed field parameter applied live with ``sim.with_field``."""
    changes = {f.name: getattr(field_params, f.name) for f in fields(field_params)
               if getattr(field_params, f.name) != getattr(sim.scenario.field, f.name)}
    if changes:
        sim.with_field(**changes)


def set_targets(sim, scenario: Scenario, robot_targets) -> None:
    """New target regions for the running robots. ``robot_targets`` : N target ids (or None), one per robot, as
    ``expand_robots`` assigns them (another length keeps each robot's current target id)."""
    robot_targets = list(robot_targets)
    sim.with_targets(scenario.targets, robot_targets if len(robot_targets) == sim.n_robots else None)


class EngineFollower:
    """The scenario a running Simulation reflects (``synced``, None when there is none) and each edit of the
    document brought into it.

    ``start(scenario)`` when a Simulation was built from ``scenario``; ``stop()`` when it was dropped.
    ``follow(sim, after, robot_targets)`` patches the edit ``synced → after`` into ``sim``, or returns True when
    it needs a new Simulation (``robot_targets()`` gives the robots' target ids; it is asked only when the
    targets changed). A patch the engine refuses raises RobpathError; ``synced`` is ``after`` all the same.
    ``preview(sim, index, dx, dy)`` puts obstacle ``index`` where it is being dragged to, before the edit ends.
    """

    def __init__(self):
        self.synced: Scenario | None = None
        self._preview = None              # (obstacle index, dx, dy) of an obstacle being dragged live

    def start(self, scenario: Scenario | None):
        self.synced = scenario
        self._preview = None

    def stop(self):
        self.start(None)

    def preview(self, sim, index: int, dx: float, dy: float):
        if self.synced is None or index >= len(self.synced.obstacles):
            return
        from robpath.model.obstacles import translated

        obstacles = list(self.synced.obstacles)
        obstacles[index] = translated(obstacles[index], dx, dy)
        self._preview = (index, dx, dy) if (dx or dy) else None
        set_obstacles(sim, obstacles)

    def follow(self, sim, after: Scenario, robot_targets) -> bool:
        plan = plan_sync(self.synced, after)
        if plan.rebuild:
            return True
        if not plan.anything and self._preview is None:
            return False
        try:
            if plan.technique:
                sim.set_technique(after.technique)
            if plan.field:
                set_field(sim, after.field)
            if plan.obstacles or self._preview is not None:
                set_obstacles(sim, after.obstacles)     # a drag that ended where it began puts it back
            if plan.targets:
                set_targets(sim, after, robot_targets())
        finally:
            self.start(after)
        return False
