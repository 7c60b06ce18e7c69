"""The UDP protocol's datagrams: signing, encoding, strict decoding and the per-sender sequence filter.

The body of a datagram is one UTF-8 JSON object. Robots send ``{"type": "pose", "id", "seq", "x", "y",
"heading"}`` (m, m, deg); RobPath sends ``{"type": "cmd", "id", "seq", "v", "w"}`` (m/s, deg/s). With a shared
key the datagram is ``MAC + " " + body``, where MAC is the 64 lowercase hex digits of HMAC-SHA256(key, body): the
type, id and seq are inside what the MAC covers, so a datagram cannot be forged, altered or passed off as
another robot's, and a replay carries a seq already seen. Without a key (``insecure: true``) the datagram is the
body alone. At most MAX_DATAGRAM bytes either way. Unknown extra fields are ignored so that either side may add
some later; everything else that does not fit is refused with a reason, never an exception.
"""

from __future__ import annotations

import hashlib
import hmac
import json
import math
from dataclasses import dataclass
from typing import Any

MAX_DATAGRAM = 1024          # [bytes] larger datagrams are dropped unread
RECV_BUFFER = MAX_DATAGRAM + 1   # one byte more than allowed, so an oversized datagram shows itself by its length
MAX_SEQ = 2 ** 53 - 1        # the largest integer every JSON implementation reads exactly
MAX_ID_LENGTH = 64           # [characters]

MAC_LENGTH = 64             # [characters] hex digits of an HMAC-SHA256
MALFORMED = "malformed"
OVERSIZED = "oversized"
BAD_MAC = "bad-mac"          # unsigned, signed with another key, or altered on the way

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


def sign(key: bytes, body: bytes) -> bytes:
    """The MAC of ``body``: HMAC-SHA256 under ``key`` as 64 lowercase hex digits (ASCII bytes)."""
    return hmac.new(key, body, hashlib.sha256).hexdigest().encode("ascii")


def decode(data: bytes, kind: str, key: bytes | None = None) -> Message | str:
    """The message in ``data`` if it is a valid datagram of ``kind`` (signed under ``key`` when one is given),
    else the reason: MALFORMED, OVERSIZED or BAD_MAC."""
    if len(data) > MAX_DATAGRAM:
        return OVERSIZED
    if key is not None:
        mac, body = data[:MAC_LENGTH], data[MAC_LENGTH + 1:]
        if data[MAC_LENGTH:MAC_LENGTH + 1] != b" " or not hmac.compare_digest(mac, sign(key, body)):
            return BAD_MAC
        data = body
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


def encode(kind: str, robot_id: str, seq: int, values: tuple[float, ...], key: bytes | None = None) -> bytes:
    """One datagram, signed under ``key`` when one is given; floats are rounded to 6 decimals (µm, µdeg), far
    below any robot's precision."""
    fields: dict[str, Any] = {"type": kind, "id": robot_id, "seq": seq}
    for name, value in zip(FIELDS[kind], values):
        fields[name] = round(float(value), 6)
    body = json.dumps(fields, separators=(",", ":")).encode("utf-8")
    return body if key is None else sign(key, body) + b" " + body


def first_seq(clock=None) -> int:
    """A starting seq above any an earlier run can have used: microseconds since 1970 (below MAX_SEQ until the
    year 2255). With a key, seqs never restart, so a restarted sender must start above its last run."""
    import time

    return int((time.time() if clock is None else clock()) * 1e6)


class SequenceFilter:
    """Accepts a sender's message only if its seq is above the last one accepted from that sender.

    A sender silent for longer than ``restart_after`` [s] may start again from any seq (a rebooted robot, a
    restarted RobPath), so a reboot never locks a robot out. That window is also one for replays, so signed links
    use ``restart_after=None``: never (their senders start from ``first_seq``).
    """

    def __init__(self, restart_after: float | None):
        self.restart_after = math.inf if restart_after is None else float(restart_after)
        self._last: dict[str, tuple[int, float]] = {}

    def accept(self, sender: str, seq: int, now: float) -> bool:
        last = self._last.get(sender)
        if last is not None and seq <= last[0] and not now - last[1] > self.restart_after:
            return False
        self._last[sender] = (seq, now)
        return True
