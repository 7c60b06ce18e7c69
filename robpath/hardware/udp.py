"""The UDP link: signed JSON datagrams between RobPath's one socket and each robot (see docs/hardware.md).

A non-blocking socket and no thread: ``poll`` drains whatever has arrived, ``poses`` drains and answers. A
robot's address is configured or pinned to the first address a valid pose of it comes from; poses from any other
address are refused and its commands go only there. Every datagram that does not fit the protocol (unsigned,
forged, replayed, from the wrong address, malformed) is counted in ``stats`` and dropped; nothing a peer sends can
raise.
"""

from __future__ import annotations

import errno
import math
import select
import socket
import time
from typing import Callable, Iterable, Mapping

from robpath.errors import HardwareError
from robpath.hardware import wire
from robpath.hardware.link import LinkStats, Pose

DRAIN_LIMIT = 4096        # datagrams read per poll at most, so a flood cannot starve the control loop
STOP_REPEATS = 3          # stop commands are sent this many times (fresh seq each) to get through packet loss

Address = tuple[str, int]


def open_udp_socket(host: str, port: int) -> socket.socket:
    """A non-blocking UDP socket bound to (host, port); port 0 lets the system choose. Raises HardwareError."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_DGRAM)
    try:
        sock.setblocking(False)
        sock.bind((host, port))
    except OSError as err:
        sock.close()
        raise HardwareError(f"cannot open UDP {host}:{port}: {err.strerror or err}; check hardware.bind "
                            f"(another RobPath may be running, or the address is not this machine's)") from None
    return sock


def receive(sock: socket.socket) -> tuple[bytes, Address] | str | None:
    """One datagram (data, sender), wire.OVERSIZED, "error" for a reported network error, or None when empty."""
    try:
        return sock.recvfrom(wire.RECV_BUFFER)
    except (BlockingIOError, InterruptedError):
        return None
    except (ConnectionRefusedError, ConnectionResetError):
        return "error"         # an ICMP "port unreachable" for an earlier send, reported on this socket
    except OSError as err:
        if err.errno == errno.EMSGSIZE:   # Windows reports an oversized datagram as an error
            return wire.OVERSIZED
        return "error"


def drain(sock: socket.socket, stats, handle: Callable[[bytes, Address], None], limit: int = DRAIN_LIMIT) -> None:
    """Read up to ``limit`` waiting datagrams, counting them in ``stats`` (a LinkStats), and hand each one that is
    not oversized to ``handle(data, sender)``; network errors reported on the socket are skipped."""
    for _ in range(limit):
        got = receive(sock)
        if got is None:
            return
        if got == "error":
            continue
        stats.received += 1
        if got == wire.OVERSIZED:
            stats.dropped_oversized += 1
            continue
        handle(*got)


def resolve(address: Address, family: int = socket.AF_INET) -> Address:
    """(IP, port) of a configured (host, port), as datagrams from it show their sender. Raises HardwareError."""
    try:
        infos = socket.getaddrinfo(address[0], int(address[1]), family, socket.SOCK_DGRAM)
    except (OSError, UnicodeError) as err:
        raise HardwareError(f"cannot resolve the robot address {address[0]}:{address[1]} of hardware.robots: "
                            f"{getattr(err, 'strerror', None) or err}") from None
    return infos[0][4][:2]


class UdpLink:
    """RobPath's side of the UDP protocol for the robots ``robot_ids``.

    bind : (host, port) of RobPath's socket; addresses : {robot_id: (host, port)} known before the first pose;
    key : the shared key datagrams are signed and checked with, None for the unauthenticated protocol;
    restart_after [s] : without a key, a robot silent this long may restart its seq from anywhere (with a key
    seqs never restart: that window would let old datagrams be replayed); clock : the time source of the poses'
    stamps [s].
    """

    def __init__(self, robot_ids: Iterable[str], bind: Address = ("127.0.0.1", 0),
                 addresses: Mapping[str, Address] | None = None, restart_after: float = 0.5,
                 clock: Callable[[], float] = time.monotonic, key: bytes | None = None):
        self.robot_ids = tuple(robot_ids)
        self._known = set(self.robot_ids)
        self.bind = (str(bind[0]), int(bind[1]))
        self._configured = dict(addresses or {})
        self._learned: dict[str, Address] = {}
        self._poses: dict[str, Pose] = {}
        self.key = key
        # signed commands start above any earlier run's, as the robots never let a seq restart
        self._seq = dict.fromkeys(self.robot_ids, 0 if key is None else wire.first_seq())
        self._filter = wire.SequenceFilter(restart_after if key is None else None)
        self.clock = clock
        self.stats = LinkStats()
        self.sock: socket.socket | None = None

    @classmethod
    def from_config(cls, config, robot_ids: Iterable[str], clock: Callable[[], float] = time.monotonic) -> "UdpLink":
        return cls(robot_ids, config.bind, config.addresses(), restart_after=config.pose_timeout, clock=clock,
                   key=config.link_key())

    # --------------------------------------------------------------- protocol
    def connect(self) -> None:
        if self.sock is None:
            # compared with each datagram's sender, so names become the IP addresses datagrams come from
            sock = open_udp_socket(*self.bind)
            try:
                self._configured = {rid: resolve(address, sock.family) for rid, address in self._configured.items()}
            except HardwareError:
                sock.close()
                raise
            self.sock = sock

    @property
    def address(self) -> Address:
        """The (host, port) RobPath listens on, with the port the system chose when bind asked for 0."""
        if self.sock is None:
            raise HardwareError("the UDP link is not connected; call connect() first")
        return self.sock.getsockname()[:2]

    def poll(self, timeout: float = 0.0) -> None:
        """Wait up to ``timeout`` [s] for datagrams and process everything that has arrived."""
        sock = self._socket()
        if timeout > 0:
            try:
                select.select([sock], [], [], timeout)
            except InterruptedError:
                pass
        drain(sock, self.stats, self._handle)

    def poses(self) -> dict[str, Pose]:
        self.poll(0.0)
        return dict(self._poses)

    def send(self, commands: Mapping[str, tuple[float, float]]) -> None:
        """Send (v [m/s], w [deg/s]) to each robot that has an address; non-finite values are sent as 0."""
        sock = self._socket()
        for rid, (v, w) in commands.items():
            address = self._configured.get(rid) or self._learned.get(rid)
            if address is None or rid not in self._known:
                continue
            v = float(v) if math.isfinite(v) else 0.0
            w = float(w) if math.isfinite(w) else 0.0
            self._seq[rid] += 1
            try:
                sock.sendto(wire.encode("cmd", rid, self._seq[rid], (v, w), self.key), address)
            except OSError:
                self.stats.send_errors += 1
            else:
                self.stats.sent += 1

    def stop_all(self) -> None:
        if self.sock is None:
            return
        for _ in range(STOP_REPEATS):
            self.send({rid: (0.0, 0.0) for rid in self.robot_ids})

    def close(self) -> None:
        if self.sock is not None:
            self.sock.close()
            self.sock = None

    def __enter__(self) -> "UdpLink":
        self.connect()
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # --------------------------------------------------------------- helpers
    def reachable(self) -> set[str]:
        """Ids of the robots commands can be sent to now."""
        return {rid for rid in self.robot_ids if rid in self._configured or rid in self._learned}

    def _socket(self) -> socket.socket:
        if self.sock is None:
            raise HardwareError("the UDP link is not connected; call connect() first")
        return self.sock

    def pinned(self, robot_id: str) -> Address | None:
        """The only address poses of ``robot_id`` are accepted from and its commands go to (None: not yet)."""
        return self._configured.get(robot_id) or self._learned.get(robot_id)

    def _handle(self, data: bytes, sender: Address) -> None:
        message = wire.decode(data, "pose", self.key)
        if isinstance(message, str):
            name = {wire.OVERSIZED: "dropped_oversized", wire.BAD_MAC: "dropped_bad_mac"}.get(message,
                                                                                            "dropped_malformed")
            setattr(self.stats, name, getattr(self.stats, name) + 1)
            return
        if message.id not in self._known:
            self.stats.dropped_unknown_id += 1
            return
        sender = sender[:2]
        pinned = self.pinned(message.id)
        if pinned is not None and pinned != sender:
            self.stats.dropped_wrong_sender += 1
            return
        now = self.clock()
        if not self._filter.accept(message.id, message.seq, now):
            self.stats.dropped_stale_seq += 1
            return
        if pinned is None:
            self._learned[message.id] = sender
        x, y, heading = message.values
        self._poses[message.id] = Pose(x, y, heading, now)
