"""The bundled scenarios in ``scenarios/`` are valid and survive a save."""

from __future__ import annotations

from pathlib import Path

import pytest

from robpath.io import dump_scenario, load_scenario, parse_scenario
from robpath.model.placement import expand_robots

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
FILES = sorted(SCENARIOS.glob("*.yaml"))


def test_there_are_bundled_scenarios():
    assert {"default.yaml", "corridor.yaml", "swarm.yaml"} <= {p.name for p in FILES}


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_bundled_scenario_is_valid(path: Path):
    scenario = load_scenario(path)
    assert scenario.name and scenario.robots and scenario.targets
    assert parse_scenario(dump_scenario(scenario)) == scenario


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_bundled_scenario_names_a_registered_technique(path: Path):
    from robpath.engine.techniques import technique_names
    known = technique_names()
    load_scenario(path, known_techniques=known)


def test_the_swarm_has_two_hundred_robots():
    assert len(expand_robots(load_scenario(SCENARIOS / "swarm.yaml"))) == 200
