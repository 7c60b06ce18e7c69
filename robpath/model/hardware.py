"""The scenario's ``hardware:`` section: which link, which addresses, which timeouts; parsed and validated here.

The YAML loader hands the section over as a plain mapping; ``HardwareConfig.from_mapping`` refuses unknown keys
(with a suggestion), wrong types and non-finite numbers with a ScenarioError whose path names the key.
"""

from __future__ import annotations

import difflib
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping

from robpath.errors import HardwareError, ScenarioError

LINKS = ("udp", "rosbridge")
DEFAULT_HOST = "127.0.0.1"    # loopback unless the file says otherwise: a robot link is never exposed by default
DEFAULT_PORT = 47800          # RobPath's UDP port when ``bind`` gives none
DEFAULT_ROSBRIDGE_PORT = 9090  # rosbridge_server's default
MIN_COMMANDS_PER_WATCHDOG = 2  # a robot must hear at least this many commands per watchdog period
KEYS = ("link", "bind", "server", "robots", "pose_timeout", "watchdog", "rate", "latency", "key", "key_file",
        "insecure")
MIN_KEY_LENGTH = 16           # [bytes] a shorter shared key is refused (a guessable key authenticates nothing)
MAX_KEY_LENGTH = 4096         # [bytes] a key file larger than this is not a key
INSECURE_WARNING = ("robpath: WARNING: hardware.insecure is true: robot datagrams are not authenticated, so anyone "
                    "who can reach the link's UDP port can drive the robots; give a shared key (hardware.key_file) "
                    "on any network you do not fully trust")
_NAMESPACE = re.compile(r"^/?[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*$")
_HOSTNAME = re.compile(r"^[A-Za-z0-9]([A-Za-z0-9.\-]*[A-Za-z0-9])?$")


@dataclass(frozen=True)
class HardwareConfig:
    """How RobPath reaches real robots.

    link : "udp" or "rosbridge"
    bind : (host, port) RobPath's UDP socket; port 0 lets the system choose (tests)
    server : (host, port) of the rosbridge WebSocket server
    robots : ((robot_id, where), ...) in file order; ``where`` is "host:port" for udp (commands go there before
        the robot's first pose) or a ROS namespace for rosbridge; robots not listed use their own id as the
        namespace (rosbridge) or are reached at the address their poses come from (udp)
    pose_timeout : [s] a robot whose latest pose is older than this is lost (a static obstacle)
    watchdog : [s] a robot that hears no command for this long stops by itself (the robot side's duty; the
        emulator does it)
    rate : [Hz] command rate; None means one command per simulation step (1 / sim.dt)
    latency : [s] the expected round trip from a robot measuring its pose to that robot executing the command
        planned from it; each measured pose is predicted forward over it with the commands already sent
        (0: poses are used as measured)
    key : the shared key written in the file (UDP); key_file : the file holding it, relative to the scenario's
        folder; insecure : True for the unauthenticated protocol (no key)
    secret : the key's bytes once read (``from_mapping`` with ``base``, or ``key`` itself); None until then
    """

    link: str = "udp"
    bind: tuple[str, int] = (DEFAULT_HOST, DEFAULT_PORT)
    server: tuple[str, int] = (DEFAULT_HOST, DEFAULT_ROSBRIDGE_PORT)
    robots: tuple[tuple[str, str], ...] = ()
    pose_timeout: float = 0.5
    watchdog: float = 0.5
    rate: float | None = None
    latency: float = 0.0
    key_file: str | None = None
    insecure: bool = False
    secret: bytes | None = field(default=None, repr=False)

    # ------------------------------------------------------------------ reading
    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any] | None, path: str = "hardware",
                     base: str | Path | None = None) -> "HardwareConfig":
        """Read the section; None or an empty mapping gives every default. Raises ScenarioError(path=...).

        base : the scenario's folder; when given, ``key_file`` is read from it (else only its form is checked).
        """
        if mapping is None:
            return cls()
        if not isinstance(mapping, Mapping):
            raise ScenarioError(f"expected a mapping of {', '.join(KEYS)}, got {_describe(mapping)}", path=path)
        for key in mapping:
            if key not in KEYS:
                raise ScenarioError(f"unknown key {key!r}{_did_you_mean(str(key), KEYS)}; expected one of "
                                    f"{', '.join(KEYS)}", path=f"{path}.{key}")
        values: dict[str, Any] = {}
        link = mapping.get("link", "udp")
        if link not in LINKS:
            raise ScenarioError(f"expected one of {', '.join(LINKS)}, got {_describe(link)}"
                                f"{_did_you_mean(str(link), LINKS)}", path=f"{path}.link")
        values["link"] = link
        if mapping.get("bind") is not None:
            values["bind"] = parse_address(mapping["bind"], f"{path}.bind", DEFAULT_PORT, allow_port_zero=True)
        if mapping.get("server") is not None:
            values["server"] = parse_address(mapping["server"], f"{path}.server", DEFAULT_ROSBRIDGE_PORT)
        values["robots"] = _robots(mapping.get("robots"), f"{path}.robots", link)
        for key in ("pose_timeout", "watchdog"):
            if mapping.get(key) is not None:
                values[key] = _positive(mapping[key], f"{path}.{key}", "[s]")
        if mapping.get("latency") is not None:
            values["latency"] = _non_negative(mapping["latency"], f"{path}.latency", "[s]")
        if mapping.get("rate") is not None:
            values["rate"] = _positive(mapping["rate"], f"{path}.rate", "[Hz]")
        values.update(_trust(mapping, path, link, base))
        config = cls(**values)
        if config.rate is not None:
            config.check_rate(config.rate, f"{path}.rate")
        return config

    # ------------------------------------------------------------------ using
    def link_key(self) -> bytes | None:
        """The shared key the UDP link signs and checks with; None in insecure mode. Raises HardwareError when
        the section names no key (and is not insecure) or its key file was not read."""
        if self.insecure:
            return None
        if self.secret is not None:
            return self.secret
        if self.key_file is not None:
            raise HardwareError(f"hardware.key_file {self.key_file!r} was not read: the scenario's folder is "
                                f"unknown (open the scenario from a file)")
        raise HardwareError("the UDP link needs a shared key: set hardware.key_file (a file beside the scenario "
                            "holding at least 16 random characters, the same on every robot) or hardware.key; "
                            "hardware.insecure: true runs the old unauthenticated protocol")

    def robot_map(self) -> dict[str, str]:
        """{robot_id: "host:port" or namespace} of the robots the file lists."""
        return dict(self.robots)

    def namespace_of(self, robot_id: str) -> str:
        """The ROS namespace of a robot, without slashes at either end (its id unless the file says otherwise)."""
        return self.robot_map().get(robot_id, robot_id).strip("/")

    def addresses(self) -> dict[str, tuple[str, int]]:
        """{robot_id: (host, port)} of the robots with a configured UDP address."""
        if self.link != "udp":
            return {}
        return {rid: parse_address(where, f"hardware.robots.{rid}", None) for rid, where in self.robots}

    def command_rate(self, dt: float) -> float:
        """The command rate [Hz]: ``rate`` or one command per simulation step of ``dt`` [s]."""
        rate = self.rate if self.rate is not None else 1.0 / dt
        self.check_rate(rate, "hardware.rate")
        return rate

    def check_rate(self, rate: float, path: str) -> None:
        if rate * self.watchdog < MIN_COMMANDS_PER_WATCHDOG:
            raise ScenarioError(
                f"a command rate of {rate:g} Hz sends fewer than {MIN_COMMANDS_PER_WATCHDOG} commands per watchdog "
                f"period of {self.watchdog:g} s, so robots would stop between commands; raise rate to at least "
                f"{MIN_COMMANDS_PER_WATCHDOG / self.watchdog:g} Hz or lengthen watchdog", path=path)

    def check_robots(self, robot_ids: Iterable[str]) -> None:
        """Refuse robots listed in ``robots`` that the scenario does not have (a typo would leave one unmapped)."""
        known = list(robot_ids)
        for rid, _ in self.robots:
            if rid not in known:
                raise ScenarioError(f"no robot {rid!r} in the scenario{_did_you_mean(rid, known)}; the robots are "
                                    f"{_short_list(known)}", path=f"hardware.robots.{rid}")


def parse_address(value: Any, path: str, default_port: int | None, allow_port_zero: bool = False
                  ) -> tuple[str, int]:
    """ "host:port", "host" (default_port; None: a port is required), "[v6]:port" or a port number alone
    (host 127.0.0.1) → (host, port).

    Parameters
    ----------
    value : str or int
        The address as written in the file.
    path : str
        The key's path, for messages.
    default_port : int or None
        The port of an address without one; None: a port is required.
    allow_port_zero : bool
        Whether port 0 (any free port) is accepted.

    Returns
    -------
    (str, int)
        Host and port.

    Raises
    ------
    ScenarioError
        Naming ``path``, for an address that cannot be read.

    Examples
    --------
    >>> parse_address("10.0.0.2:9000", "hardware.address", None)
    ('10.0.0.2', 9000)
    >>> parse_address(9000, "hardware.address", None)
    ('127.0.0.1', 9000)
    """
    if type(value) is int:
        host, port_text = DEFAULT_HOST, str(value)
    elif isinstance(value, str) and value.strip():
        text = value.strip()
        if text.startswith("["):
            host, _, rest = text[1:].partition("]")
            port_text = rest[1:] if rest.startswith(":") else (str(default_port) if not rest else rest)
        elif text.count(":") == 1:
            host, port_text = text.split(":")
        elif ":" not in text:
            host, port_text = text, str(default_port)
            if default_port is None:
                raise ScenarioError(f"expected \"host:port\" with a port, got {value!r}", path=path)
        else:
            raise ScenarioError(f"expected \"host:port\" (an IPv6 host in brackets, \"[::1]:9000\"), got {value!r}",
                                path=path)
        if not host or not (_HOSTNAME.match(host) or ":" in host):
            raise ScenarioError(f"expected \"host:port\" with a host name or IP address, got {value!r}", path=path)
    else:
        raise ScenarioError(f"expected \"host:port\", for example \"127.0.0.1:{default_port or 9000}\", "
                            f"got {_describe(value)}", path=path)
    low = 0 if allow_port_zero else 1
    if not port_text.isdigit() or not low <= int(port_text) <= 65535:
        raise ScenarioError(f"expected a port number {low}..65535, got {port_text!r} in {value!r}", path=path)
    return host, int(port_text)


def _robots(value: Any, path: str, link: str) -> tuple[tuple[str, str], ...]:
    if value is None:
        return ()
    if not isinstance(value, Mapping):
        what = '"host:port"' if link == "udp" else "namespace"
        raise ScenarioError(f"expected a mapping robot_id: {what}, got {_describe(value)}", path=path)
    out = []
    for rid, where in value.items():
        entry = f"{path}.{rid}"
        if not isinstance(rid, str) or not rid:
            raise ScenarioError(f"expected robot ids as keys, got {_describe(rid)}", path=entry)
        if where is None:
            continue
        if link == "udp":
            host, port = parse_address(where, entry, None)
            where = f"[{host}]:{port}" if ":" in host else f"{host}:{port}"
        elif not isinstance(where, str) or not _NAMESPACE.match(where):
            raise ScenarioError(f"expected a ROS namespace such as \"{rid}\" or \"/fleet/{rid}\" (letters, digits, "
                                f"_ and /), got {_describe(where)}", path=entry)
        out.append((rid, where))
    return tuple(out)


def _trust(mapping: Mapping[str, Any], path: str, link: str, base: str | Path | None) -> dict[str, Any]:
    """key, key_file and insecure, checked: at most one way of giving the key, none with insecure, UDP only."""
    given = [k for k in ("key", "key_file") if mapping.get(k) is not None]
    insecure = mapping.get("insecure", False)
    if insecure is None:
        insecure = False
    if not isinstance(insecure, bool):
        raise ScenarioError(f"expected true or false, got {_describe(insecure)}", path=f"{path}.insecure")
    if len(given) == 2:
        raise ScenarioError("give the shared key once: key or key_file, not both", path=f"{path}.key")
    if given and insecure:
        raise ScenarioError("insecure: true turns authentication off, but a key is given; remove one of them",
                            path=f"{path}.insecure")
    if (given or insecure) and link != "udp":
        name = given[0] if given else "insecure"
        raise ScenarioError("applies to the UDP link only; a rosbridge link is restricted by the network "
                            "instead (see docs/hardware.md, Trust and networks)", path=f"{path}.{name}")
    out: dict[str, Any] = {"insecure": insecure}
    if "key" in given:
        key = mapping["key"]
        if not isinstance(key, str):
            raise ScenarioError(f"expected the shared key as a string, got {_describe(key)}", path=f"{path}.key")
        out["secret"] = _check_key(key.strip().encode("utf-8"), f"{path}.key", "the key")
    if "key_file" in given:
        name = mapping["key_file"]
        if not isinstance(name, str) or not name.strip():
            raise ScenarioError(f"expected a file name, relative to the scenario's folder, got {_describe(name)}",
                                path=f"{path}.key_file")
        out["key_file"] = name
        if base is not None:
            out["secret"] = read_key_file(Path(base) / name, f"{path}.key_file")
    return out


def read_key_file(file: Path, path: str = "hardware.key_file") -> bytes:
    """The shared key in ``file``: its content without surrounding white space.

    Parameters
    ----------
    file : Path
        The key file.
    path : str
        The scenario field a ScenarioError names.

    Returns
    -------
    bytes
        The key; a ScenarioError when the file cannot be read, is too large or holds too short a key.

    Examples
    --------
    >>> import tempfile, os
    >>> with tempfile.NamedTemporaryFile("wb", suffix=".key", delete=False) as f:
    ...     _ = f.write(b"0123456789abcdef0123456789abcdef  ")
    >>> read_key_file(Path(f.name))
    b'0123456789abcdef0123456789abcdef'
    >>> os.unlink(f.name)
    """
    try:
        with open(file, "rb") as handle:
            data = handle.read(MAX_KEY_LENGTH + 1)
    except OSError as err:
        raise ScenarioError(f"cannot read the key file {str(file)!r}: {err.strerror or err}", path=path) from None
    if len(data) > MAX_KEY_LENGTH:
        raise ScenarioError(f"the key file {str(file)!r} is larger than {MAX_KEY_LENGTH} bytes; it must hold "
                            f"only the key", path=path)
    return _check_key(data.strip(), path, f"the key file {str(file)!r}")


def _check_key(key: bytes, path: str, what: str) -> bytes:
    if len(key) < MIN_KEY_LENGTH:
        raise ScenarioError(f"{what} holds {len(key)} bytes; a shared key needs at least {MIN_KEY_LENGTH} "
                            f"(make one with: python -c \"import secrets; print(secrets.token_hex(32))\")",
                            path=path)
    return key


def _positive(value: Any, path: str, unit: str) -> float:
    if type(value) not in (int, float):
        raise ScenarioError(f"expected a number > 0 {unit}, got {_describe(value)}", path=path)
    if not math.isfinite(value) or value <= 0:
        raise ScenarioError(f"expected a finite number > 0 {unit}, got {value!r}", path=path)
    return float(value)


def _non_negative(value: Any, path: str, unit: str) -> float:
    if type(value) not in (int, float):
        raise ScenarioError(f"expected a number >= 0 {unit}, got {_describe(value)}", path=path)
    if not math.isfinite(value) or value < 0:
        raise ScenarioError(f"expected a finite number >= 0 {unit}, got {value!r}", path=path)
    return float(value)


def _describe(value: Any) -> str:
    if isinstance(value, str):
        return repr(value)
    if value is None:
        return "null"
    if isinstance(value, bool):
        return f"{str(value).lower()} (a boolean)"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, (list, tuple)):
        return "a list"
    return f"{value!r} ({type(value).__name__})"


def _did_you_mean(word: str, choices: Iterable[str]) -> str:
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _short_list(items: list[str], limit: int = 8) -> str:
    shown = ", ".join(items[:limit])
    return shown + (f", ... ({len(items)} in all)" if len(items) > limit else "")
