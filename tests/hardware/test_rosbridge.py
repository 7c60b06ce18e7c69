"""The rosbridge link against a tiny rosbridge v2 server (JSON over a WebSocket on 127.0.0.1, port 0)."""

from __future__ import annotations

import asyncio
import json
import math
import threading

import pytest
from helpers import wait_until

from robpath.hardware.rosbridge import pose_of_odometry, twist, yaw_of

roslibpy = pytest.importorskip("roslibpy", reason="the rosbridge link needs roslibpy (pip install robpath[ros])")
websockets_server = pytest.importorskip("websockets.asyncio.server",
                                        reason="the test's rosbridge server needs websockets >= 13")


class TinyRosbridge:
    """Handles advertise, unadvertise, subscribe, unsubscribe and publish; records what clients publish and
    forwards what the test publishes to the subscribers of that topic."""

    def __init__(self):
        self.published: dict[str, list[dict]] = {}
        self.advertised: dict[str, str] = {}
        self.subscribed: dict[str, str] = {}
        self.clients: set = set()
        self.lock = threading.Lock()
        self.loop = asyncio.new_event_loop()
        self.ready = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()
        if not self.ready.wait(30):
            raise AssertionError("the test rosbridge server did not start")

    def _run(self):
        asyncio.set_event_loop(self.loop)
        self.server = self.loop.run_until_complete(self._serve())
        self.port = self.server.sockets[0].getsockname()[1]
        self.ready.set()
        self.loop.run_forever()
        self.server.close()
        self.loop.run_until_complete(self.server.wait_closed())
        self.loop.run_until_complete(self.loop.shutdown_asyncgens())
        self.loop.close()

    async def _serve(self):
        return await websockets_server.serve(self._client, "127.0.0.1", 0)

    async def _client(self, connection):
        self.clients.add(connection)
        try:
            async for text in connection:
                op = json.loads(text)
                with self.lock:
                    if op["op"] == "advertise":
                        self.advertised[op["topic"]] = op["type"]
                    elif op["op"] == "subscribe":
                        self.subscribed[op["topic"]] = op["type"]
                    elif op["op"] == "unsubscribe":
                        self.subscribed.pop(op["topic"], None)
                    elif op["op"] == "publish":
                        self.published.setdefault(op["topic"], []).append(op["msg"])
        except Exception:          # a client going away mid-frame ends only its own handler
            pass
        finally:
            self.clients.discard(connection)

    def publish(self, topic: str, msg: dict) -> None:
        text = json.dumps({"op": "publish", "topic": topic, "msg": msg})

        async def send_all():
            for connection in list(self.clients):
                await connection.send(text)
        asyncio.run_coroutine_threadsafe(send_all(), self.loop).result(10)

    def messages(self, topic: str) -> list[dict]:
        with self.lock:
            return list(self.published.get(topic, []))

    def close(self):
        self.loop.call_soon_threadsafe(self.loop.stop)
        self.thread.join(30)


def odometry(x, y, yaw, sec):
    return {"header": {"stamp": {"sec": sec, "nanosec": 0}, "frame_id": "odom"}, "child_frame_id": "base_link",
            "pose": {"pose": {"position": {"x": x, "y": y, "z": 0.0},
                              "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2), "w": math.cos(yaw / 2)}},
                     "covariance": [0.0] * 36},
            "twist": {"twist": {"linear": {"x": 0.0, "y": 0.0, "z": 0.0},
                                "angular": {"x": 0.0, "y": 0.0, "z": 0.0}}, "covariance": [0.0] * 36}}


@pytest.fixture
def server():
    bridge = TinyRosbridge()
    yield bridge
    bridge.close()


def test_twists_reach_cmd_vel_and_odometry_reaches_the_poses(server):
    from robpath.hardware.rosbridge import RosbridgeLink

    link = RosbridgeLink(["r1", "r2"], ("127.0.0.1", server.port), namespaces={"r2": "/fleet/b"})
    try:
        link.connect()
        wait_until(lambda: {"/r1/odom", "/fleet/b/odom"} <= set(server.subscribed)
                   and {"/r1/cmd_vel", "/fleet/b/cmd_vel"} <= set(server.advertised), 30, "the link's topics")
        assert server.subscribed["/r1/odom"] == "nav_msgs/Odometry"
        assert server.advertised["/r1/cmd_vel"] == "geometry_msgs/Twist"

        link.send({"r1": (0.5, 90.0), "r2": (-0.25, -45.0)})
        first = wait_until(lambda: server.messages("/r1/cmd_vel"), 30, "a Twist on /r1/cmd_vel")[0]
        assert first["linear"]["x"] == 0.5 and first["angular"]["z"] == pytest.approx(math.pi / 2)
        second = wait_until(lambda: server.messages("/fleet/b/cmd_vel"), 30, "a Twist on /fleet/b/cmd_vel")[0]
        assert second["linear"]["x"] == -0.25 and second["angular"]["z"] == pytest.approx(-math.pi / 4)

        server.publish("/r1/odom", odometry(1.5, -2.0, math.radians(30), sec=10))
        server.publish("/fleet/b/odom", odometry(3.0, 4.0, math.radians(-120), sec=10))
        poses = wait_until(lambda: len(p := link.poses()) == 2 and p, 30, "both robots' poses")
        assert (poses["r1"].x, poses["r1"].y) == (1.5, -2.0)
        assert poses["r1"].heading_deg == pytest.approx(30)
        assert poses["r2"].heading_deg == pytest.approx(-120)

        # an older stamp is stale, garbage is malformed; neither replaces the pose
        server.publish("/r1/odom", odometry(9.0, 9.0, 0.0, sec=5))
        server.publish("/r1/odom", {"pose": "nonsense"})
        wait_until(lambda: link.stats.dropped_stale_seq == 1 and link.stats.dropped_malformed == 1, 30,
                   "the stale and the malformed odometry to be counted")
        assert link.poses()["r1"].x == 1.5

        link.stop_all()
        wait_until(lambda: any(m["linear"]["x"] == 0 and m["angular"]["z"] == 0
                               for m in server.messages("/r1/cmd_vel")), 30, "a stop Twist")
    finally:
        link.close()


def test_message_conversions():
    assert yaw_of({"x": 0, "y": 0, "z": math.sin(0.5), "w": math.cos(0.5)}) == pytest.approx(1.0)
    assert twist(1.0, 180.0)["angular"]["z"] == pytest.approx(math.pi)
    assert twist(float("nan"), float("inf")) == twist(0.0, 0.0)
    assert pose_of_odometry({"pose": {"pose": {"position": {"x": float("nan"), "y": 0},
                                               "orientation": {"x": 0, "y": 0, "z": 0, "w": 1}}}}) is None
    assert pose_of_odometry(odometry(1, 2, 0, 3)) == (1.0, 2.0, 0.0, 3.0)
