"""The ROS 2 link through rosbridge (roslibpy, an optional extra: ``pip install robpath[ros]``).

Per robot with namespace ``ns`` (its id unless ``hardware.robots`` says otherwise): commands are published as
``geometry_msgs/Twist`` on ``/<ns>/cmd_vel`` (linear.x = v [m/s], angular.z = w [rad/s]); poses come from
``nav_msgs/Odometry`` on ``/<ns>/odom`` (pose.pose.position x, y [m] and the yaw of pose.pose.orientation).
roslibpy runs its network loop in a thread of its own; its callbacks only store poses under a lock.
"""

from __future__ import annotations

import math
import threading
import time
from typing import Any, Callable, Iterable, Mapping

from robpath.errors import HardwareError
from robpath.hardware.link import LinkStats, Pose

TWIST = "geometry_msgs/Twist"
ODOMETRY = "nav_msgs/Odometry"
CONNECT_TIMEOUT = 10.0    # [s] to reach the rosbridge server
STOP_REPEATS = 3          # a stop is published this many times


def import_roslibpy():
    """roslibpy, or a HardwareError that says how to install it."""
    try:
        import roslibpy
    except ImportError:
        raise HardwareError("the rosbridge link needs roslibpy, which is not installed; "
                            "pip install robpath[ros] (or pip install roslibpy)") from None
    return roslibpy


def yaw_of(q: Mapping[str, Any]) -> float:
    """Yaw [rad] of a quaternion {x, y, z, w} (rotation about z; roll and pitch are ignored)."""
    x, y, z, w = (float(q[k]) for k in ("x", "y", "z", "w"))
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def pose_of_odometry(msg: Any) -> tuple[float, float, float, float | None] | None:
    """(x [m], y [m], heading [deg], header stamp [s] or None) of an Odometry message, or None if malformed."""
    try:
        pose = msg["pose"]["pose"]
        x, y = float(pose["position"]["x"]), float(pose["position"]["y"])
        heading = math.degrees(yaw_of(pose["orientation"]))
        stamp = None
        header_stamp = (msg.get("header") or {}).get("stamp")
        if isinstance(header_stamp, Mapping):
            sec = header_stamp.get("sec", header_stamp.get("secs", 0))
            nanosec = header_stamp.get("nanosec", header_stamp.get("nsecs", 0))
            stamp = float(sec) + float(nanosec) * 1e-9
    except (KeyError, TypeError, ValueError, AttributeError):
        return None
    if not all(math.isfinite(v) for v in (x, y, heading)) or (stamp is not None and not math.isfinite(stamp)):
        return None
    return x, y, heading, stamp


def twist(v: float, w_deg: float) -> dict:
    """A Twist message for v [m/s] forward and w [deg/s] counter-clockwise (sent as rad/s)."""
    v = float(v) if math.isfinite(v) else 0.0
    w = math.radians(w_deg) if math.isfinite(w_deg) else 0.0
    return {"linear": {"x": v, "y": 0.0, "z": 0.0}, "angular": {"x": 0.0, "y": 0.0, "z": w}}


class RosbridgeLink:
    """RobPath's side of a rosbridge v2 connection to ``server`` (host, port) for the robots ``robot_ids``.

    namespaces : {robot_id: namespace} (default: the id); clock : the time source of the poses' stamps [s].
    A pose whose header stamp is older than the last one accepted from that robot counts as stale.
    """

    def __init__(self, robot_ids: Iterable[str], server: tuple[str, int] = ("127.0.0.1", 9090),
                 namespaces: Mapping[str, str] | None = None, clock: Callable[[], float] = time.monotonic,
                 connect_timeout: float = CONNECT_TIMEOUT):
        self.robot_ids = tuple(robot_ids)
        namespaces = dict(namespaces or {})
        self.namespaces = {rid: namespaces.get(rid, rid).strip("/") for rid in self.robot_ids}
        self.server = (str(server[0]), int(server[1]))
        self.clock = clock
        self.connect_timeout = connect_timeout
        self.stats = LinkStats()
        self._lock = threading.Lock()
        self._arrived = threading.Condition(self._lock)
        self._poses: dict[str, Pose] = {}
        self._last_stamp: dict[str, float] = {}
        self._ros = None
        self._publishers: dict[str, Any] = {}
        self._subscribers: list = []

    @classmethod
    def from_config(cls, config, robot_ids: Iterable[str], clock: Callable[[], float] = time.monotonic
                    ) -> "RosbridgeLink":
        ids = tuple(robot_ids)
        return cls(ids, config.server, {rid: config.namespace_of(rid) for rid in ids}, clock=clock)

    def topic(self, robot_id: str, name: str) -> str:
        """The full topic name, e.g. ``/r1/cmd_vel``."""
        ns = self.namespaces[robot_id]
        return f"/{ns}/{name}" if ns else f"/{name}"

    # --------------------------------------------------------------- protocol
    def connect(self) -> None:
        if self._ros is not None:
            return
        roslibpy = import_roslibpy()
        host, port = self.server
        ros = roslibpy.Ros(host=host, port=port)
        try:
            ros.run(timeout=self.connect_timeout)
        except Exception as err:     # roslibpy raises its own timeout and twisted's connection errors
            try:
                ros.close()
            except Exception:
                pass
            raise HardwareError(f"cannot reach rosbridge at ws://{host}:{port} within {self.connect_timeout:g} s "
                                f"({type(err).__name__}: {err}); start rosbridge_server or check "
                                f"hardware.server") from None
        self._ros = ros
        for rid in self.robot_ids:
            publisher = roslibpy.Topic(ros, self.topic(rid, "cmd_vel"), TWIST)
            publisher.advertise()
            self._publishers[rid] = publisher
            subscriber = roslibpy.Topic(ros, self.topic(rid, "odom"), ODOMETRY)
            subscriber.subscribe(self._callback_for(rid))
            self._subscribers.append(subscriber)

    def send(self, commands: Mapping[str, tuple[float, float]]) -> None:
        if self._ros is None:
            raise HardwareError("the rosbridge link is not connected; call connect() first")
        roslibpy = import_roslibpy()
        for rid, (v, w) in commands.items():
            publisher = self._publishers.get(rid)
            if publisher is None:
                continue
            publisher.publish(roslibpy.Message(twist(v, w)))
            self.stats.sent += 1

    def poses(self) -> dict[str, Pose]:
        with self._lock:
            return dict(self._poses)

    def poll(self, timeout: float = 0.0) -> None:
        """Wait up to ``timeout`` [s] for a new pose (they arrive on roslibpy's thread)."""
        if timeout > 0:
            with self._arrived:
                self._arrived.wait(timeout)

    def stop_all(self) -> None:
        if self._ros is None:
            return
        for _ in range(STOP_REPEATS):
            self.send({rid: (0.0, 0.0) for rid in self.robot_ids})

    def close(self) -> None:
        ros, self._ros = self._ros, None
        if ros is None:
            return
        for subscriber in self._subscribers:
            subscriber.unsubscribe()
        for publisher in self._publishers.values():
            publisher.unadvertise()
        self._subscribers, self._publishers = [], {}
        try:
            ros.close()
        except Exception as err:
            raise HardwareError(f"closing the rosbridge connection failed: {err}") from None

    def __enter__(self) -> "RosbridgeLink":
        self.connect()
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # --------------------------------------------------------------- helpers
    def _callback_for(self, robot_id: str) -> Callable[[Any], None]:
        def on_odometry(message: Any) -> None:
            pose = pose_of_odometry(message)
            with self._arrived:
                self.stats.received += 1
                if pose is None:
                    self.stats.dropped_malformed += 1
                    return
                x, y, heading, stamp = pose
                if stamp is not None:
                    last = self._last_stamp.get(robot_id)
                    if last is not None and stamp < last:
                        self.stats.dropped_stale_seq += 1
                        return
                    self._last_stamp[robot_id] = stamp
                self._poses[robot_id] = Pose(x, y, heading, self.clock())
                self._arrived.notify_all()
        return on_odometry
