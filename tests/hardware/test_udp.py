"""The UDP protocol in one process: strict decoding, the link's counters and address learning, the emulator's
garbage handling and watchdog, all over 127.0.0.1 with system-chosen ports."""

from __future__ import annotations

import json
import math
import socket
import threading

import pytest
from helpers import five_robots, wait_until
from hypothesis import given, settings
from hypothesis import strategies as st

from robpath.errors import HardwareError
from robpath.hardware import wire
from robpath.hardware.emulator import Emulator
from robpath.hardware.udp import UdpLink
from robpath.model.placement import expand_robots


def pose(rid="r1", seq=1, x=1.0, y=2.0, heading=90.0, **extra) -> bytes:
    return json.dumps({"type": "pose", "id": rid, "seq": seq, "x": x, "y": y, "heading": heading,
                       **extra}).encode()


@given(st.binary(max_size=1100))
@settings(max_examples=300, deadline=None)
def test_decoding_any_bytes_never_raises(data):
    for kind in ("pose", "cmd"):
        assert isinstance(wire.decode(data, kind), (wire.Message, str))


def test_decoding_is_strict_and_encoding_round_trips():
    assert wire.decode(pose(extra_field=[1]), "pose") == wire.Message("pose", "r1", 1, (1.0, 2.0, 90.0))
    assert wire.decode(wire.encode("cmd", "r2", 7, (0.5, -30.0)), "cmd") == wire.Message("cmd", "r2", 7,
                                                                                         (0.5, -30.0))
    for bad in (pose(x="1"), pose(x=True), pose(seq=-1), pose(seq=1.0), pose(seq=2 ** 60), pose(rid=""),
                pose(rid="x" * 65), pose(heading=None), pose().replace(b"90.0", b"NaN"), pose(type="cmd"),
                b"[" * 1000):
        assert wire.decode(bad, "pose") == wire.MALFORMED, bad
    assert wire.decode(b" " * 1025, "pose") == wire.OVERSIZED


@pytest.fixture
def link():
    with UdpLink(["r1", "r2"], ("127.0.0.1", 0), restart_after=0.3) as udp:
        yield udp


@pytest.fixture
def robot():
    """A raw socket playing one robot."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as raw:
        raw.bind(("127.0.0.1", 0))
        raw.settimeout(10.0)
        yield raw


def test_link_learns_the_address_and_counts_every_refusal(link, robot):
    assert link.address[0] == "127.0.0.1" and link.address[1] > 0
    link.send({"r1": (1.0, 10.0)})                       # no address yet: nothing is sent
    assert link.stats.sent == 0
    for data in (pose(seq=5), pose(seq=5), pose(seq=4), b"{bad", b"x" * 5000, pose(rid="ghost"),
                 pose(seq=6, x=float("inf")), json.dumps({"type": "pose"}).encode()):
        robot.sendto(data, link.address)
    wait_until(lambda: (link.poll(0.05), link.stats.received == 8)[1], 10, "eight datagrams")
    stats = link.stats
    assert (stats.dropped_stale_seq, stats.dropped_malformed, stats.dropped_oversized,
            stats.dropped_unknown_id) == (2, 3, 1, 1)
    assert link.poses()["r1"][:3] == (1.0, 2.0, 90.0) and "r2" not in link.poses()
    link.send({"r1": (0.25, -45.0), "r2": (1.0, 0.0), "ghost": (1.0, 0.0)})
    assert link.stats.sent == 1 and link.reachable() == {"r1"}
    message = wire.decode(robot.recvfrom(2048)[0], "cmd")
    assert (message.id, message.seq, message.values) == ("r1", 1, (0.25, -45.0))
    link.stop_all()
    seqs = [wire.decode(robot.recvfrom(2048)[0], "cmd") for _ in range(3)]
    assert [m.values for m in seqs] == [(0.0, 0.0)] * 3 and [m.seq for m in seqs] == [2, 3, 4]


def test_a_silent_robot_may_restart_its_sequence(link, robot):
    robot.sendto(pose(seq=100), link.address)
    wait_until(lambda: "r1" in link.poses(), 10, "the first pose")
    stamp = link.poses()["r1"].stamp
    # silence for longer than restart_after (0.3 s), measured on the link's own clock, then seq 1 is accepted
    wait_until(lambda: link.clock() - stamp > 0.35, 5, "the restart window")
    robot.sendto(pose(seq=1, x=7.0), link.address)
    wait_until(lambda: link.poses()["r1"].x == 7.0, 10, "the restarted robot's pose")
    assert link.stats.dropped_stale_seq == 0


def test_a_configured_address_gets_commands_before_any_pose(robot):
    with UdpLink(["r1"], ("127.0.0.1", 0), addresses={"r1": robot.getsockname()}) as udp:
        udp.send({"r1": (0.1, 0.0)})
        assert wire.decode(robot.recvfrom(2048)[0], "cmd").values == (0.1, 0.0)


def test_unreachable_peers_and_closed_links_do_not_crash():
    with UdpLink(["r1"], ("127.0.0.1", 0), addresses={"r1": ("127.0.0.1", 9)}) as udp:
        for _ in range(5):                # ICMP "port unreachable" comes back as errors on later calls
            udp.send({"r1": (1.0, 0.0)})
            udp.poll(0.01)
    with pytest.raises(HardwareError, match="connect"):
        UdpLink(["r1"]).poses()
    with UdpLink(["r1"], ("127.0.0.1", 0)) as first:
        with pytest.raises(HardwareError, match="hardware.bind"):
            UdpLink(["r1"], first.address).connect()


class RunningEmulator:
    """An Emulator running on a thread of this process against ``link``."""

    def __init__(self, target, **options):
        self.emulator = Emulator(expand_robots(five_robots()), target, **options)
        self.emulator.open()
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self.emulator.run, kwargs={"should_stop": self.stop.is_set})
        self.thread.start()

    def close(self):
        self.stop.set()
        self.thread.join(30)
        self.emulator.close()


@pytest.fixture
def emulated(link):
    runs = []

    def start(**options):
        runs.append(RunningEmulator(link.address, **options))
        return runs[-1].emulator
    yield start
    for run in runs:
        run.close()


def test_emulator_obeys_commands_and_stops_on_its_watchdog(emulated):
    with UdpLink([f"r{k}" for k in range(1, 6)], ("127.0.0.1", 0)) as five:
        run = RunningEmulator(five.address, watchdog=0.3, pose_rate=50)
        try:
            emulator = run.emulator
            wait_until(lambda: len(five.poses()) == 5, 20, "all five robots' poses")
            assert five.poses()["r3"][:3] == (1.5, 3.0, 0.0)
            five.send({"r3": (0.5, 30.0)})
            wait_until(lambda: emulator.v[2] == 0.5, 10, "r3 to take the command")
            assert emulator.w[2] == pytest.approx(math.radians(30))
            wait_until(lambda: emulator.v[2] == 0.0, 10, "r3's watchdog stop")
            assert 0.3 <= emulator.watchdog_delay[2] <= 0.3 + 2 * emulator.physics_dt
            assert emulator.heading[2] > 0 and emulator.pos[2, 0] > 1.5
            five.send({"r1": (50.0, 1e4)})                 # beyond the robot's limits: clamped
            wait_until(lambda: emulator.v[0] > 0, 10, "r1 to take the command")
            assert emulator.v[0] == 1.0 and emulator.w[0] == pytest.approx(math.radians(120))
        finally:
            run.close()


def test_emulator_survives_and_counts_garbage(link, emulated):
    emulator = emulated()
    targets = list(emulator.addresses().values())
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as raw:
        for address in targets:
            for data in (b"\x00\xff", b"{" * 1000, b"y" * 2000,
                         wire.encode("cmd", "r1", 10 ** 9, (1.0, 0.0)),    # a stranger's well-formed command
                         b'{"type": "cmd", "id": "r1", "seq": 1, "v": NaN, "w": 0}'):
                raw.sendto(data, address)
    for address in targets:                               # well-formed, from RobPath's own socket
        for data in (wire.encode("cmd", "ghost", 1, (1.0, 0.0)), wire.encode("cmd", "r2", 1, (1.0, 0.0))):
            link.sock.sendto(data, address)
    wait_until(lambda: emulator.stats.received == 7 * 5, 20, "every datagram to be read")
    stats = emulator.stats
    assert (stats.dropped_malformed, stats.dropped_oversized, stats.dropped_wrong_sender,
            stats.dropped_unknown_id) == (15, 5, 5, 9)
    assert emulator.commands_applied[1] == 1          # the one real command for r2 reached r2
    assert emulator.v[1] == 1.0
    assert emulator.status()["robots"]["r1"]["commands"] == 0
