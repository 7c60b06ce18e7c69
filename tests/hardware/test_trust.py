"""Who the robots and RobPath believe: the attacks of an attacker on the same network, replayed on 127.0.0.1
against the signed link (spoofed commands and poses, replays, absurd coordinates, garbage), every one refused
with the robots stopped or untouched; and the trust keys of the hardware section."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import threading

import numpy as np
import pytest
from helpers import KEY, REPO, five_robots, wait_until

from robpath.engine.simulation import Simulation
from robpath.errors import HardwareError, ScenarioError
from robpath.hardware import wire
from robpath.hardware.emulator import Emulator
from robpath.hardware.realmode import LinkState, RealRun
from robpath.hardware.udp import UdpLink
from robpath.model.hardware import HardwareConfig
from robpath.model.placement import expand_robots

SECRET = KEY.encode()
IDS = ["r1", "r2", "r3", "r4", "r5"]


def raw_socket() -> socket.socket:
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.settimeout(10.0)
    return sock


def signed_pose(rid, seq, x, y, heading=0.0, key=SECRET) -> bytes:
    return wire.encode("pose", rid, seq, (x, y, heading), key)


# ------------------------------------------------------------------ the wire format
def test_signed_datagrams_round_trip_and_any_change_is_refused():
    data = wire.encode("cmd", "r1", 7, (0.5, -30.0), SECRET)
    assert data[64:65] == b" " and wire.decode(data, "cmd", SECRET) == wire.Message("cmd", "r1", 7, (0.5, -30.0))
    body = data[65:]
    assert wire.decode(body, "cmd", SECRET) == wire.BAD_MAC                     # unsigned
    assert wire.decode(wire.encode("cmd", "r1", 7, (0.5, -30.0), b"another key 0123"), "cmd", SECRET) \
        == wire.BAD_MAC
    for k in range(len(data)):                                                   # every single-byte change
        changed = data[:k] + bytes([data[k] ^ 0x01]) + data[k + 1:]
        assert wire.decode(changed, "cmd", SECRET) in (wire.BAD_MAC, wire.MALFORMED), k
    assert wire.decode(data.replace(b'"seq":7', b'"seq":9'), "cmd", SECRET) == wire.BAD_MAC
    # a signed but malformed body is still refused as malformed
    assert wire.decode(wire.sign(SECRET, b"[1]") + b" [1]", "cmd", SECRET) == wire.MALFORMED
    assert wire.decode(wire.sign(SECRET, b"x" * 2000) + b" " + b"x" * 2000, "cmd", SECRET) == wire.OVERSIZED


def test_a_signed_sequence_never_restarts():
    seqs = wire.SequenceFilter(None)
    assert seqs.accept("r1", 5, 0.0) and not seqs.accept("r1", 5, 1e9) and not seqs.accept("r1", 1, 1e9)
    assert wire.first_seq() > 1.7e15 and wire.first_seq() <= wire.MAX_SEQ


# ------------------------------------------------------------------ RobPath's side
@pytest.fixture
def link():
    with UdpLink(IDS, ("127.0.0.1", 0), key=SECRET) as udp:
        yield udp


def test_spoofed_and_replayed_poses_are_refused_and_commands_stay_with_the_robot(link):
    with raw_socket() as robot, raw_socket() as attacker:
        robot.sendto(signed_pose("r2", 10, 1.5, 2.0), link.address)
        wait_until(lambda: "r2" in link.poses(), 10, "r2's first pose")
        captured = signed_pose("r2", 11, 1.6, 2.0)
        robot.sendto(captured, link.address)
        attacks = [
            wire.encode("pose", "r2", 10 ** 12, (6.5, 2.0, 0.0)),              # unsigned, at r2's target
            signed_pose("r2", 12, 6.5, 2.0, key=b"a guessed key 0123456"),    # signed with another key
            captured,                                                           # a replay, from elsewhere
            signed_pose("r2", 10 ** 12, 6.5, 2.0),                             # signed, but not from r2
        ]
        for data in attacks:
            attacker.sendto(data, link.address)
        robot.sendto(captured, link.address)                                   # a replay from r2's address
        wait_until(lambda: (link.poll(0.05), link.stats.received == 7)[1], 10, "seven datagrams")
        stats = link.stats
        assert (stats.dropped_bad_mac, stats.dropped_wrong_sender, stats.dropped_stale_seq) == (2, 2, 1)
        assert link.poses()["r2"][:2] == (1.6, 2.0)                             # the robot's own last pose
        assert link.pinned("r2") == robot.getsockname()
        link.send({"r2": (0.3, 10.0)})
        message = wire.decode(robot.recvfrom(2048)[0], "cmd", SECRET)
        assert message.values == (0.3, 10.0) and message.seq > 1.7e15          # signed, above any earlier run
        attacker.settimeout(0.2)
        with pytest.raises(socket.timeout):                                     # nothing went to the attacker
            attacker.recvfrom(2048)


def test_a_configured_address_is_the_only_one_believed():
    with raw_socket() as robot, raw_socket() as attacker:
        with UdpLink(["r1"], ("127.0.0.1", 0), addresses={"r1": ("localhost", robot.getsockname()[1])},
                     key=SECRET) as udp:
            attacker.sendto(signed_pose("r1", 5, 1.0, 1.0), udp.address)      # first, but a stranger
            robot.sendto(signed_pose("r1", 1, 2.0, 2.0), udp.address)
            wait_until(lambda: "r1" in udp.poses() and udp.stats.received == 2, 10, "both poses")
            assert udp.poses()["r1"][:2] == (2.0, 2.0) and udp.stats.dropped_wrong_sender == 1


class Fleet:
    """Five raw sockets playing the five robots, sending signed poses to a link."""

    def __init__(self, address):
        self.address = address
        self.sockets = {rid: raw_socket() for rid in IDS}
        self.seq = 0

    def send(self, poses: dict) -> None:
        self.seq += 1
        for rid, (x, y) in poses.items():
            self.sockets[rid].sendto(signed_pose(rid, self.seq, x, y), self.address)

    def close(self):
        for sock in self.sockets.values():
            sock.close()


@pytest.mark.parametrize("x, y, why", [(1e155, 2.0, "outside the world"), (1e308, -1e308, "outside the world"),
                                       (7.9, 2.0, "jump of")])
def test_an_absurd_pose_stops_its_robot_and_is_never_believed(link, x, y, why):
    scenario = five_robots()
    sim = Simulation(scenario)
    config = HardwareConfig.from_mapping(scenario.hardware)
    run = RealRun(sim, link, config, clock=link.clock)
    fleet = Fleet(link.address)
    try:
        start = {rid: tuple(p) for rid, p in zip(sim.ids, sim.pos)}
        fleet.send(start)
        wait_until(lambda: len(link.poses()) == 5, 10, "five poses")
        run.tick()
        assert run.state_names() == ["connected"] * 5
        fleet.send({**start, "r2": (x, y)})
        wait_until(lambda: all(p.x == start[r][0] or r == "r2" for r, p in link.poses().items())
                   and link.poses()["r2"].x == x, 10, "the absurd pose")
        run.tick()                                    # before: an overflow in the KD-tree ended the run
        assert run.state[1] == LinkState.IMPLAUSIBLE and why in run.rejected["r2"]
        assert run.commands[1].tolist() == [0.0, 0.0] and not sim.enabled[1]
        assert np.all(np.isfinite(sim.pos)) and sim.pos[1].tolist() == list(start["r2"])
        fleet.send(start)                             # back where it was: still not believed in this run
        wait_until(lambda: link.poses()["r2"].x == start["r2"][0], 10, "r2's next pose")
        run.tick()
        assert run.state_names()[1] == "implausible" and run.commands[1].tolist() == [0.0, 0.0]
        assert run.state_names().count("connected") == 4 and run.commands[0, 0] > 0
    finally:
        fleet.close()


def test_a_fast_but_possible_pose_and_a_pose_just_outside_are_believed(link):
    scenario = five_robots()
    sim = Simulation(scenario)
    run = RealRun(sim, link, HardwareConfig.from_mapping(scenario.hardware), clock=link.clock)
    fleet = Fleet(link.address)
    try:
        fleet.send({"r1": (-0.5, 1.0)})               # half a metre outside the world: within the margin
        wait_until(lambda: "r1" in link.poses(), 10, "r1's pose")
        run.tick()
        fleet.send({"r1": (-0.3, 1.0)})               # 0.2 m at once: within the measurement slack
        wait_until(lambda: link.poses()["r1"].x == -0.3, 10, "r1's next pose")
        run.tick()
        assert run.state_names()[0] == "connected" and run.rejected == {}
    finally:
        fleet.close()


# ------------------------------------------------------------------ the robots' side (the emulator)
class RunningEmulator:
    def __init__(self, target, key):
        self.emulator = Emulator(expand_robots(five_robots()), target, key=key, pose_rate=50)
        self.emulator.open()
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self.emulator.run, kwargs={"should_stop": self.stop.is_set})
        self.thread.start()

    def close(self):
        self.stop.set()
        self.thread.join(30)
        self.emulator.close()


def test_the_emulated_robots_obey_only_robpath_and_only_signed_fresh_commands(link):
    running = RunningEmulator(link.address, SECRET)
    emulator = running.emulator
    try:
        wait_until(lambda: len(link.poses()) == 5, 20, "the five signed poses")
        assert link.stats.dropped == 0
        r1 = emulator.addresses()["r1"]
        link.send({"r1": (0.2, 0.0)})
        wait_until(lambda: emulator.v[0] == 0.2, 10, "r1 to obey RobPath")
        before = emulator.stats.received
        with raw_socket() as attacker:
            # the attack: one command with a large seq from an unrelated port, then the same signed
            attacker.sendto(wire.encode("cmd", "r1", 10 ** 15, (-0.08, -120.0)), r1)
            attacker.sendto(wire.encode("cmd", "r1", 10 ** 15 + 1, (-0.08, -120.0), SECRET), r1)
        captured = wire.encode("cmd", "r1", 1, (-0.08, -120.0), SECRET)            # an old, low seq
        link.sock.sendto(captured, r1)
        wait_until(lambda: emulator.stats.received == before + 3, 10, "the three attacks")
        stats = emulator.stats
        assert (stats.dropped_bad_mac, stats.dropped_wrong_sender, stats.dropped_stale_seq) == (1, 1, 1)
        assert emulator.v[0] == 0.2 and emulator.w[0] == 0.0                      # untouched
        link.send({"r1": (0.3, 0.0)})                                              # RobPath is still obeyed
        wait_until(lambda: emulator.v[0] == 0.3, 10, "r1 to obey RobPath again")
    finally:
        running.close()


def test_an_unsigned_emulator_and_a_signed_link_do_not_talk(link):
    running = RunningEmulator(link.address, None)
    try:
        wait_until(lambda: (link.poll(0.05), link.stats.dropped_bad_mac >= 5)[1], 20, "the unsigned poses refused")
        assert link.poses() == {}
    finally:
        running.close()


# ------------------------------------------------------------------ the hardware section's trust keys
def test_trust_keys_are_checked(tmp_path):
    (tmp_path / "fleet.key").write_text("  0123456789abcdef0123  \n")
    config = HardwareConfig.from_mapping({"key_file": "fleet.key"}, base=tmp_path)
    assert config.link_key() == b"0123456789abcdef0123" and "0123" not in repr(config)
    assert HardwareConfig.from_mapping({"key": "x" * 16}).link_key() == b"x" * 16
    assert HardwareConfig.from_mapping({"insecure": True}).link_key() is None
    with pytest.raises(HardwareError, match="key_file"):
        HardwareConfig.from_mapping({"key_file": "fleet.key"}).link_key()          # folder unknown
    with pytest.raises(HardwareError, match="needs a shared key.*insecure: true"):
        HardwareConfig.from_mapping({}).link_key()
    (tmp_path / "short.key").write_text("abc")
    (tmp_path / "big.key").write_bytes(b"k" * 5000)
    for mapping, path, words in [
            ({"key": "short"}, "hardware.key", "at least 16"),
            ({"key": 12345678901234567890}, "hardware.key", "as a string"),
            ({"key_file": ""}, "hardware.key_file", "file name"),
            ({"key_file": "missing.key"}, "hardware.key_file", "cannot read"),
            ({"key_file": "short.key"}, "hardware.key_file", "at least 16"),
            ({"key_file": "big.key"}, "hardware.key_file", "larger than"),
            ({"key": "x" * 16, "key_file": "fleet.key"}, "hardware.key", "not both"),
            ({"key": "x" * 16, "insecure": True}, "hardware.insecure", "remove one"),
            ({"insecure": "yes"}, "hardware.insecure", "true or false"),
            ({"link": "rosbridge", "key": "x" * 16}, "hardware.key", "UDP link only"),
            ({"kye": "x" * 16}, "hardware.kye", "did you mean 'key'")]:
        with pytest.raises(ScenarioError, match=words) as caught:
            HardwareConfig.from_mapping(mapping, base=tmp_path)
        assert caught.value.path == path


def scenario_file(tmp_path, hardware: dict):
    from robpath.io import save_scenario

    path = tmp_path / "one.yaml"
    scenario = five_robots()
    save_scenario(scenario.with_(robots=scenario.robots[:1], hardware=hardware), path)
    return path


def robpath_real(path, *extra, timeout=60):
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    return subprocess.run([sys.executable, "-m", "robpath", "real", str(path), *extra], capture_output=True,
                          text=True, timeout=timeout, env=env)


def test_robpath_real_refuses_a_link_without_key_and_warns_when_insecure(tmp_path):
    done = robpath_real(scenario_file(tmp_path, {"bind": "127.0.0.1:0"}))
    assert done.returncode == 2 and "needs a shared key" in done.stderr and "Traceback" not in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
    done = robpath_real(scenario_file(tmp_path, {"bind": "127.0.0.1:0", "key_file": "nowhere.key"}))
    assert done.returncode == 2 and "hardware.key_file" in done.stderr and "cannot read" in done.stderr


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@pytest.mark.parametrize("insecure", [False, True])
def test_robpath_real_survives_an_absurd_pose_and_stops_that_robot(tmp_path, insecure):
    port = free_port()
    (tmp_path / "one.key").write_text(KEY)
    trust = {"insecure": True} if insecure else {"key_file": "one.key"}
    path = scenario_file(tmp_path, {"bind": f"127.0.0.1:{port}", "watchdog": 0.5, **trust})
    key = None if insecure else SECRET
    proc = subprocess.Popen([sys.executable, "-m", "robpath", "real", str(path), "--json", "--steps", "30"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONPATH": str(REPO)})
    with raw_socket() as robot:
        robot.settimeout(0.05)
        seq = 0

        def heard():                          # send a pose until RobPath answers with a command
            nonlocal seq
            seq += 1
            robot.sendto(wire.encode("pose", "r1", seq, (1.5, 1.0, 0.0), key), ("127.0.0.1", port))
            try:
                return robot.recvfrom(2048)
            except socket.timeout:
                return proc.poll() is not None
        wait_until(heard, 60, "RobPath's first command")
        seq += 1
        robot.sendto(wire.encode("pose", "r1", seq, (1e155, 1.0, 0.0), key), ("127.0.0.1", port))
        out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    report = json.loads(out)
    assert report["robot_state"] == {"r1": "implausible"} and "outside the world" in report["rejected_poses"]["r1"]
    assert "stopped and not believed" in err and "Traceback" not in err
    assert ("WARNING: hardware.insecure" in err) == insecure


def reference_robot(key: bytes, robpath) -> dict:
    """The functions of the reference robot in docs/hardware.md, with its KEY and ROBPATH replaced."""
    text = (REPO / "docs" / "hardware.md").read_text()
    code = text.split("<!-- reference robot: begin -->")[1].split("<!-- reference robot: end -->")[0]
    code = code.strip().removeprefix("```python").removesuffix("```")
    namespace: dict = {"__name__": "reference_robot"}
    exec(compile(code, "docs/hardware.md", "exec"), namespace)
    namespace.update(KEY=key, ROBPATH=robpath)
    return namespace


def test_the_reference_robot_in_the_docs_speaks_the_protocol(link):
    import hashlib
    import hmac

    robot = reference_robot(SECRET, tuple(link.address))
    for key in (b"k" * 16, b"k" * 64, b"k" * 100):          # its hand-made HMAC is the standard one
        robot["KEY"] = key
        assert robot["mac"](b"body") == hmac.new(key, b"body", hashlib.sha256).hexdigest().encode()
    robot["KEY"] = SECRET
    with raw_socket() as sock:
        sock.sendto(robot["pack"]({"type": "pose", "id": "r1", "seq": 3, "x": 1.0, "y": 2.0, "heading": 5.0}),
                    link.address)
        wait_until(lambda: "r1" in link.poses(), 10, "the reference robot's pose")
        link.send({"r1": (0.25, -10.0)})
        data, sender = sock.recvfrom(2048)
    command = robot["unpack"](data, sender)
    assert (command["v"], command["w"]) == (0.25, -10.0)
    assert robot["unpack"](data, ("127.0.0.1", 1)) is None                     # not from RobPath
    assert robot["unpack"](data[:70] + b" " + data[71:], sender) is None        # altered
    assert robot["unpack"](data[65:], sender) is None                           # unsigned
    robot["ROBOT_ID"] = "r2"
    assert robot["unpack"](data, sender) is None                                # for another robot
