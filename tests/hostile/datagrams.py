"""Generated attacks on the UDP link, each with the counter it must land in: spoofed, replayed, malformed,
oversized and absurd datagrams sent from 127.0.0.1 to a signed link that drives five robots."""

from __future__ import annotations

import json

from robpath.hardware import wire

KEY = b"hostile-suite-key-0123456789"
OTHER_KEY = b"a-guess-at-the-key-00000"


def attacks(rid: str, seq: int, captured: bytes):
    """(name, sent from "robot" or "stranger", datagram, the counter it must raise or None if believed, and
    whether the robot's state must end "implausible").

    seq : the robot's next free seq; captured : a valid datagram the robot sent earlier (for replays).
    """
    big = 10 ** 15
    signed = lambda x, y, s, key=KEY, r=rid: wire.encode("pose", r, s, (x, y, 0.0), key)  # noqa: E731
    body = json.dumps({"type": "pose", "id": rid, "seq": big, "x": 6.5, "y": 2.0, "heading": 0}).encode()
    return [
        ("unsigned pose at the target, huge seq", "stranger", body, "dropped_bad_mac", False),
        ("unsigned pose from the robot's own address", "robot", body, "dropped_bad_mac", False),
        ("pose signed with a guessed key", "stranger", signed(6.5, 2.0, big, OTHER_KEY), "dropped_bad_mac", False),
        ("valid MAC, body altered", "robot", signed(1.5, 2.0, seq).replace(b'"x":1.5', b'"x":6.5'),
         "dropped_bad_mac", False),
        ("MAC without a body", "stranger", wire.sign(KEY, b""), "dropped_bad_mac", False),
        ("replay from a stranger", "stranger", captured, "dropped_wrong_sender", False),
        ("replay from the robot's address", "robot", captured, "dropped_stale_seq", False),
        ("signed pose from a stranger", "stranger", signed(6.5, 2.0, big), "dropped_wrong_sender", False),
        ("signed pose for an unknown robot", "stranger", signed(1.0, 1.0, 1, r="ghost"), "dropped_unknown_id", False),
        ("signed garbage body", "robot", wire.sign(KEY, b"{not json") + b" {not json", "dropped_malformed", False),
        ("signed NaN", "robot", (lambda b: wire.sign(KEY, b) + b" " + b)(
            json.dumps({"type": "pose", "id": rid, "seq": seq, "x": float("nan"), "y": 0, "heading": 0}).encode()),
         "dropped_malformed", False),
        ("oversized", "stranger", b"x" * 5000, "dropped_oversized", False),
        ("empty", "stranger", b"", "dropped_bad_mac", False),
        ("signed command sent to RobPath", "robot", wire.encode("cmd", rid, seq, (1.0, 0.0), KEY),
         "dropped_malformed", False),
        # last: believed by the link (signed, fresh, from the robot), refused by the plausibility check
        ("signed pose at x = 1e155 from the robot", "robot", signed(1e155, 2.0, seq + 1), None, True),
    ]
