"""Test-wide settings: Qt runs offscreen, before any QApplication exists; a technique plug-in to install."""

import importlib
import os
import sys
from pathlib import Path

import pytest

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")


# --- a technique plug-in from outside RobPath: a package and its .dist-info with an entry point --------------------
PLUGIN_SOURCE = '''"""A technique from another package: steer by the attraction alone."""

from robpath.techniques import Technique


class StraightLine(Technique):
    name = "straight-line"
    summary = "steers by the attraction alone (a plug-in)"
    repulsion = "classic"
    modes = (("far", "#123456"), ("near", "#abcdef"))     # modes of its own: within 5 m of the target or not

    def steer_force(self, sim, ctx):
        self.mode[:] = ctx.rho_g < 5.0
        return ctx.attractive
'''


def _write_plugin(site: Path, package: str = "robpath_plugin_demo", source: str = PLUGIN_SOURCE,
                 entry: str = "straight-line = robpath_plugin_demo:StraightLine") -> Path:
    """An installed-looking distribution in ``site``: the package and a .dist-info naming its entry point."""
    (site / package).mkdir(parents=True)
    (site / package / "__init__.py").write_text(source, encoding="utf-8")
    info = site / f"{package}-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {package}\nVersion: 0.1\n", encoding="utf-8")
    (info / "entry_points.txt").write_text(f"[robpath.techniques]\n{entry}\n", encoding="utf-8")
    return site


@pytest.fixture
def write_plugin():
    """``write_plugin(site, package=..., source=..., entry=...)``: a package and its .dist-info in ``site``."""
    return _write_plugin


@pytest.fixture
def technique_registry():
    """The technique registry as the test leaves it is put back afterwards, and it reads the entry points
    afresh for the test."""
    from robpath.engine import techniques as registry

    registry._load()
    saved = dict(registry._REGISTRY)
    registry._loaded = False
    yield registry
    registry._REGISTRY.clear()
    registry._REGISTRY.update(saved)
    registry._loaded = True


@pytest.fixture
def plugin_on_path(tmp_path, monkeypatch, technique_registry):
    """The demo plug-in installed on sys.path for this test (and removed afterwards)."""
    site = _write_plugin(tmp_path / "site")
    monkeypatch.syspath_prepend(str(site))
    importlib.invalidate_caches()
    yield site
    sys.modules.pop("robpath_plugin_demo", None)


def pytest_ignore_collect(collection_path):
    """A conftest.py is not a module of doctests: with ``--doctest-modules`` pytest would import each one again
    under the one name ``conftest``, and two of them (tests/hardware, tests/hostile) collide when run together."""
    if collection_path.name == "conftest.py":
        return True
    return None
