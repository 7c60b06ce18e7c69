"""The UDP protocol's datagrams: encoding, strict decoding and the per-sender sequence filter.

One datagram is one UTF-8 JSON object of at most MAX_DATAGRAM bytes. Robots send
``{"type": "pose", "id", "seq", "x", "y", "heading"}`` (m, m, deg); RobPath sends
``{"type": "cmd", "id", "seq", "v", "w"}`` (m/s, deg/s). Unknown extra fields are ignored so that either side
may add some later; everything else that does not fit is refused with a reason, never an exception.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

MAX_DATAGRAM = 1024          # [bytes] larger datagrams are dropped unread
RECV_BUFFER = MAX_DATAGRAM + 1   # one byte more than allowed, so an oversized datagram shows itself by its length
MAX_SEQ = 2 ** 53 - 1        # the largest integer every JSON implementation reads exactly
MAX_ID_LENGTH = 64           # [characters]

MALFORMED = "malformed"
OVERSIZED = "oversized"

FIELDS = {
    "pose": ("x", "y", "heading"),
    "cmd": ("v", "w"),
}


@dataclass(frozen=True)
class Message:
    """A decoded datagram: kind "pose" (values x [m], y [m], heading [deg]) or "cmd" (v [m/s], w [deg/s])."""

    kind: str
    id: str
    seq: int
    values: tuple[float, ...]


def _refuse_constant(name: str):
    raise ValueError(f"non-finite number {name}")


def decode(data: bytes, kind: str) -> Message | str:
    """The message in ``data`` if it is a valid datagram of ``kind``, else the reason: MALFORMED or OVERSIZED."""
    if len(data) > MAX_DATAGRAM:
        return OVERSIZED
    try:
        obj = json.loads(data.decode("utf-8"), parse_constant=_refuse_constant)
    except (ValueError, RecursionError):      # UnicodeDecodeError and JSONDecodeError are ValueErrors
        return MALFORMED
    if not isinstance(obj, dict) or obj.get("type") != kind:
        return MALFORMED
    robot_id, seq = obj.get("id"), obj.get("seq")
    if not isinstance(robot_id, str) or not 0 < len(robot_id) <= MAX_ID_LENGTH:
        return MALFORMED
    if type(seq) is not int or not 0 <= seq <= MAX_SEQ:
        return MALFORMED
    values = []
    for name in FIELDS[kind]:
        value = obj.get(name)
        if type(value) not in (int, float) or not math.isfinite(value):
            return MALFORMED
        values.append(float(value))
    return Message(kind, robot_id, seq, tuple(values))


def encode(kind: str, robot_id: str, seq: int, values: tuple[float, ...]) -> bytes:
    """One datagram; floats are rounded to 6 decimals (µm, µdeg), far below any robot's precision."""
    body: dict[str, Any] = {"type": kind, "id": robot_id, "seq": seq}
    for name, value in zip(FIELDS[kind], values):
        body[name] = round(float(value), 6)
    return json.dumps(body, separators=(",", ":")).encode("utf-8")


class SequenceFilter:
    """Accepts a sender's message only if its seq is above the last one accepted from that sender.

    A sender silent for longer than ``restart_after`` [s] may start again from any seq (a rebooted robot, a
    restarted RobPath), so a reboot never locks a robot out.
    """

    def __init__(self, restart_after: float):
        self.restart_after = float(restart_after)
        self._last: dict[str, tuple[int, float]] = {}

    def accept(self, sender: str, seq: int, now: float) -> bool:
        last = self._last.get(sender)
        if last is not None and seq <= last[0] and now - last[1] <= self.restart_after:
            return False
        self._last[sender] = (seq, now)
        return True
