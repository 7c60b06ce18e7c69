"""The protocol every real-robot link follows, the pose it reports and the counters it keeps.

A link moves two things: commands from RobPath to robots, ``{robot_id: (v [m/s], w [deg/s])}``, and poses from
robots to RobPath, ``{robot_id: Pose}``. Ids are the scenario's robot ids; how they map onto addresses or ROS
namespaces is the link's business.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Mapping, NamedTuple, Protocol, runtime_checkable


class Pose(NamedTuple):
    """A measured pose: x, y [m] in the world frame, heading_deg [deg] counter-clockwise from +x, and stamp [s],
    the local ``time.monotonic()`` at which it was received (its age decides whether a robot is lost)."""

    x: float
    y: float
    heading_deg: float
    stamp: float


@dataclass
class LinkStats:
    """Counters of one link [datagrams or messages]. Every refused input is counted under exactly one reason.

    received: everything that arrived, good or bad; sent: commands handed to the network;
    dropped_malformed: not JSON, not an object, wrong type field, a missing, mistyped or non-finite field;
    dropped_oversized: larger than the protocol's limit; dropped_unknown_id: a well-formed message for an id
    this side does not know; dropped_stale_seq: a sequence number not above the last one accepted (late,
    duplicated or replayed); dropped_bad_mac: not signed with the shared key (forged, altered or unsigned);
    dropped_wrong_sender: from an address other than the one the robot is pinned to (configured, or the first
    that sent it a valid pose); send_errors: a send the operating system refused (unreachable peer).
    """

    received: int = 0
    sent: int = 0
    dropped_malformed: int = 0
    dropped_oversized: int = 0
    dropped_unknown_id: int = 0
    dropped_stale_seq: int = 0
    dropped_bad_mac: int = 0
    dropped_wrong_sender: int = 0
    send_errors: int = 0

    def as_dict(self) -> dict[str, int]:
        return asdict(self)

    @property
    def dropped(self) -> int:
        """Every refused input [count]."""
        return (self.dropped_malformed + self.dropped_oversized + self.dropped_unknown_id
                + self.dropped_stale_seq + self.dropped_bad_mac + self.dropped_wrong_sender)


@runtime_checkable
class RobotLink(Protocol):
    """A connection to a set of real robots.

    connect() opens it (idempotent); send(commands) hands one command per robot to the network,
    ``{robot_id: (v [m/s], w [deg/s])}``, robots it cannot reach yet are skipped; poses() returns the latest pose
    of every robot heard from so far (a robot never heard from is absent); stop_all() commands v = w = 0 to every
    reachable robot; poll(timeout [s]) processes incoming data for up to ``timeout`` and returns early when some
    arrives (how a loop waits for its next tick); close() releases the network resources (idempotent).
    ``stats`` holds the counters.
    """

    stats: LinkStats

    def connect(self) -> None: ...

    def send(self, commands: Mapping[str, tuple[float, float]]) -> None: ...

    def poses(self) -> dict[str, Pose]: ...

    def stop_all(self) -> None: ...

    def poll(self, timeout: float) -> None: ...

    def close(self) -> None: ...
