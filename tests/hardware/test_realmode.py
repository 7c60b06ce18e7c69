"""RealRun against a scripted link: lost robots, commands for lost and arrived robots, connection states,
prediction over the latency, and run_real's stop at the end; plus the package's import hygiene."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
from helpers import REPO, five_robots

from robpath.engine.simulation import Simulation
from robpath.errors import HardwareError, ScenarioError
from robpath.hardware.link import LinkStats, Pose, RobotLink
from robpath.hardware.realmode import LinkState, RealRun, run_real
from robpath.model.hardware import HardwareConfig


class ScriptedLink:
    """Poses set by the test, commands recorded; the clock is the test's."""

    def __init__(self):
        self.now = 100.0
        self.stats = LinkStats()
        self.pose_table: dict[str, Pose] = {}
        self.sent: list[dict] = []
        self.stops = 0
        self.closed = False

    def connect(self):
        pass

    def send(self, commands):
        self.sent.append(dict(commands))

    def poses(self):
        return dict(self.pose_table)

    def stop_all(self):
        self.stops += 1

    def poll(self, timeout):
        self.now += timeout

    def close(self):
        self.closed = True

    def clock(self):
        return self.now


def make_run(**hardware):
    scenario = five_robots()
    scenario = scenario.with_(hardware={**scenario.hardware, **hardware})
    link = ScriptedLink()
    sim = Simulation(scenario)
    return RealRun(sim, link, HardwareConfig.from_mapping(scenario.hardware), clock=link.clock), link, sim


def test_scripted_link_follows_the_protocol():
    assert isinstance(ScriptedLink(), RobotLink)


def test_states_lost_robots_and_zero_commands():
    run, link, sim = make_run()
    assert run.state_names() == ["never-seen"] * 5
    link.pose_table = {rid: Pose(float(x), float(y), 0.0, link.now) for rid, (x, y) in zip(sim.ids, sim.pos)}
    link.pose_table["r2"] = Pose(1.5, 2.0, 0.0, link.now - 5.0)     # stale
    del link.pose_table["r5"]                                          # never heard from
    run.tick()
    assert run.state_names() == ["connected", "lost", "connected", "connected", "never-seen"]
    assert run.state.dtype == np.int8 and run.state[1] == LinkState.LOST
    sent = link.sent[-1]
    assert set(sent) == set(sim.ids)
    assert sent["r2"] == (0.0, 0.0) and sent["r5"] == (0.0, 0.0)
    assert sent["r1"][0] > 0 and all(math.isfinite(v) for c in sent.values() for v in c)
    assert not sim.enabled[1] and not sim.enabled[4]


def test_arrived_robots_are_sent_zero_and_poses_are_used():
    run, link, sim = make_run()
    link.pose_table = {rid: Pose(1.5, 1.0 + k, 0.0, link.now) for k, rid in enumerate(sim.ids)}
    link.pose_table["r3"] = Pose(6.5, 3.0, 45.0, link.now)           # on its target
    run.tick()
    assert sim.arrived[2] and link.sent[-1]["r3"] == (0.0, 0.0)
    assert sim.pos[2].tolist() == [6.5, 3.0] and sim.heading[2] == pytest.approx(math.radians(45))


def test_prediction_carries_poses_over_the_latency():
    run, link, sim = make_run(latency=0.2)
    speed = np.full(5, 1.0)
    run._in_flight.extend([(link.now - 0.3, speed, np.zeros(5)), (link.now - 0.1, speed, np.zeros(5))])
    pos, heading = run.predict(sim.pos, sim.heading, link.now)
    assert np.allclose(pos[:, 0] - sim.pos[:, 0], 0.2) and np.allclose(heading, sim.heading)
    run0, link0, sim0 = make_run()
    assert run0.predict(sim0.pos, sim0.heading, link0.now)[0] is sim0.pos


def test_run_real_stops_the_robots_and_refuses_silence():
    scenario = five_robots()
    link = ScriptedLink()
    with pytest.raises(HardwareError, match="no robot sent a pose"):
        run_real(scenario, 10, link=link, wait_for_robots=0.5, clock=link.clock)
    assert link.stops == 1 and not link.closed        # a link handed in stays open for its owner

    link = ScriptedLink()
    sim = Simulation(scenario)
    link.pose_table = {rid: Pose(float(x), float(y), 0.0, link.now) for rid, (x, y) in zip(sim.ids, sim.pos)}
    result = run_real(scenario, 3, link=link, clock=link.clock)
    assert result.ticks == 3 and len(link.sent) == 3 and link.stops == 1
    assert not result.all_arrived and result.state == ["connected"] * 5


def test_configured_robots_must_exist():
    scenario = five_robots()
    with pytest.raises(ScenarioError, match="hardware.robots.r9"):
        RealRun(Simulation(scenario), ScriptedLink(), HardwareConfig.from_mapping({"robots": {"r9": "1.2.3.4:5"}}))


def test_hardware_modules_import_without_qt_or_roslibpy():
    code = ("import sys\n"
            "import robpath.hardware, robpath.hardware.udp, robpath.hardware.realmode, robpath.hardware.emulator\n"
            "import robpath.hardware.rosbridge\n"
            "bad = [m for m in sys.modules if m.startswith(('PySide6', 'shiboken', 'roslibpy', 'twisted'))]\n"
            "assert not bad, bad\n")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=REPO, timeout=120)


def test_a_robot_first_seen_away_from_its_scenario_start_has_not_moved_there():
    """A real robot stands where it stands: its first pose replaces the scenario's start, so the jump there is
    neither path nor speed (a run whose robots were already home read 4.8 m of path in 6 steps of 0.05 s)."""
    run, link, sim = make_run()
    start = sim.pos.copy()
    link.pose_table = {rid: Pose(float(x) + 2.0, float(y), 0.0, link.now) for rid, (x, y) in zip(sim.ids, start)}
    del link.pose_table["r5"]                                  # seen only a tick later, 1 m from its start
    run.tick()
    assert sim.path_length[:4].tolist() == [0.0] * 4 and np.all(sim.speed[:4] == 0.0)
    link.now += sim.dt
    link.pose_table = {rid: Pose(float(x) + 2.1, float(y), 0.0, link.now) for rid, (x, y) in zip(sim.ids, start)}
    link.pose_table["r5"] = Pose(float(start[4, 0]) + 1.0, float(start[4, 1]), 0.0, link.now)
    run.tick()
    assert sim.path_length[:4] == pytest.approx([0.1] * 4)     # the moves after the first pose count
    assert sim.path_length[4] == 0.0 and sim.speed[4] == 0.0
