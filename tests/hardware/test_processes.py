"""RobPath and the emulator in separate processes over loopback: a full run under latency and loss, garbage
fired at both sides, and the robots' watchdog after RobPath is killed."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys

import pytest
from helpers import HERE, WATCHDOG, read_json, wait_until

HELPER = str(HERE / "helpers.py")
START_TIMEOUT = 60.0     # [s] a loaded 2-core machine may take many seconds just to import numpy and scipy
RUN_TIMEOUT = 70.0       # [s] the run itself is about 14 s of robot time


class Pair:
    """The two processes of one test, ended (and their pipes closed) whatever happens."""

    def __init__(self, tmp_path, latency_ms=100, loss=0.1, noise=0.01, hardware=None):
        self.dir = tmp_path
        self.port_file, self.result_file, self.status_file = (str(tmp_path / n) for n in
                                                              ("port.json", "result.json", "status.json"))
        # RobPath predicts poses over the round trip: two one-way delays and a tick's worth of phase
        hardware = {"latency": 2 * latency_ms / 1000 + 0.05, **(hardware or {})}
        self.logs = [open(tmp_path / "robpath.err", "w"), open(tmp_path / "emulator.err", "w")]
        self.robpath = self.emulator = None
        try:
            self._start(hardware, latency_ms, loss, noise)
        except BaseException:
            self.close()
            raise

    def _start(self, hardware, latency_ms, loss, noise):
        self.robpath = subprocess.Popen([sys.executable, HELPER, "robpath", self.port_file, self.result_file,
                                         json.dumps(hardware)], stderr=self.logs[0])
        self.emulator = subprocess.Popen([sys.executable, HELPER, "emulator", self.port_file, self.status_file,
                                          str(latency_ms), str(loss), str(noise), "7"], stderr=self.logs[1])
        self.robpath_port = wait_until(lambda: read_json(self.port_file), START_TIMEOUT, "RobPath's port")["port"]

    def status(self):
        return read_json(self.status_file)

    def result(self):
        return read_json(self.result_file)

    def errors(self) -> str:
        return "".join((self.dir / n).read_text() for n in ("robpath.err", "emulator.err")
                       if (self.dir / n).exists())

    def close(self):
        for proc in (self.emulator, self.robpath):
            if proc is None:
                continue
            if proc.poll() is None:
                proc.terminate()
                try:
                    proc.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()
        for log in self.logs:
            log.close()


@pytest.fixture
def pair_factory(tmp_path):
    made = []

    def make(**kw):
        made.append(Pair(tmp_path, **kw))
        return made[-1]
    yield make
    for pair in made:
        pair.close()


def fire_garbage(address) -> int:
    """Send every kind of bad datagram to ``address`` from a raw socket; returns how many were sent."""
    bad = [b"", b"\xff\xfe not utf-8", b"{not json", b"[1, 2, 3]", b'"a string"', b"{" * 900,
           b'{"type": "pose", "id": "r1", "seq": 1, "x": NaN, "y": 0, "heading": 0}',
           b'{"type": "cmd", "id": "r1", "seq": 1, "v": Infinity, "w": 0}',
           b'{"type": "cmd", "id": "r1", "seq": "1", "v": 0, "w": 0}',
           b'{"type": "pose", "id": 5, "seq": 1, "x": 0, "y": 0, "heading": 0}',
           b'{"type": "cmd", "id": "r1", "seq": true, "v": 0, "w": 0}',
           b'{"type": "cmd", "id": "r1", "seq": 1, "v": 1e400, "w": 0}',
           b"x" * 1025, b"{" + b" " * 60000 + b"}",
           b'{"type": "pose", "id": "ghost", "seq": 1, "x": 0, "y": 0, "heading": 0}',
           b'{"type": "cmd", "id": "ghost", "seq": 1, "v": 1, "w": 0}']
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as raw:
        for data in bad:
            raw.sendto(data, address)
    return len(bad)


@pytest.mark.slow
def test_five_robots_arrive_through_latency_and_loss_while_garbage_is_dropped(pair_factory):
    pair = pair_factory(latency_ms=100, loss=0.1, noise=0.01)
    status = wait_until(lambda: (s := pair.status()) and min(r["commands"] for r in s["robots"].values()) > 5
                        and s, START_TIMEOUT, "the emulated robots' first commands")
    # garbage at RobPath's socket and at every emulated robot's socket, in the middle of the run
    sent = fire_garbage(("127.0.0.1", pair.robpath_port))
    for robot in status["robots"].values():
        fire_garbage((robot["host"], robot["port"]))
    result = wait_until(lambda: (r := pair.result()) and r["done"] and r, RUN_TIMEOUT, "the run's end",
                        step=0.1)
    pair.robpath.wait(timeout=30)
    assert pair.robpath.returncode == 0, pair.errors()
    metrics = result["metrics"]
    assert result["all_arrived"], metrics["per_robot"]
    assert metrics["collisions"] == {"robot_obstacle": 0, "robot_robot": 0}
    stats = result["stats"]
    # the link is signed: everything unsigned is refused before it is read, oversized datagrams before that
    assert stats["dropped_oversized"] == 2
    assert stats["dropped_bad_mac"] == sent - 2
    assert stats["dropped_unknown_id"] == stats["dropped_malformed"] == 0
    # after the end every robot stands still (stop commands or, failing them, the watchdog)
    truth = wait_until(lambda: (s := pair.status()) and all(r["v"] == 0 and r["w"] == 0
                                                             for r in s["robots"].values()) and s,
                       WATCHDOG + 10, "every robot to stand still after the end")
    assert pair.emulator.poll() is None, pair.errors()       # the emulator survived everything
    assert truth["robot_contacts"] == 0 and truth["min_robot_clearance"] > 0
    assert truth["min_obstacle_clearance"] > 0
    five = len(truth["robots"])
    assert truth["stats"]["dropped_oversized"] == 2 * five
    assert truth["stats"]["dropped_bad_mac"] == (sent - 2) * five
    assert 0 < truth["lost_in"] and 0 < truth["lost_out"]           # the emulated network did lose datagrams


@pytest.mark.slow
def test_killing_robpath_stops_every_robot_within_the_watchdog(pair_factory):
    pair = pair_factory(latency_ms=50, loss=0.0, noise=0.0)
    wait_until(lambda: (s := pair.status()) and all(r["v"] > 0.2 for r in s["robots"].values()),
               START_TIMEOUT, "every emulated robot to be driving")
    os.kill(pair.robpath.pid, signal.SIGKILL)
    pair.robpath.wait(timeout=30)
    killed_at = _monotonic()
    status = wait_until(lambda: (s := pair.status()) and s["time"] > killed_at
                        and all(r["v"] == 0 and r["w"] == 0 for r in s["robots"].values()) and s,
                        WATCHDOG + 10, "every robot to stop after RobPath was killed")
    margin = 2 * status["physics_dt"] + 0.05           # detection on the physics step, and status timing
    for rid, robot in status["robots"].items():
        # it stopped by itself, counted from the last command it received, within the watchdog time
        assert robot["watchdog_stop_at"] is not None, rid
        assert robot["watchdog_delay"] <= WATCHDOG + margin, (rid, robot)
        assert robot["watchdog_stop_at"] <= killed_at + status["latency"] + WATCHDOG + margin, (rid, robot)
    assert pair.emulator.poll() is None, pair.errors()


def _monotonic() -> float:
    import time
    return time.monotonic()
