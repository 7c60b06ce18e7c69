"""The Run menu's Real robots mode: the window drives emulated robots over UDP, shows each robot's connection,
stops the robots on Pause, Start Again and close, and refuses a bad hardware section."""

from __future__ import annotations

import json
import math
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QLabel

from robpath.gui.live.simulation_controller import TICK_MS, SimulatedStepper
from robpath.gui.real.real_mode import RealStepper
from robpath.hardware import wire
from robpath.hardware.realmode import LinkState
from robpath.io import save_scenario
from robpath.model.entities import RobotSpec, Target
from robpath.model.obstacles import CircleObstacle
from robpath.model.params import SimParams, World
from robpath.model.scenario import Scenario

REPO = Path(__file__).resolve().parents[2]
START_MS = 90_000       # a loaded 2-core machine may take many seconds to start the emulator (numpy, scipy)
RUN_MS = 120_000        # the run itself is a few seconds of robot time
STOP_MS = 30_000
WATCHDOG = 0.5          # [s] the scenario's hardware.watchdog
KEY = "three-robots-test-key"   # the scenario's shared key


def three_robots(hardware: dict | None = None) -> Scenario:
    """Three robots cross a 6 m × 4 m room to their own targets, 3 m away; RobPath binds any free port."""
    hw = {"link": "udp", "bind": "127.0.0.1:0", "pose_timeout": 0.6, "watchdog": WATCHDOG,
          "key": KEY}
    robots = tuple(RobotSpec(id=f"r{k}", position=(1.0, y), heading=0.0, target=f"t{k}")
                   for k, y in enumerate((1.0, 2.0, 3.0), 1))
    # the targets 1.3 m apart: 1 m apart (a robot's width between the rims), the middle robot sometimes went
    # round the two robots parked beside its target for ever (1 run in 4 to 6 against the emulator's real time)
    targets = tuple(Target(id=f"t{k}", position=(4.5, y), radius=0.4) for k, y in enumerate((0.7, 2.0, 3.3), 1))
    return Scenario(name="three real robots", world=World(6.0, 4.0, True),
                    obstacles=(CircleObstacle(id="post", center=(3.0, 0.3), radius=0.2),),
                    robots=robots, targets=targets, sim=SimParams(dt=0.05, max_steps=2000, seed=0),
                    hardware={**hw, **(hardware or {})})


def opened(window, scenario):
    window.document.reset(scenario)
    window.view.fit_world()
    return window.simulation


def action(window, name) -> QAction:
    found = window.findChild(QAction, name)
    assert found is not None, name
    return found


def in_simulation_mode(window) -> bool:
    return (action(window, "simulationModeAction").isChecked()
            and not action(window, "realRobotsModeAction").isChecked()
            and not window.live_actions.real_mode.active
            and isinstance(window.simulation.stepper, SimulatedStepper))


def port_is_free(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        try:
            probe.bind(("127.0.0.1", port))
        except OSError:
            return False
    return True


class EmulatorProcess:
    """``robpath emulate`` in its own process against RobPath's port, with a status file; ended in close()."""

    def __init__(self, tmp_path, scenario, port):
        self.scenario_path = tmp_path / "emulated.yaml"
        save_scenario(scenario, self.scenario_path)
        self.status_path = tmp_path / "emulator_status.json"
        self.log = open(tmp_path / "emulator.err", "w")
        self.proc = subprocess.Popen([sys.executable, "-m", "robpath", "emulate", str(self.scenario_path),
                                      "--port", str(port), "--status", str(self.status_path)],
                                     cwd=REPO, stdout=subprocess.DEVNULL, stderr=self.log)

    def status(self) -> dict | None:
        try:
            return json.loads(self.status_path.read_text())
        except (FileNotFoundError, json.JSONDecodeError):
            return None

    def robots(self) -> dict:
        status = self.status()
        return status["robots"] if status else {}

    def errors(self) -> str:
        self.log.flush()
        return (self.status_path.parent / "emulator.err").read_text()

    def close(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()


@pytest.fixture
def emulator_factory(tmp_path, request):
    def make(scenario, port):
        emulator = EmulatorProcess(tmp_path, scenario, port)
        request.addfinalizer(emulator.close)
        return emulator
    return make


@pytest.fixture
def leave_real_mode(window):
    """Whatever a test does, the link is closed at its end."""
    yield
    window.live_actions.real_mode.leave(message=False)


class FakeRobots:
    """One UDP socket standing in for every robot's configured address: it sends their poses (standing still at
    their start) and collects RobPath's commands."""

    def __init__(self):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.setblocking(False)
        self.address = "127.0.0.1:%d" % self.sock.getsockname()[1]
        self.commands: list[dict] = []
        self.seq = 0

    def send_poses(self, robpath, robots) -> bool:
        self.seq += 1
        for robot in robots:
            x, y = robot.position
            self.sock.sendto(wire.encode("pose", robot.id, self.seq, (x, y, 0.0), KEY.encode()), robpath)
        return True

    def drain(self) -> list[dict]:
        while True:
            try:
                data, _ = self.sock.recvfrom(2048)
            except BlockingIOError:
                return self.commands
            self.commands.append(json.loads(data[wire.MAC_LENGTH + 1:]))


    def close(self):
        self.sock.close()


@pytest.fixture
def fake_robots():
    robots = FakeRobots()
    yield robots
    robots.close()


def all_connected(ctl) -> bool:
    stepper = ctl.stepper
    return isinstance(stepper, RealStepper) and bool(np.all(stepper.state == LinkState.CONNECTED))


# --- with the emulator -------------------------------------------------------------------------------------------
@pytest.mark.slow
def test_real_robots_arrive_and_leaving_the_mode_closes_the_link(window, ui, qtbot, dialog_log,
                                                                 emulator_factory, leave_real_mode):
    scenario = three_robots()
    ctl = opened(window, scenario)
    ui.trigger("realRobotsModeAction")
    real = window.live_actions.real_mode
    assert dialog_log.errors == [] and real.active and action(window, "realRobotsModeAction").isChecked()
    assert isinstance(ctl.stepper, RealStepper) and ctl.timer.interval() == 50      # one tick per sim.dt
    assert ctl.colouring == "connection" and action(window, "colourByConnectionAction").isChecked()
    assert "Connection" in window.findChild(QLabel, "liveLegend").text()
    label = window.findChild(QLabel, "realRobotsLabel")
    assert "0 connected · 0 lost · 3 never seen · 0 dropped" in real.status_text()
    assert "3 never seen" in label.text() and label.isVisible()
    port = real.link.address[1]
    assert port != 0
    emulator = emulator_factory(scenario, port)
    qtbot.waitUntil(lambda: len(emulator.robots()) == 3, timeout=START_MS)
    start = {rid: (r["x"], r["y"]) for rid, r in emulator.robots().items()}
    ui.trigger("startAction")
    assert ctl.running
    qtbot.waitUntil(lambda: all_connected(ctl), timeout=START_MS)
    qtbot.waitUntil(lambda: "3 connected · 0 lost · 0 never seen · 0 dropped" in real.status_text(),
                    timeout=STOP_MS)
    qtbot.waitUntil(lambda: "3 connected" in label.text(), timeout=STOP_MS)     # refreshed 4 times a second
    assert list(window.scene.robots_item.colour_index) == [LinkState.CONNECTED] * 3
    with qtbot.waitSignal(ctl.finished, timeout=RUN_MS):
        pass
    assert ctl.sim.all_arrived and not ctl.running, emulator.errors()
    # the emulator's true poses reached the targets, and the arrival pause sent stop commands
    qtbot.waitUntil(lambda: all(r["v"] == 0 and r["w"] == 0 for r in emulator.robots().values()),
                    timeout=STOP_MS)
    truth = emulator.robots()
    for k, rid in enumerate(("r1", "r2", "r3")):
        goal = scenario.targets[k].position
        assert math.dist((truth[rid]["x"], truth[rid]["y"]), goal) < 0.6, (rid, truth[rid])
        assert math.dist((truth[rid]["x"], truth[rid]["y"]), start[rid]) > 2.5
        assert truth[rid]["watchdog_stop_at"] is None     # stopped by command, not by the watchdog
    link = real.link
    ui.trigger("simulationModeAction")
    assert in_simulation_mode(window)
    assert link.sock is None and port_is_free(port)
    assert ctl.colouring == "state" and not action(window, "colourByConnectionAction").isEnabled()
    assert ctl.timer.interval() == TICK_MS and not label.isVisible()


@pytest.mark.slow
def test_pause_stops_the_robots_and_closing_the_window_stops_them_and_closes_the_link(
        window, ui, qtbot, dialog_log, emulator_factory, leave_real_mode):
    scenario = three_robots()
    ctl = opened(window, scenario)
    ui.trigger("realRobotsModeAction")
    real = window.live_actions.real_mode
    port = real.link.address[1]
    emulator = emulator_factory(scenario, port)
    ui.trigger("startAction")

    def all_moving():
        robots = emulator.robots()
        return len(robots) == 3 and all(r["v"] > 0.05 for r in robots.values())
    qtbot.waitUntil(all_moving, timeout=START_MS)
    paused_at = time.monotonic()          # the emulator's clock is this machine's monotonic clock
    ui.trigger("pauseAction")
    assert not ctl.running

    def stopped_by_command(since):
        robots = emulator.robots()
        return all(r["v"] == 0 and r["w"] == 0 and r["last_command"] >= since and r["watchdog_stop_at"] is None
                   for r in robots.values())
    qtbot.waitUntil(lambda: stopped_by_command(paused_at), timeout=STOP_MS)
    # while paused the link is still read: the robots stay connected in the colours and counts
    assert "3 connected" in real.status_text()
    assert "3 connected" in window.findChild(QLabel, "realRobotsLabel").text()
    ui.trigger("startAction")
    qtbot.waitUntil(all_moving, timeout=STOP_MS)
    link = real.link
    closed_at = time.monotonic()
    window.close()
    assert link.sock is None and port_is_free(port) and not real.active
    qtbot.waitUntil(lambda: stopped_by_command(closed_at), timeout=STOP_MS)


# --- without robots ---------------------------------------------------------------------------------------------
def test_start_again_and_rebuilds_in_real_mode_send_stops_and_keep_driving(window, ui, qtbot, dialog_log,
                                                                           fake_robots, leave_real_mode):
    scenario = three_robots({"robots": {f"r{k}": fake_robots.address for k in (1, 2, 3)}})
    ctl = opened(window, scenario)
    ui.trigger("realRobotsModeAction")
    real = window.live_actions.real_mode
    assert real.active and dialog_log.errors == []
    for name in ("stepAction", "fasterAction", "slowerAction"):
        assert not action(window, name).isEnabled(), name
    ui.trigger("startAction")
    robpath = real.link.address
    # nothing is planned or sent before the robots speak; then every robot gets a command every tick
    assert ctl.stepper.waiting and fake_robots.drain() == []

    def driving():
        fake_robots.send_poses(robpath, scenario.robots)
        return len({c["id"] for c in fake_robots.drain() if c["v"] > 0}) == 3
    qtbot.waitUntil(driving, timeout=STOP_MS)
    assert ctl.sim.step_count > 0 and not ctl.stepper.waiting
    seen = len(fake_robots.drain())
    link = real.link
    ui.trigger("startAgainAction")
    assert not ctl.running and ctl.sim.step_count == 0
    qtbot.waitUntil(lambda: len(fake_robots.drain()) >= seen + 9, timeout=STOP_MS)
    after = fake_robots.drain()[seen:]
    assert all(c["v"] == 0 and c["w"] == 0 for c in after) and sorted(c["id"] for c in after) == ["r1"] * 3 + [
        "r2"] * 3 + ["r3"] * 3
    assert real.link is link and real.run.sim is ctl.sim and ctl.stepper.run is real.run
    # an edit of the robots rebuilds the simulation: the mode follows it with a new link
    hardware = {**scenario.hardware, "robots": {"r1": fake_robots.address, "r2": fake_robots.address}}
    window.document.push(scenario.with_(robots=scenario.robots[:2], hardware=hardware), "Drop a robot")
    assert real.active and real.run.sim is ctl.sim and ctl.sim.n_robots == 2
    assert link.sock is None and real.link is not link
    ui.trigger("simulationModeAction")
    assert in_simulation_mode(window) and dialog_log.errors == []
    for name in ("stepAction", "fasterAction", "slowerAction"):
        assert action(window, name).isEnabled(), name


def test_a_port_in_use_shows_the_error_and_returns_to_simulation(window, ui, dialog_log):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as taken:
        taken.bind(("127.0.0.1", 0))
        port = taken.getsockname()[1]
        opened(window, three_robots({"bind": f"127.0.0.1:{port}"}))
        ui.trigger("realRobotsModeAction")
    assert len(dialog_log.errors) == 1 and f"127.0.0.1:{port}" in dialog_log.errors[0], dialog_log.errors
    assert in_simulation_mode(window)
    assert window.simulation.colouring == "state"


def test_an_unknown_link_shows_the_error_and_returns_to_simulation(window, ui, dialog_log):
    opened(window, three_robots({"link": "serial"}))
    ui.trigger("realRobotsModeAction")
    assert len(dialog_log.errors) == 1 and "hardware.link" in dialog_log.errors[0], dialog_log.errors
    assert in_simulation_mode(window)


def test_a_scenario_without_robots_cannot_go_real(window, ui, dialog_log):
    opened(window, Scenario(name="empty", world=World(6.0, 4.0, True)))
    ui.trigger("realRobotsModeAction")
    assert len(dialog_log.errors) == 1 and "no robots" in dialog_log.errors[0]
    assert in_simulation_mode(window)
    assert dialog_log.infos == []
