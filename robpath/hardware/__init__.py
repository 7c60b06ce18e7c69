"""Real-robot links behind one protocol (no Qt): connect, send commands, read poses, watchdog.

``link`` defines the protocol every link follows, ``config`` reads a scenario's ``hardware:`` section, ``udp`` and
``rosbridge`` are the two links, ``realmode`` drives a Simulation from measured poses, and ``emulator`` stands in
for real robots on the UDP protocol. Importing this package opens no socket and imports no optional dependency.
"""

from robpath.hardware.link import LinkStats, Pose, RobotLink
from robpath.model.hardware import HardwareConfig

__all__ = ["HardwareConfig", "LinkStats", "Pose", "RobotLink"]
