"""The paper's demonstrations, as bundled scenarios, run headless to the end with their own technique.

Every demonstration must end with every robot arrived and no collision (robot–obstacle or robot–robot) within
the file's own ``sim.max_steps``. Fig. 1 is the exception by design: it demonstrates the classic trap, so with
its own technique (classic) its robot must *not* arrive, and with ``modified`` it must. The conflict scenarios
(``scenarios/conflict_*.yaml``) are discovered by glob, so new ones are covered as they are added.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from robpath.engine.report import run_to_end
from robpath.engine.simulation import Simulation
from robpath.io import load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"

DEMONSTRATIONS = ["fig3_three_obstacles", "fig4_four_obstacles", "fig6_u_enclosure", "dead_ends",
                  "moving_obstacles"]
SLOW = ["fig10_thousand_robots"]
CONFLICTS = sorted(p.stem for p in SCENARIOS.glob("conflict_*.yaml"))
CROWDS = ["crowd_circle"]


def _run(name: str, technique: str | None = None) -> Simulation:
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    sim = Simulation(scenario, technique=technique)
    run_to_end(sim, scenario.sim.max_steps)
    return sim


def _check_completed(name: str) -> None:
    sim = _run(name)
    m = sim.metrics
    missing = [rid for rid, ok in zip(sim.ids, sim.arrived) if not ok]
    assert not missing, (f"{name} ({sim.technique_name}): {len(missing)} of {sim.n_robots} robots did not arrive "
                         f"within {sim.step_count} steps: {missing[:10]}")
    assert m.robot_obstacle == 0, f"{name}: {m.robot_obstacle} robot–obstacle collisions"
    assert m.robot_robot == 0, f"{name}: {m.robot_robot} robot–robot collisions"
    assert m.min_obstacle_clearance > 0
    assert sim.n_robots < 2 or m.min_robot_clearance > 0


@pytest.mark.parametrize("name", DEMONSTRATIONS + CONFLICTS + CROWDS)
def test_demonstration_completes(name):
    _check_completed(name)


@pytest.mark.slow
@pytest.mark.parametrize("name", SLOW)
def test_large_demonstration_completes(name):
    _check_completed(name)


def test_fig10_has_a_thousand_robots_and_several_targets():
    scenario = load_scenario(SCENARIOS / "fig10_thousand_robots.yaml")
    sim = Simulation(scenario)
    assert sim.n_robots == 1000
    assert len(sim.target_ids) >= 5
    assert len(scenario.obstacles) > 0


def test_moving_obstacles_scenario_moves_both_ways():
    from robpath.model.obstacles import PathMotion, VelocityMotion
    scenario = load_scenario(SCENARIOS / "moving_obstacles.yaml")
    motions = [o.motion for o in scenario.obstacles if o.motion is not None]
    assert any(isinstance(m, VelocityMotion) for m in motions)
    assert any(isinstance(m, PathMotion) and m.loop for m in motions)


def test_conflict_scenarios_are_discovered():
    assert all((SCENARIOS / f"{name}.yaml").is_file() for name in CONFLICTS)


def test_fig1_classic_is_trapped():
    sim = _run("fig1_classic_trap")
    assert sim.technique_name == "classic"
    assert not sim.arrived.any(), "the classic field should leave the Fig. 1 robot at a local minimum"
    assert sim.metrics.robot_obstacle == 0
    # it comes to rest short of the target, at the classic field's local minimum
    gap = float(((sim.pos[0] - sim.target_pos[0]) ** 2).sum() ** 0.5)
    assert gap > 0.5


def test_fig1_modified_arrives():
    sim = _run("fig1_classic_trap", technique="modified")
    assert sim.arrived.all()
    assert sim.metrics.robot_obstacle == 0


def test_fig6_field_alone_is_trapped():
    """The U-shaped enclosures trap the modified field; the escape layer is what brings the robots out."""
    scenario = load_scenario(SCENARIOS / "fig6_u_enclosure.yaml")
    sim = Simulation(scenario, technique="modified")
    run_to_end(sim, 1500)
    assert not sim.arrived.any()
