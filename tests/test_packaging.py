"""What the wheel carries: the license the metadata names, and only the data files the program loads.

The README's pictures (``assets/*.png``) are for readers of the repository; the program loads nothing from them,
so no package of the wheel maps onto ``assets/`` and no package-data pattern picks them up.
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CONFIG = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def packaged_data_files() -> set[Path]:
    """Every non-Python file setuptools' package-data patterns select, relative to the repository."""
    tool = CONFIG["tool"]["setuptools"]
    package_dir = tool.get("package-dir", {})
    patterns = tool.get("package-data", {})
    out: set[Path] = set()
    for package in tool["packages"]:
        folder = ROOT / package_dir.get(package, package.replace(".", "/"))
        for pattern in patterns.get(package, []) + patterns.get("*", []):
            out |= {p.relative_to(ROOT) for p in folder.glob(pattern) if p.is_file()}
    return out


def resource_packages() -> set[str]:
    """The packages the code opens data files from (``importlib.resources.files("robpath.…")``)."""
    found: set[str] = set()
    for source in (ROOT / "robpath").rglob("*.py"):
        found |= set(re.findall(r"files\(\s*[\"'](robpath[\w.]*)[\"']", source.read_text(encoding="utf-8")))
    return found


def test_license_file_matches_the_metadata():
    assert CONFIG["project"]["license"] == {"text": "MIT"}
    text = (ROOT / "LICENSE").read_text(encoding="utf-8")
    assert text.startswith("MIT License")
    assert "Copyright (c)" in text and "the RobPath contributors" in text


def test_readme_pictures_are_not_packaged():
    data = packaged_data_files()
    pictures = {p.relative_to(ROOT) for p in (ROOT / "assets").glob("*") if p.is_file()}
    assert pictures, "the README's pictures moved: update this test"
    assert not (data & pictures)
    assert not any(str(p).startswith("assets") for p in data)


def test_every_loaded_resource_is_packaged():
    loaded = resource_packages()
    assert "robpath.scenarios" in loaded         # the GUI opens the default scenario from there
    assert loaded <= set(CONFIG["tool"]["setuptools"]["packages"])
    data = {str(p) for p in packaged_data_files()}
    assert "scenarios/default.yaml" in data
    assert len([p for p in data if p.startswith("scenarios/") and p.endswith(".yaml")]) == \
        len(list((ROOT / "scenarios").glob("*.yaml")))
