"""Real-robot mode: measured poses in, the engine's commands out, one tick at a time.

Each tick reads the link's poses, marks robots whose pose is older than ``pose_timeout`` as lost (the engine
keeps them as static obstacles at their last pose), lets the Simulation observe and plan, and sends the commands;
lost and arrived robots are sent v = w = 0. A pose that cannot be true (outside the world by more than a margin,
or a jump faster than the robot can move) is never believed: its robot is marked implausible, treated as lost
and stopped for the rest of the run, since whatever reports it (a broken localisation, someone else on the
network) cannot be steered by. ``RealRun.tick`` suits a GUI timer; ``run_real`` is the headless loop.
"""

from __future__ import annotations

import math
import sys
import time
from collections import deque
from dataclasses import dataclass
from enum import IntEnum
from typing import Callable

import numpy as np

from robpath.engine.simulation import Event, Simulation
from robpath.errors import HardwareError
from robpath.hardware.link import LinkStats, RobotLink
from robpath.model.hardware import HardwareConfig
from robpath.model.scenario import Scenario

WAIT_FOR_ROBOTS = 10.0     # [s] run_real waits this long at most for every robot's first pose
WORLD_MARGIN = 1.0         # [m] a pose farther outside the world than this plus WORLD_MARGIN_FRACTION is implausible
WORLD_MARGIN_FRACTION = 0.1  # of the world's larger side
SPEED_SLACK = 1.5          # a robot may seem to move this many times its max_speed between two poses (jitter) ...
JUMP_SLACK = 0.3           # [m] ... plus this much (measurement noise)


class LinkState(IntEnum):
    """Connection state of one robot, as stored in ``RealRun.state``."""

    NEVER_SEEN = 0     # no pose has arrived yet
    CONNECTED = 1      # its latest pose is younger than pose_timeout
    LOST = 2           # it was seen, but its latest pose is older than pose_timeout
    IMPLAUSIBLE = 3    # it sent a pose that cannot be true: stopped and never believed again in this run


STATE_NAMES = ("never-seen", "connected", "lost", "implausible")    # indexed by LinkState


def make_link(config: HardwareConfig, robot_ids, clock: Callable[[], float] = time.monotonic) -> RobotLink:
    """The link the configuration asks for (not yet connected)."""
    if config.link == "rosbridge":
        from robpath.hardware.rosbridge import RosbridgeLink
        return RosbridgeLink.from_config(config, robot_ids, clock=clock)
    from robpath.hardware.udp import UdpLink
    return UdpLink.from_config(config, robot_ids, clock=clock)


class RealRun:
    """Drives ``sim`` from the robots behind ``link``.

    state : (N,) int8 LinkState per robot, in ``sim.ids`` order (``state_names()`` for text); commands :
    (N, 2) the last (v [m/s], w [deg/s]) sent; ticks : ticks done; rejected : {robot_id: why its pose was not
    believed}. ``clock`` must be the clock of the link's pose stamps [s].
    """

    def __init__(self, sim: Simulation, link: RobotLink, config: HardwareConfig,
                 clock: Callable[[], float] = time.monotonic):
        config.check_robots(sim.ids)
        self.sim = sim
        self.link = link
        self.config = config
        self.clock = clock
        self.state = np.full(sim.n_robots, LinkState.NEVER_SEEN, np.int8)
        self.commands = np.zeros((sim.n_robots, 2))
        self.ticks = 0
        self.period = 1.0 / config.command_rate(sim.dt)     # [s]
        # the commands of the last round trip, oldest first: (time sent [s], v (N,) [m/s], w (N,) [rad/s])
        self._in_flight: deque = deque()
        self.rejected: dict[str, str] = {}
        # the last believed pose of each robot: x, y [m], stamp [s] (NaN before the first)
        self._believed = np.full((sim.n_robots, 3), np.nan)
        self._placed = np.zeros(sim.n_robots, bool)          # robots whose first pose the engine has taken
        world = sim.scenario.world
        margin = WORLD_MARGIN + WORLD_MARGIN_FRACTION * max(world.width, world.height)
        self._bounds = (-margin, -margin, world.width + margin, world.height + margin)

    @property
    def lost(self) -> np.ndarray:
        """(N,) bool: robots that take no command now (never seen or stale)."""
        return self.state != LinkState.CONNECTED

    def state_names(self) -> list[str]:
        return [STATE_NAMES[s] for s in self.state]

    def all_seen(self) -> bool:
        return bool(np.all(self.state != LinkState.NEVER_SEEN))

    def read_poses(self) -> tuple[np.ndarray, np.ndarray]:
        """Update ``state`` from the link's poses; returns pos (N, 2) [m] and heading (N,) [rad], the engine's own
        values where a robot has no fresh pose."""
        sim = self.sim
        poses = self.link.poses()
        now = self.clock()
        pos = sim.pos.copy()
        heading = sim.heading.copy()
        for i, rid in enumerate(sim.ids):       # the link speaks dicts by id; this is the edge to arrays
            pose = poses.get(rid)
            if pose is None or self.state[i] == LinkState.IMPLAUSIBLE:
                continue
            if pose.stamp != self._believed[i, 2]:
                why = self._implausible(i, pose)
                if why:
                    self.state[i] = LinkState.IMPLAUSIBLE
                    self.rejected[rid] = why
                    continue
                self._believed[i] = (pose.x, pose.y, pose.stamp)
            if now - pose.stamp <= self.config.pose_timeout:
                self.state[i] = LinkState.CONNECTED
                pos[i] = (pose.x, pose.y)
                heading[i] = math.radians(math.fmod(pose.heading_deg, 360.0))
            else:
                self.state[i] = LinkState.LOST
        return pos, heading

    def _implausible(self, i: int, pose) -> str:
        """Why robot i's new pose cannot be true ("" when it can): not finite, outside the world and its
        margin, or farther from the last believed pose than the robot can move in the time between them."""
        x, y = pose.x, pose.y
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(pose.heading_deg)):
            return "a non-finite pose"
        x0, y0, x1, y1 = self._bounds
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            return f"a pose at ({x:.6g}, {y:.6g}) m, outside the world and its margin"
        bx, by, stamp = self._believed[i]
        if math.isfinite(stamp):
            jump = math.hypot(x - bx, y - by)
            reach = SPEED_SLACK * float(self.sim.max_speed[i]) * max(pose.stamp - stamp, 0.0) + JUMP_SLACK
            if jump > reach:
                return (f"a jump of {jump:.3g} m in {max(pose.stamp - stamp, 0.0):.3g} s, more than it can move "
                        f"({reach:.3g} m)")
        return ""

    def predict(self, pos: np.ndarray, heading: np.ndarray, now: float) -> tuple[np.ndarray, np.ndarray]:
        """The poses the robots will have when the next command takes effect: pos (N, 2) [m] and heading (N,)
        [rad] carried forward over the last ``latency`` seconds by the commands sent in that time, each held
        until the next was sent (turn, then move, as in the engine). With latency 0 the poses come back as given.
        """
        if not self._in_flight:
            return pos, heading
        pos, heading = pos.copy(), heading.copy()
        window_start = now - self.config.latency
        sent = list(self._in_flight) + [(now, None, None)]
        for (t0, v, w), (t1, _, _) in zip(sent[:-1], sent[1:]):
            held = min(t1, now) - max(t0, window_start)
            if held <= 0:
                continue
            heading = heading + w * held
            pos += (v * held)[:, None] * np.column_stack([np.cos(heading), np.sin(heading)])
        return pos, heading

    def tick(self) -> list[Event]:
        """One control step: read poses, observe, plan, send. Returns the step's events (arrivals, contacts)."""
        sim = self.sim
        pos, heading = self.read_poses()
        now = self.clock()
        pos, heading = self.predict(pos, heading, now)
        found = ~self._placed & (self.state == LinkState.CONNECTED)     # first poses: where the robots begin
        self._placed |= found
        events = sim.observe(pos, heading, self.lost, found)
        plan = sim.plan()
        speed, omega = plan.speed, plan.omega
        moving = ~self.lost & ~sim.arrived
        v = np.where(moving, speed, 0.0)
        w = np.where(moving, omega, 0.0)
        if self.config.latency > 0:
            while self._in_flight and self._in_flight[0][0] < now - self.config.latency - self.period:
                self._in_flight.popleft()
            self._in_flight.append((now, v, w))
        self.commands[:, 0] = v
        self.commands[:, 1] = np.degrees(w)
        self.link.send({rid: (float(v), float(w)) for rid, (v, w) in zip(sim.ids, self.commands)})
        self.ticks += 1
        return events

    def stop(self) -> None:
        """Command every robot to stand still (v = w = 0)."""
        self.commands[:] = 0.0
        self._in_flight.clear()
        self.link.stop_all()


@dataclass
class RealResult:
    """The outcome of run_real: the simulation (its metrics and arrivals), ticks done, wall time [s], the
    link's counters, whether every robot with a target arrived, each robot's link state, and why the poses of
    the robots marked implausible were not believed."""

    sim: Simulation
    ticks: int
    wall_time: float
    stats: LinkStats
    all_arrived: bool
    state: list[str]
    rejected: dict[str, str]


def run_real(scenario: Scenario, max_steps: int | None = None, *, link: RobotLink | None = None,
             config: HardwareConfig | None = None, technique: str | None = None, seed: int | None = None,
             wait_for_robots: float = WAIT_FOR_ROBOTS, clock: Callable[[], float] = time.monotonic,
             on_tick: Callable[[RealRun], None] | None = None,
             should_stop: Callable[[], bool] | None = None) -> RealResult:
    """Run the scenario on real robots until all arrive, ``max_steps`` ticks (default sim.max_steps) pass or
    ``should_stop()``; always ends by commanding every robot to stop.

    link : an already made (maybe connected) link, else one is made from the config and closed at the end;
    wait_for_robots [s] : how long to wait for every robot's first pose before the first tick (robots still
    unseen then start as lost). Raises HardwareError when no robot at all has been heard from by then.
    """
    config = config or HardwareConfig.from_mapping(scenario.hardware)
    sim = Simulation(scenario, technique=technique, seed=seed)
    steps = scenario.sim.max_steps if max_steps is None else int(max_steps)
    own_link = link is None
    link = make_link(config, sim.ids, clock) if link is None else link
    run = RealRun(sim, link, config, clock)
    start = clock()
    try:
        link.connect()
        deadline = clock() + wait_for_robots
        while True:
            run.read_poses()
            if run.all_seen() or clock() >= deadline or (should_stop is not None and should_stop()):
                break
            link.poll(min(0.05, max(0.0, deadline - clock())))
        if not np.any(run.state == LinkState.CONNECTED):
            raise HardwareError(f"no robot sent a pose within {wait_for_robots:g} s; check that the robots "
                                f"send to this machine's {config.link} address and that their ids match the "
                                f"scenario's ({', '.join(sim.ids[:5])}{', ...' if sim.n_robots > 5 else ''})")
        start = clock()
        next_tick = start
        while run.ticks < steps and not sim.all_arrived:
            if should_stop is not None and should_stop():
                break
            run.tick()
            if on_tick is not None:
                on_tick(run)
            next_tick += run.period
            while (remaining := next_tick - clock()) > 0:
                link.poll(remaining)
            if next_tick < clock() - run.period:      # fell behind (a stall): do not burst to catch up
                next_tick = clock()
        sim.measure()
    finally:
        run.stop()
        if own_link:
            link.close()
    return RealResult(sim, run.ticks, clock() - start, link.stats, sim.all_arrived, run.state_names(),
                      dict(run.rejected))


def cmd_real(args) -> int:
    """``robpath real SCENARIO``: drive the scenario's real robots headless; prints the run's metrics.

    Exit code 0, or 1 with --require-arrival when some robot did not arrive.
    """
    import dataclasses
    import json
    from pathlib import Path

    from robpath.engine.report import metrics_dict
    from robpath.io import load_scenario
    from robpath.model.hardware import INSECURE_WARNING

    scenario = load_scenario(args.scenario)
    config = HardwareConfig.from_mapping(scenario.hardware, base=Path(args.scenario).resolve().parent)
    if config.link == "udp" and config.insecure:
        print(INSECURE_WARNING, file=sys.stderr, flush=True)
    if args.port is not None:
        config = dataclasses.replace(config, bind=(config.bind[0], args.port))
    try:
        result = run_real(scenario, args.steps, config=config)
    except KeyboardInterrupt:
        print("robpath: interrupted; every robot was sent a stop command", file=sys.stderr)
        return 130
    report = metrics_dict(result.sim, str(args.scenario), result.wall_time)
    report["link"] = {"kind": config.link, **result.stats.as_dict()}
    report["robot_state"] = dict(zip(result.sim.ids, result.state))
    report["rejected_poses"] = result.rejected
    for rid, why in result.rejected.items():
        print(f"robpath: robot {rid} was stopped and not believed: it reported {why}", file=sys.stderr)
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(f"{report['arrived']} of {report['robots']} arrived in {result.ticks} ticks "
              f"({result.wall_time:.1f} s); collisions {report['collisions']}; link {report['link']}")
    if getattr(args, "require_arrival", False) and not result.all_arrived:
        return 1
    return 0


__all__ = ["LinkState", "STATE_NAMES", "RealRun", "RealResult", "run_real", "make_link", "cmd_real"]
