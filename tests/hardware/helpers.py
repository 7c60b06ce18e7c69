"""Shared pieces of the hardware tests: the five-robot scenario built in code, the two processes' entry point,
and waiting on conditions with a deadline.

Run as a script, it is one side of the link in its own process:
``python helpers.py robpath PORTFILE RESULTFILE [hardware-json]`` or
``python helpers.py emulator PORTFILE STATUSFILE LATENCY_MS LOSS NOISE SEED`` (it waits for RobPath's port to
appear in PORTFILE, so both processes can start, and import, at the same time).
"""

from __future__ import annotations

import json
import os
import select
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))

from robpath.model import CircleObstacle, RobotSpec, Scenario, SimParams, Target, World  # noqa: E402

WATCHDOG = 0.5     # [s] the scenarios' hardware.watchdog
POSE_TIMEOUT = 0.6  # [s] above the emulated latency with a few losses in a row
KEY = "five-robots-test-key-0123456789"   # the scenarios' shared key


def five_robots(port: int = 0) -> Scenario:
    """Five robots crossing an 8 m × 6 m room past one circular obstacle; each has its own target.

    The same world as scenarios/real_five_robots.yaml, bound to 127.0.0.1:port.
    """
    starts = [(1.5, 1.0), (1.5, 2.0), (1.5, 3.0), (1.5, 4.0), (1.5, 5.0)]
    goals = [(6.5, 1.0), (6.5, 2.0), (6.5, 3.0), (6.5, 4.0), (6.5, 5.0)]
    robots = tuple(RobotSpec(id=f"r{k}", position=p, heading=0.0, target=f"t{k}") for k, p in enumerate(starts, 1))
    targets = tuple(Target(id=f"t{k}", position=p, radius=0.4) for k, p in enumerate(goals, 1))
    return Scenario(world=World(8.0, 6.0, True), name="Five real robots",
                    obstacles=(CircleObstacle(id="pillar", center=(4.0, 3.0), radius=0.3),),
                    robots=robots, targets=targets, sim=SimParams(dt=0.05, max_steps=1200, seed=0),
                    hardware={"link": "udp", "bind": f"127.0.0.1:{port}", "pose_timeout": POSE_TIMEOUT,
                              "watchdog": WATCHDOG, "key": KEY})


def wait_until(condition, timeout: float, what: str, step: float = 0.02):
    """Poll ``condition()`` until it returns something truthy, for at most ``timeout`` [s]; returns that value.

    Between polls it waits on nothing readable with select (a bounded pause, never a blind sleep of the test).
    """
    deadline = time.monotonic() + timeout
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() >= deadline:
            raise AssertionError(f"timed out after {timeout:g} s waiting for {what}")
        select.select([], [], [], step)


def read_json(path) -> dict | None:
    """The JSON in ``path``, or None while it does not exist yet (writers replace it atomically)."""
    try:
        return json.loads(Path(path).read_text())
    except FileNotFoundError:
        return None


def write_json(path, data) -> None:
    temporary = f"{path}.tmp"
    Path(temporary).write_text(json.dumps(data))
    os.replace(temporary, path)


def _robpath_side(port_file: str, result_file: str, hardware: str | None) -> None:
    from robpath.engine.report import metrics_dict
    from robpath.hardware.realmode import run_real
    from robpath.hardware.udp import UdpLink
    from robpath.model.hardware import HardwareConfig

    scenario = five_robots(0)
    if hardware:
        scenario = scenario.with_(hardware={**scenario.hardware, **json.loads(hardware)})
    config = HardwareConfig.from_mapping(scenario.hardware)
    link = UdpLink.from_config(config, [r.id for r in scenario.robots])
    with link:
        write_json(port_file, {"port": link.address[1], "pid": os.getpid()})

        def report(run):
            if run.ticks % 10 == 0:
                write_json(result_file, {"done": False, "ticks": run.ticks, "stats": link.stats.as_dict(),
                                         "state": run.state_names()})
        result = run_real(scenario, link=link, config=config, on_tick=report, wait_for_robots=20.0)
        metrics = metrics_dict(result.sim, "five", result.wall_time)
        write_json(result_file, {"done": True, "all_arrived": result.all_arrived, "ticks": result.ticks,
                                 "metrics": metrics, "stats": result.stats.as_dict(), "state": result.state})


def _emulator_side(port_file: str, status_file: str, latency_ms: str, loss: str, noise: str, seed: str) -> None:
    import signal

    from robpath.hardware.emulator import emulate

    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(True))
    port = wait_until(lambda: read_json(port_file), 120.0, "RobPath's port")["port"]
    emulate(five_robots(int(port)), noise=float(noise), latency_ms=float(latency_ms), loss=float(loss),
            seed=int(seed), status=status_file, should_stop=lambda: bool(stop), duration=120.0)


if __name__ == "__main__":
    role, *rest = sys.argv[1:]
    {"robpath": _robpath_side, "emulator": _emulator_side}[role](*rest)
