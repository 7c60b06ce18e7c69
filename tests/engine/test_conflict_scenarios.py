"""The Petri-net conflict resolver in whole runs of the real Simulation (``docs/model.md`` §5.5–§5.6, scenarios S1–S5).

Every bundled ``scenarios/conflict_*.yaml`` runs with the net on, and the net's invariants are checked after
every single step; then each runs again with ``conflicts.enabled: false``, where only safety is required (the
half-gap speed cap, per contact and along the motion, guarantees it) and the arrivals are recorded, not required.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

from robpath.engine.benchworld import crowd_scenario
from robpath.engine.conflicts import Place
from robpath.engine.simulation import Simulation
from robpath.io import load_scenario
from robpath.model import Scenario

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
NAMES = ["conflict_head_on", "conflict_crossing", "conflict_three_way", "conflict_corridor", "conflict_ring"]
SLOW = {"conflict_ring"}

P4 = int(Place.TASK4_NEGOTIATING)
P6 = int(Place.TASK6_WAITING)


@dataclass
class Run:
    """What one run to the end (or to the budget) showed."""

    sim: Simulation
    budget: int
    violations: list[tuple[int, list[str]]] = field(default_factory=list)
    loser_steps: int = 0                 # robot-steps spent as a loser in Task 4
    loser_max_speed: float = 0.0         # the largest |v| (speed and velocity vector) of such a robot [m/s]
    max_closing: float = -np.inf         # the fastest a loser or waiter moved toward whom it waits for [m/s],
                                         # among those that give way by never closing
    avoiding_steps: int = 0              # robot-steps of losers and waiters giving way by reciprocal avoidance
    waiter_steps: int = 0                # robot-steps spent in Task 6
    last_arrival_step: int = -1


def scenario(name: str, enabled: bool = True) -> Scenario:
    sc = load_scenario(SCENARIOS / f"{name}.yaml")
    assert sc.conflicts.enabled, f"{name}.yaml should switch the net on"
    if not enabled:
        sc = sc.with_(conflicts=replace(sc.conflicts, enabled=False))
    return sc


def run(sc: Scenario, max_steps: int | None = None) -> Run:
    """Step until every robot has arrived or the budget is spent; with the net on, check it every step."""
    sim = Simulation(sc)
    budget = sc.sim.max_steps if max_steps is None else max_steps
    out = Run(sim, budget)
    net = sim.conflicts
    for _ in range(budget):
        if sim.all_arrived:
            break
        sim.step()
        if net is None:
            continue
        avoiding = sim.last_plan.avoiding
        problems = net.check_invariants(sim.pos, sim.vel, sim.radius, avoiding=avoiding)
        if problems:
            out.violations.append((sim.step_count, problems))
        loser = (net.place == P4) & ~net.winner
        if loser.any():
            out.loser_steps += int(np.count_nonzero(loser))
            out.loser_max_speed = max(out.loser_max_speed, float(np.max(np.abs(sim.speed[loser]))),
                                      float(np.max(np.abs(sim.vel[loser]))))
        out.waiter_steps += int(np.count_nonzero(net.place == P6))
        closing = net.closing_speeds(net.last_pos, sim.vel, avoiding)
        out.avoiding_steps += int(np.count_nonzero(avoiding & (loser | (net.place == P6))))
        if len(closing):
            out.max_closing = max(out.max_closing, float(closing.max()))
    sim.measure()
    if sim.arrived.any():
        out.last_arrival_step = int(sim.arrival_step[sim.arrived].max())
    return out


@lru_cache(maxsize=None)
def bundled_run(name: str, enabled: bool) -> Run:
    """Each bundled run once per session: the tests below only read it."""
    return run(scenario(name, enabled))


def params(names):
    return [pytest.param(n, marks=pytest.mark.slow) if n in SLOW else n for n in names]


def not_arrived(r: Run) -> list[str]:
    return [r.sim.ids[i] for i in np.flatnonzero(~r.sim.arrived)]


# --------------------------------------------------------------------------- net on: S1–S4 and the ring
@pytest.mark.parametrize("name", params(NAMES))
def test_net_on_invariants_hold_every_step_and_everyone_arrives_safely(name):
    r = bundled_run(name, True)
    sim = r.sim
    assert r.violations == [], f"first violations (step, problems): {r.violations[:3]}"
    assert sim.all_arrived, f"not arrived within {r.budget} steps: {not_arrived(r)}"
    assert sim.metrics.robot_robot == 0
    assert sim.metrics.robot_obstacle == 0
    assert sim.metrics.min_robot_clearance > 0.0
    assert sim.conflicts.counters["negotiated"] >= 1, "the robots never came into conflict"
    # every loser and waiter that gives way by never closing took no step toward whom it waits for (the cap makes
    # it exactly 0); those bound for spaced targets that follow the field give way by the avoidance instead
    assert r.max_closing <= 1e-12


@pytest.mark.parametrize("name", ["conflict_head_on", "conflict_three_way"])
def test_without_give_way_losers_stand_exactly_still_as_in_the_paper(name):
    """``give_way: false`` is the paper's Task 4: the loser has v = ω = 0 for as long as it is in Task 4."""
    sc = scenario(name)
    r = run(sc.with_(conflicts=replace(sc.conflicts, give_way=False)))
    assert r.violations == [], r.violations[:3]
    assert r.loser_steps > 0
    assert r.loser_max_speed == 0.0
    assert r.sim.all_arrived


def test_head_on_negotiates_at_most_twice_and_the_loser_gives_way():
    """S1 (the paper's Figs. 12–13): one T3 firing as they meet, and at most one more as they pass side by side
    (the rotational repulsion makes them pass close). The targets are spaced, so the loser gives way by taking
    the whole reciprocal avoidance of its winner (docs/crowds.md §11) in every step of Task 4, and none gives way
    by never closing: the closing speeds checked are none."""
    r = bundled_run("conflict_head_on", True)
    net = r.sim.conflicts
    assert 1 <= net.counters["negotiated"] <= 2
    assert r.loser_steps > 0, "no robot was ever a loser in Task 4"
    assert r.avoiding_steps == r.loser_steps + r.waiter_steps
    assert r.max_closing <= 1e-12
    assert net.counters["timeouts"] == 0 and net.counters["swaps"] == 0
    assert r.sim.all_arrived


def test_three_way_has_a_task6_waiter():
    """S3: with three robots converging, one pair negotiates and the third waits (T7 fires)."""
    r = bundled_run("conflict_three_way", True)
    net = r.sim.conflicts
    assert net.counters["waits"] >= 1
    assert r.waiter_steps > 0
    assert net.counters["wait_timeouts"] == 0
    assert r.sim.all_arrived


def test_corridor_swap_does_not_wait_forever(record_property):
    """S4: a swap through a corridor 3r wide. Whether by T4' swap, the T_neg timeout or otherwise (the escape
    layer backing a robot out), it must end: both arrive, and no robot overstays in P4 or P6 (invariant 6)."""
    r = bundled_run("conflict_corridor", True)
    net = r.sim.conflicts
    record_property("swaps", net.counters["swaps"])
    record_property("timeouts", net.counters["timeouts"])
    record_property("negotiated", net.counters["negotiated"])
    assert net.counters["negotiated"] >= 1
    assert r.violations == []
    assert r.sim.all_arrived, f"not arrived within {r.budget} steps: {not_arrived(r)}"
    assert net.n_records == 0 and not np.any(net.place == P6)


# --------------------------------------------------------------------------- net off
@pytest.mark.parametrize("name", params(NAMES))
def test_net_off_is_still_collision_free(name, record_property):
    """Without the net only the half-gap cap keeps robots apart; arrivals may differ and are recorded."""
    r = bundled_run(name, False)
    sim = r.sim
    assert sim.conflicts is None
    record_property("arrived", f"{int(sim.arrived.sum())}/{sim.n_robots}")
    record_property("last_arrival_step", r.last_arrival_step)
    assert sim.metrics.robot_robot == 0
    assert sim.metrics.robot_obstacle == 0
    assert sim.metrics.min_robot_clearance > 0.0


# --------------------------------------------------------------------------- S5: a thousand robots


@pytest.mark.slow
def test_thousand_random_robots_keep_the_invariants_every_step():
    """S5: invariants 1–7 after each of 150 steps of 1,000 robots; the net is busy, nobody collides."""
    r = run(crowd_scenario(1000), max_steps=150)
    sim = r.sim
    assert sim.n_robots == 1000 and np.all(sim.target_index >= 0)
    assert sim.step_count == 150
    assert r.violations == [], f"first violations (step, problems): {r.violations[:3]}"
    assert r.max_closing <= 1e-12
    c = sim.conflicts.counters
    assert c["negotiated"] > 100 and c["waits"] > 10, c       # the net really was exercised
    assert sim.metrics.robot_robot == 0
    assert sim.metrics.robot_obstacle == 0
