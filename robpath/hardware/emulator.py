"""Emulated robots on the UDP protocol: unicycles that obey RobPath's commands over a lossy, late network.

Each robot of the scenario gets its own UDP socket (so RobPath learns one address per robot, as with real
robots), starts at its scenario pose, integrates the latest (v, w) command at a fixed physics rate, and sends
its pose with Gaussian noise. Every datagram in either direction may be lost (probability ``loss``) and is
delayed by ``latency`` in a delay queue; both come from one seeded generator. A robot that has had no command
for ``watchdog`` seconds stops by itself. It speaks the protocol as a robot must: with the shared key it signs its
poses and obeys only commands signed with it, with a seq above the last one (never restarting), and only from
RobPath's address. Garbage is counted and dropped; no datagram can stop the emulator.

``Emulator.status()`` (optionally written to a JSON file) reports the true poses and speeds, the last command
time, the watchdog stops and the true minimum clearances, so a test can check what really happened.
"""

from __future__ import annotations

import heapq
import json
import math
import os
import select
import signal
import sys
import time
from typing import Callable, Sequence

import numpy as np
from scipy.spatial import cKDTree

from robpath.engine.geometry import ObstacleIndex, build_geometry
from robpath.errors import HardwareError
from robpath.hardware import wire
from robpath.hardware.link import LinkStats
from robpath.hardware.udp import drain, open_udp_socket, resolve
from robpath.model.entities import RobotSpec
from robpath.model.hardware import HardwareConfig
from robpath.model.placement import expand_robots
from robpath.model.scenario import Scenario

PHYSICS_RATE = 100.0      # [Hz] integration rate of the emulated unicycles
STATUS_PERIOD = 0.05      # [s] between status file writes
MAX_CATCH_UP = 20         # physics steps integrated at most per loop turn after a stall (then time skips)
CLEARANCE_REACH = 1.0     # [m] beyond this rim-to-rim distance clearances are not tracked (they are large)


class Emulator:
    """N emulated unicycle robots speaking the UDP protocol to RobPath at ``target`` (host, port).

    robots : the scenario's expanded robots (ids, start poses [m, deg], limits); noise : σ of x and y [m]; the
    heading gets σ = noise / 1 m [rad]; latency : one-way delay of every datagram [s]; loss : probability that a
    datagram is lost, each direction; watchdog : [s] without a command before a robot stops; pose_rate : [Hz];
    scenario : when given, its obstacles and walls are used for the true obstacle clearance; key : the shared
    key (None: the unauthenticated protocol).
    """

    def __init__(self, robots: Sequence[RobotSpec], target: tuple[str, int], *, noise: float = 0.0,
                 latency: float = 0.0, loss: float = 0.0, seed: int = 0, watchdog: float = 0.5,
                 pose_rate: float = 20.0, physics_rate: float = PHYSICS_RATE, host: str = "127.0.0.1",
                 scenario: Scenario | None = None, clock: Callable[[], float] = time.monotonic,
                 key: bytes | None = None):
        for name, value, low, high in (("noise", noise, 0, 1e3), ("latency", latency, 0, 60),
                                       ("loss", loss, 0, 1), ("watchdog", watchdog, 1e-3, 1e6),
                                       ("pose_rate", pose_rate, 1e-3, 1e4), ("physics_rate", physics_rate, 1, 1e5)):
            if not (math.isfinite(value) and low <= value <= high):
                raise HardwareError(f"emulator {name}: expected a number in [{low}, {high}], got {value!r}")
        self.ids = [r.id for r in robots]
        self.n = len(self.ids)
        self._index_of = {rid: k for k, rid in enumerate(self.ids)}
        self.target = (str(target[0]), int(target[1]))
        self.noise, self.latency, self.loss, self.watchdog = float(noise), float(latency), float(loss), watchdog
        self.pose_period = 1.0 / pose_rate
        self.physics_dt = 1.0 / physics_rate
        self.host = host
        self.clock = clock
        self.rng = np.random.default_rng(seed)
        self.pos = np.array([r.position for r in robots], float).reshape(self.n, 2)
        self.heading = np.radians(np.array([r.heading for r in robots], float))
        self.radius = np.array([r.radius for r in robots], float)
        self.max_speed = np.array([r.max_speed for r in robots], float)
        self.max_turn_rate = np.radians(np.array([r.max_turn_rate for r in robots], float))
        self.v = np.zeros(self.n)                   # [m/s] the command being executed
        self.w = np.zeros(self.n)                   # [rad/s]
        self.last_command = np.full(self.n, -math.inf)    # clock time a command was last delivered [s]
        self.watchdog_stop_at = np.full(self.n, math.nan)  # clock time of the latest watchdog stop [s]
        self.watchdog_delay = np.full(self.n, math.nan)    # that stop's time after the last command [s]
        self.key = key
        # signed poses start above any earlier run's: RobPath never lets a signed seq restart
        self.pose_seq = np.full(self.n, 0 if key is None else wire.first_seq(), np.int64)
        self.commands_applied = np.zeros(self.n, np.int64)
        self.stats = LinkStats()
        self.lost_in = 0                             # valid commands dropped by the emulated network
        self.lost_out = 0                            # poses dropped by the emulated network
        self.min_robot_clearance = math.inf          # true rim-to-rim minimum over the run [m]
        self.min_obstacle_clearance = math.inf       # true rim-to-boundary minimum over the run [m]
        self.robot_contacts = 0                      # physics steps with some pair of robots overlapping
        self._filter = wire.SequenceFilter(restart_after=watchdog if key is None else None)
        self._inbound: list = []                     # heap of (due, order, robot, Message)
        self._outbound: list = []                    # heap of (due, order, robot, bytes)
        self._order = 0
        self._obstacles = None
        if scenario is not None:
            geometry = build_geometry(scenario.obstacles, scenario.world, scenario.field.alpha)
            if geometry.n_obstacles:
                reach = float(np.max(self.radius, initial=0.0)) + CLEARANCE_REACH
                self._obstacles = ObstacleIndex(geometry, reach)
        self.sockets: list = []
        self.started = math.nan

    # ------------------------------------------------------------ lifecycle
    def open(self) -> None:
        """One UDP socket per robot on ``host`` with a system-chosen port."""
        if self.sockets:
            return
        try:
            for _ in range(self.n):
                self.sockets.append(open_udp_socket(self.host, 0))
            # commands count only from RobPath's socket, as its datagrams show their sender
            wildcard = self.target[0] in ("0.0.0.0", "::", "")
            self.controller = resolve((self.host if wildcard else self.target[0], self.target[1]),
                                      self.sockets[0].family) if self.sockets else self.target
        except HardwareError:
            self.close()
            raise
        self._fileno = {s.fileno(): k for k, s in enumerate(self.sockets)}

    def close(self) -> None:
        for s in self.sockets:
            s.close()
        self.sockets = []

    def __enter__(self) -> "Emulator":
        self.open()
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def addresses(self) -> dict[str, tuple[str, int]]:
        """{robot_id: (host, port)} the robots send from and listen on."""
        return {rid: s.getsockname()[:2] for rid, s in zip(self.ids, self.sockets)}

    # ------------------------------------------------------------ running
    def run(self, duration: float | None = None, status_path: str | None = None,
            should_stop: Callable[[], bool] | None = None) -> None:
        """Run until ``duration`` [s] has passed or ``should_stop()`` is true; writes ``status_path`` as it goes."""
        self.open()
        now = self.clock()
        self.started = now
        next_physics = next_pose = next_status = now
        while True:
            now = self.clock()
            if duration is not None and now - self.started >= duration:
                break
            if should_stop is not None and should_stop():
                break
            self._deliver(now)
            steps = 0
            while next_physics <= now:
                self._integrate(next_physics)
                next_physics += self.physics_dt
                steps += 1
                if steps >= MAX_CATCH_UP:
                    next_physics = now + self.physics_dt
                    break
            if next_pose <= now:
                self._send_poses(now)
                next_pose = max(next_pose + self.pose_period, now)
            self._flush(now)
            if status_path is not None and next_status <= now:
                self.write_status(status_path)
                next_status = now + STATUS_PERIOD
            wake = min(next_physics, next_pose, next_status if status_path else math.inf,
                       self._inbound[0][0] if self._inbound else math.inf,
                       self._outbound[0][0] if self._outbound else math.inf)
            self._receive(max(0.0, wake - self.clock()))
        if status_path is not None:
            self.write_status(status_path, running=False)

    def _receive(self, timeout: float) -> None:
        try:
            readable, _, _ = select.select(self.sockets, [], [], timeout)
        except InterruptedError:
            return
        now = self.clock()
        for sock in readable:
            k = self._fileno[sock.fileno()]
            drain(sock, self.stats, lambda data, sender, k=k: self._accept(k, data, now, sender), limit=256)

    def _accept(self, k: int, data: bytes, now: float, sender=None) -> None:
        message = wire.decode(data, "cmd", self.key)
        if message == wire.OVERSIZED:
            self.stats.dropped_oversized += 1
        elif message == wire.MALFORMED:
            self.stats.dropped_malformed += 1
        elif message == wire.BAD_MAC:
            self.stats.dropped_bad_mac += 1
        elif sender is not None and tuple(sender[:2]) != tuple(self.controller):
            self.stats.dropped_wrong_sender += 1
        elif message.id != self.ids[k]:       # a robot obeys commands for itself only
            self.stats.dropped_unknown_id += 1
        elif self.rng.random() < self.loss:
            self.lost_in += 1
        else:
            self._order += 1
            heapq.heappush(self._inbound, (now + self.latency, self._order, k, message))

    def _deliver(self, now: float) -> None:
        while self._inbound and self._inbound[0][0] <= now:
            due, _, k, message = heapq.heappop(self._inbound)
            if not self._filter.accept(message.id, message.seq, due):
                self.stats.dropped_stale_seq += 1
                continue
            v, w = message.values
            self.v[k] = np.clip(v, -self.max_speed[k], self.max_speed[k])
            self.w[k] = np.clip(math.radians(w), -self.max_turn_rate[k], self.max_turn_rate[k])
            self.last_command[k] = due
            self.commands_applied[k] += 1

    def _integrate(self, now: float) -> None:
        """One physics step at clock time ``now``: watchdog, turn, then move (the engine's order)."""
        silent = (now - self.last_command > self.watchdog) & ((self.v != 0) | (self.w != 0))
        if silent.any():
            self.v[silent] = 0.0
            self.w[silent] = 0.0
            self.watchdog_stop_at[silent] = now
            self.watchdog_delay[silent] = now - self.last_command[silent]
        dt = self.physics_dt
        self.heading = np.mod(self.heading + self.w * dt + math.pi, 2 * math.pi) - math.pi
        self.pos += (self.v * dt)[:, None] * np.column_stack([np.cos(self.heading), np.sin(self.heading)])
        self._measure_clearances()

    def _measure_clearances(self) -> None:
        if self.n > 1:
            reach = 2 * float(self.radius.max()) + CLEARANCE_REACH
            i, j = cKDTree(self.pos).query_pairs(reach, output_type="ndarray").T
            if len(i):
                gap = np.hypot(*(self.pos[i] - self.pos[j]).T) - self.radius[i] - self.radius[j]
                self.min_robot_clearance = min(self.min_robot_clearance, float(gap.min()))
                self.robot_contacts += int(gap.min() < 0)
        if self._obstacles is not None:
            pairs = self._obstacles.pairs(self.pos)
            if len(pairs.distance):
                gap = pairs.distance - self.radius[pairs.robot]
                self.min_obstacle_clearance = min(self.min_obstacle_clearance, float(gap.min()))

    def _send_poses(self, now: float) -> None:
        self.pose_seq += 1
        noise = self.rng.normal(0.0, 1.0, (self.n, 3)) * self.noise if self.noise > 0 else np.zeros((self.n, 3))
        lost = self.rng.random(self.n) < self.loss
        for k in range(self.n):       # one datagram per robot: the protocol is per robot
            if lost[k]:
                self.lost_out += 1
                continue
            heading = math.degrees(self.heading[k] + noise[k, 2])
            data = wire.encode("pose", self.ids[k], int(self.pose_seq[k]),
                               (self.pos[k, 0] + noise[k, 0], self.pos[k, 1] + noise[k, 1], heading), self.key)
            self._order += 1
            heapq.heappush(self._outbound, (now + self.latency, self._order, k, data))

    def _flush(self, now: float) -> None:
        while self._outbound and self._outbound[0][0] <= now:
            _, _, k, data = heapq.heappop(self._outbound)
            try:
                self.sockets[k].sendto(data, self.target)
            except OSError:
                self.stats.send_errors += 1
            else:
                self.stats.sent += 1

    # ------------------------------------------------------------ reporting
    def status(self, running: bool = True) -> dict:
        """The emulator's truth: time [s, clock], per robot x, y [m], heading [deg], v [m/s], w [deg/s],
        last_command and watchdog_stop_at [s, clock, null if none], watchdog_delay [s]; counters; clearances [m]."""
        def t(value):
            return None if not math.isfinite(value) else round(float(value), 6)
        robots = {}
        for k, rid in enumerate(self.ids):
            host, port = self.sockets[k].getsockname()[:2] if self.sockets else (None, None)
            robots[rid] = {"x": float(self.pos[k, 0]), "y": float(self.pos[k, 1]),
                           "heading": math.degrees(float(self.heading[k])), "v": float(self.v[k]),
                           "w": math.degrees(float(self.w[k])), "last_command": t(self.last_command[k]),
                           "watchdog_stop_at": t(self.watchdog_stop_at[k]),
                           "watchdog_delay": t(self.watchdog_delay[k]),
                           "commands": int(self.commands_applied[k]), "host": host, "port": port}
        return {"time": self.clock(), "running": running, "pid": os.getpid(), "watchdog": self.watchdog,
                "physics_dt": self.physics_dt, "latency": self.latency, "robots": robots,
                "stats": self.stats.as_dict(), "lost_in": self.lost_in, "lost_out": self.lost_out,
                "min_robot_clearance": t(self.min_robot_clearance),
                "min_obstacle_clearance": t(self.min_obstacle_clearance), "robot_contacts": self.robot_contacts}

    def write_status(self, path: str, running: bool = True) -> None:
        """Write status() to ``path`` atomically (a temporary file, then a rename), so readers never see half."""
        temporary = f"{path}.{os.getpid()}.tmp"
        with open(temporary, "w", encoding="utf-8") as out:
            json.dump(self.status(running), out)
        os.replace(temporary, path)


# ---------------------------------------------------------------- entry points
def emulate(scenario: Scenario, *, port: int | None = None, host: str | None = None, noise: float = 0.0,
            latency_ms: float = 0.0, loss: float = 0.0, seed: int = 0, duration: float | None = None,
            status: str | None = None, pose_rate: float | None = None, watchdog: float | None = None,
            should_stop: Callable[[], bool] | None = None, on_ready: Callable[[Emulator], None] | None = None,
            base=None) -> Emulator:
    """Emulate the scenario's robots against RobPath at host:port (default: the ``hardware.bind`` address).

    latency_ms [ms] one way; pose_rate [Hz] default the hardware ``rate`` or 1/sim.dt; watchdog [s] default the
    hardware ``watchdog``; base : the scenario's folder (where ``hardware.key_file`` is). Returns the (closed)
    emulator after the run, for its counters.
    """
    config = HardwareConfig.from_mapping(scenario.hardware, base=base)
    target_host = host or config.bind[0]
    target_port = config.bind[1] if port is None else int(port)
    if not 1 <= target_port <= 65535:
        raise HardwareError(f"--port: expected RobPath's UDP port 1..65535, got {target_port}; "
                            f"set hardware.bind in the scenario or pass --port")
    emulator = Emulator(expand_robots(scenario), (target_host, target_port), noise=noise,
                        latency=latency_ms / 1000.0, loss=loss, seed=seed,
                        watchdog=config.watchdog if watchdog is None else watchdog,
                        pose_rate=pose_rate or config.command_rate(scenario.sim.dt),
                        host=target_host if target_host not in ("0.0.0.0", "::") else "127.0.0.1",
                        scenario=scenario, key=config.link_key())
    with emulator:
        if on_ready is not None:
            on_ready(emulator)
        emulator.run(duration=duration, status_path=status, should_stop=should_stop)
    return emulator


def cmd_emulate(args) -> int:
    """``robpath emulate SCENARIO [--noise S] [--latency MS] [--loss P] [--port P] [--seed S]``: runs until
    interrupted (Ctrl-C or SIGTERM) or ``--duration``; returns exit code 0."""
    from pathlib import Path

    from robpath.io import load_scenario
    from robpath.model.hardware import INSECURE_WARNING

    scenario = load_scenario(args.scenario)
    if HardwareConfig.from_mapping(scenario.hardware).insecure:
        print(INSECURE_WARNING, file=sys.stderr, flush=True)
    stop = []
    previous = signal.signal(signal.SIGTERM, lambda *_: stop.append(True))

    def ready(emulator: Emulator) -> None:
        print(f"emulating {emulator.n} robots → RobPath at {emulator.target[0]}:{emulator.target[1]}; "
              f"noise {emulator.noise:g} m, latency {emulator.latency * 1000:g} ms, loss {emulator.loss:g}",
              file=sys.stderr, flush=True)
    try:
        emulate(scenario, port=args.port, host=getattr(args, "host", None), noise=args.noise,
                latency_ms=args.latency, loss=args.loss, seed=args.seed, duration=getattr(args, "duration", None),
                status=getattr(args, "status", None), should_stop=lambda: bool(stop), on_ready=ready,
                base=Path(args.scenario).resolve().parent)
    except KeyboardInterrupt:
        pass
    finally:
        signal.signal(signal.SIGTERM, previous)
    return 0
