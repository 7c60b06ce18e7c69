"""The generated attacks of datagrams.py against a signed link driving five robots on 127.0.0.1: every one is
counted where it must be, the robot is stopped or untouched, and the run goes on."""

from __future__ import annotations

import select
import socket
import time

import numpy as np
from datagrams import KEY, attacks

from robpath.engine.simulation import Simulation
from robpath.hardware import wire
from robpath.hardware.realmode import RealRun
from robpath.hardware.udp import UdpLink
from robpath.model import CircleObstacle, RobotSpec, Scenario, SimParams, Target, World
from robpath.model.hardware import HardwareConfig


def five_robots() -> Scenario:
    robots = tuple(RobotSpec(id=f"r{k}", position=(1.5, float(k)), heading=0.0, target=f"t{k}") for k in range(1, 6))
    targets = tuple(Target(id=f"t{k}", position=(6.5, float(k)), radius=0.4) for k in range(1, 6))
    return Scenario(world=World(8.0, 6.0, True), obstacles=(CircleObstacle(id="p", center=(4.0, 3.0), radius=0.3),),
                    robots=robots, targets=targets, sim=SimParams(dt=0.05, max_steps=100, seed=0),
                    hardware={"bind": "127.0.0.1:0", "key": KEY.decode()})


def until(condition, timeout=10.0):
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        select.select([], [], [], 0.01)


def test_every_attack_lands_where_it_must_and_the_robots_keep_being_driven():
    scenario = five_robots()
    config = HardwareConfig.from_mapping(scenario.hardware)
    sim = Simulation(scenario)
    sockets = {rid: socket.socket(socket.AF_INET, socket.SOCK_DGRAM) for rid in sim.ids}
    stranger = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        for sock in [*sockets.values(), stranger]:
            sock.bind(("127.0.0.1", 0))
        with UdpLink(sim.ids, ("127.0.0.1", 0), key=config.link_key()) as link:
            run = RealRun(sim, link, config, clock=link.clock)
            seq = 1
            start = {rid: tuple(p) for rid, p in zip(sim.ids, sim.pos)}

            def pose(rid, x, y, s):
                return wire.encode("pose", rid, s, (x, y, 0.0), KEY)

            def send_all():
                nonlocal seq
                seq += 1
                for rid, (x, y) in start.items():
                    sockets[rid].sendto(pose(rid, x, y, seq), link.address)
            captured = pose("r2", *start["r2"], 1)
            sockets["r2"].sendto(captured, link.address)
            send_all()
            until(lambda: len(link.poses()) == 5)
            run.tick()
            assert run.state_names() == ["connected"] * 5
            for name, sender, data, counter, implausible in attacks("r2", seq + 1, captured):
                before = link.stats.as_dict()
                received = link.stats.received
                (sockets["r2"] if sender == "robot" else stranger).sendto(data, link.address)
                until(lambda: (link.poll(0.01), link.stats.received > received)[1])
                after = link.stats.as_dict()
                changed = {k for k in after if after[k] != before[k]} - {"received"}
                assert changed == ({counter} if counter else set()), name
                run.tick()
                assert (run.state_names()[1] == "implausible") == implausible, name
                if not implausible:
                    assert tuple(sim.pos[1]) == start["r2"], name            # r2 was never moved by it
            assert run.commands[1].tolist() == [0.0, 0.0] and not sim.enabled[1]
            send_all()                                                     # the others keep being driven
            total = 1 + 5 + len(attacks("r2", 0, b"")) + 5
            until(lambda: (link.poll(0.01), link.stats.received == total)[1])
            run.tick()
            assert run.state_names() == ["connected", "implausible", "connected", "connected", "connected"]
            # driven: each gets a command that moves or turns it (a robot facing away turns in place first)
            assert np.all(np.abs(run.commands[[0, 2, 3, 4]]).sum(axis=1) > 0)
    finally:
        for sock in [*sockets.values(), stranger]:
            sock.close()
