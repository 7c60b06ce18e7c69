"""The hardware: section: defaults, accepted forms and refused values, and the shipped scenario's section."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from robpath.errors import ScenarioError
from robpath.model.hardware import DEFAULT_PORT, HardwareConfig

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "real_five_robots.yaml"


def test_defaults_stay_on_loopback():
    config = HardwareConfig.from_mapping(None)
    assert config == HardwareConfig.from_mapping({})
    assert config.link == "udp" and config.bind == ("127.0.0.1", DEFAULT_PORT)
    assert (config.pose_timeout, config.watchdog, config.rate, config.latency) == (0.5, 0.5, None, 0.0)
    assert config.command_rate(0.05) == 20.0
    assert config.namespace_of("r7") == "r7" and config.addresses() == {}


def test_accepted_forms():
    config = HardwareConfig.from_mapping({"link": "udp", "bind": "0.0.0.0:9000", "rate": 25, "latency": 0.2,
                                          "robots": {"r1": "192.168.1.21:9001", "r2": None}})
    assert config.bind == ("0.0.0.0", 9000) and config.rate == 25.0
    assert config.addresses() == {"r1": ("192.168.1.21", 9001)}
    assert HardwareConfig.from_mapping({"bind": "127.0.0.1"}).bind == ("127.0.0.1", DEFAULT_PORT)
    assert HardwareConfig.from_mapping({"bind": 0}).bind == ("127.0.0.1", 0)
    ros = HardwareConfig.from_mapping({"link": "rosbridge", "server": "10.0.0.5:9091", "robots": {"r1": "/tb3_0"}})
    assert ros.server == ("10.0.0.5", 9091) and ros.namespace_of("r1") == "tb3_0"
    assert ros.namespace_of("r2") == "r2"


@pytest.mark.parametrize("mapping, path, words", [
    ({"watchdg": 1}, "hardware.watchdg", "did you mean 'watchdog'"),
    ({"link": "udpp"}, "hardware.link", "did you mean 'udp'"),
    ("udp", "hardware", "expected a mapping"),
    ({"bind": "host:port"}, "hardware.bind", "port number"),
    ({"bind": "127.0.0.1:70000"}, "hardware.bind", "0..65535"),
    ({"bind": ["127.0.0.1", 9]}, "hardware.bind", "host:port"),
    ({"pose_timeout": "fast"}, "hardware.pose_timeout", "number > 0"),
    ({"watchdog": float("inf")}, "hardware.watchdog", "finite"),
    ({"rate": float("nan")}, "hardware.rate", "finite"),
    ({"rate": True}, "hardware.rate", "boolean"),
    ({"watchdog": -1}, "hardware.watchdog", "> 0"),
    ({"latency": -0.1}, "hardware.latency", ">= 0"),
    ({"rate": 2, "watchdog": 0.5}, "hardware.rate", "at least 4 Hz"),
    ({"robots": ["r1"]}, "hardware.robots", "mapping"),
    ({"robots": {"r1": "10.0.0.1"}}, "hardware.robots.r1", "with a port"),
    ({"link": "rosbridge", "robots": {"r1": "not a namespace"}}, "hardware.robots.r1", "ROS namespace"),
])
def test_refused_values_name_the_key(mapping, path, words):
    with pytest.raises(ScenarioError) as caught:
        HardwareConfig.from_mapping(mapping)
    assert caught.value.path == path
    assert words in str(caught.value)


def test_own_path_prefix_and_unknown_robots():
    with pytest.raises(ScenarioError) as caught:
        HardwareConfig.from_mapping({"rate": "x"}, path="site.hardware")
    assert caught.value.path == "site.hardware.rate"
    config = HardwareConfig.from_mapping({"robots": {"r11": "127.0.0.1:9"}})
    with pytest.raises(ScenarioError, match="did you mean 'r1'"):
        config.check_robots(["r1", "r2"])
    with pytest.raises(ScenarioError, match="watchdog"):
        HardwareConfig.from_mapping({"watchdog": 0.1}).command_rate(0.1)     # 10 Hz, 1 command per watchdog


def test_shipped_scenario_section_is_valid():
    data = yaml.safe_load(SCENARIO.read_text())
    config = HardwareConfig.from_mapping(data["hardware"])
    config.check_robots([r["id"] for r in data["robots"]])
    assert config.bind[0] == "127.0.0.1"


def test_shipped_scenario_loads_and_expands():
    from robpath.io import load_scenario
    from robpath.model.placement import expand_robots

    scenario = load_scenario(SCENARIO)
    config = HardwareConfig.from_mapping(scenario.hardware, base=SCENARIO.parent)
    assert len(config.link_key()) == 64
    assert [r.id for r in expand_robots(scenario)] == ["r1", "r2", "r3", "r4", "r5"]
