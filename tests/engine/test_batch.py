"""Worlds stepped together in a WorldBatch give what each gives alone: the same reports and, bit for bit, the same
final positions, headings and path lengths, with worlds that finish at different steps."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from robpath.engine.batch import WorldBatch, batchable, run_batch, step_to_end
from robpath.engine.benchworld import bench_scenario, crowd_scenario
from robpath.engine.deadends import dead_end
from robpath.engine.report import metrics_dict, run_to_end
from robpath.engine.simulation import Simulation
from robpath.io import load_scenario
from robpath.model import VelocityMotion

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
WALL_CLOCK = ("wall_time", "steps_per_second")


def _alone(scenario, seed, technique, steps):
    sim = Simulation(scenario.with_(sim=replace(scenario.sim, seed=seed)), technique=technique)
    report = metrics_dict(sim, "w", run_to_end(sim, steps))
    return sim, report


def _without_wall_clock(report):
    return {k: v for k, v in report.items() if k not in WALL_CLOCK}


def _check_batch_equals_alone(scenario, seeds, technique, steps):
    batch = WorldBatch(scenario, seeds, technique)
    step_to_end(batch, steps)
    reports = []
    for k, seed in enumerate(seeds):
        sim, alone = _alone(scenario, seed, technique, steps)
        rows = slice(batch.starts[k], batch.starts[k + 1])
        assert np.array_equal(batch.pos[rows], sim.pos), f"world {k}: positions differ"
        assert np.array_equal(batch.heading[rows], sim.heading), f"world {k}: headings differ"
        assert np.array_equal(batch.metrics.path_length[rows], sim.metrics.path_length)
        together = metrics_dict(batch.world_view(k), "w", 1.0)
        assert _without_wall_clock(together) == _without_wall_clock(alone), f"world {k}"
        reports.append(alone)
    return reports


@pytest.mark.parametrize("name, technique, steps", [
    ("dead_ends.yaml", None, 400),                  # 15 robots, the Petri net, escape layer
    ("fig6_u_enclosure.yaml", "modified", 500),
    ("conflict_ring.yaml", None, 600),              # 20 robots in the net's ring
    ("rooms.yaml", None, 500),
])
def test_bundled_worlds_batched_equal_alone(name, technique, steps):
    scenario = load_scenario(SCENARIOS / name)
    _check_batch_equals_alone(scenario, [0, 1, 2], technique, steps)


def test_generated_worlds_batched_equal_alone():
    # a benchmark world (polygons, the net), a crowd placed at random, a dead end whose escape flips coins
    _check_batch_equals_alone(bench_scenario(10, seed=4), [3, 7], None, 300)
    reports = _check_batch_equals_alone(crowd_scenario(12, seed=1), [0, 1, 2], None, 600)
    assert len({r["steps"] for r in reports}) == 3, "the worlds should stop at different steps"
    assert max(r["steps"] for r in reports) < 600
    reports = _check_batch_equals_alone(dead_end(11).scenario, list(range(6)), "modified-escape", 1500)
    assert len({r["per_robot"][0]["path_length"] for r in reports}) > 1, "the seeds should make a difference"


def test_spaced_and_open_targets_are_found_within_each_world():
    """Every world of a batch holds the same targets at the same places; seen together they would all be packed,
    and the robots parked on them would push with the stiff factor that a lone run does not use. A ring of packed
    targets seen together with its copies would not be a ring, and its robots would not avoid each other."""
    from robpath.engine.crowdbench import circle_world, random_swap_world

    _check_batch_equals_alone(random_swap_world(16).scenario, [0, 1], None, 400)
    _check_batch_equals_alone(circle_world(12).scenario, [0, 1], None, 400)


def test_worlds_are_frozen_once_over():
    scenario = load_scenario(SCENARIOS / "conflict_crossing.yaml")
    batch = WorldBatch(scenario, [0, 1], None)
    batch.stop_worlds(np.array([True, False]))
    start = batch.pos.copy()
    for _ in range(20):
        batch.step()
    rows = slice(batch.starts[0], batch.starts[1])
    assert np.array_equal(batch.pos[rows], start[rows])
    assert not np.array_equal(batch.pos[batch.starts[1]:], start[batch.starts[1]:])
    assert batch.world_view(0).step_count == 0 and batch.world_view(1).step_count == 20


def test_run_batch_reports_match_run_to_end():
    scenario = load_scenario(SCENARIOS / "conflict_crossing.yaml")
    together = run_batch(scenario, [2, 3], max_steps=400, name="w")
    for seed, report in zip([2, 3], together):
        _, alone = _alone(scenario, seed, None, 400)
        assert _without_wall_clock(report) == _without_wall_clock(alone)
        assert report["all_arrived"]


def test_moving_obstacles_are_not_batched():
    scenario = load_scenario(SCENARIOS / "fig3_three_obstacles.yaml")
    moving = scenario.with_(obstacles=(replace(scenario.obstacles[0], motion=VelocityMotion((0.1, 0.0))),)
                            + scenario.obstacles[1:])
    assert batchable(scenario) is None
    assert "moving" in batchable(moving)
    with pytest.raises(ValueError, match="moving obstacles"):
        WorldBatch(moving, [0, 1])


def test_a_shared_random_stream_is_refused():
    batch = WorldBatch(load_scenario(SCENARIOS / "conflict_crossing.yaml"), [0, 1])
    with pytest.raises(RuntimeError, match="rng_for"):
        batch.rng.random(3)
    draws = batch.rng_for(np.array([0, 1, 2, 3])).random(4)
    alone = [np.random.default_rng(s).random(2) for s in (0, 1)]
    assert np.array_equal(draws, np.concatenate(alone))
