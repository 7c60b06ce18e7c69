"""No Qt outside ``robpath/gui/``: every other module of the package, imported in a fresh interpreter, leaves
PySide6 out of ``sys.modules``.

The modules are found by walking the package with pkgutil, so a new module is checked without editing this test.
Two more tests show the check can fail: the walker finds every source file outside ``gui/``, and a copy of the
package with one Qt import added in a new engine module is refused.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

# Walks the ``robpath`` package that the interpreter imports and imports every module outside robpath.gui (but the
# ``__main__`` modules, which run the program), then prints what it imported and which PySide6 modules got loaded.
PROBE = """
import importlib, json, pkgutil, sys
import robpath
names = []
def walk(package):
    # pkgutil.walk_packages would import robpath.gui to look inside it: descend by hand, around gui
    names.append(package.__name__)
    for info in pkgutil.iter_modules(package.__path__, package.__name__ + "."):
        if info.name == "robpath.gui" or info.name.endswith(".__main__"):
            continue
        module = importlib.import_module(info.name)
        if info.ispkg:
            walk(module)
        else:
            names.append(info.name)
walk(robpath)
qt = sorted(m for m in sys.modules if m == "PySide6" or m.startswith("PySide6."))
print(json.dumps({"package": robpath.__path__[0], "imported": names, "qt": qt}))
"""


def _probe(cwd: Path, env: dict | None = None) -> dict:
    result = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, cwd=cwd, env=env,
                            timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    return json.loads(result.stdout.splitlines()[-1])


def _source_modules(package_dir: Path) -> set[str]:
    """Dotted names of the .py files under package_dir outside gui/ (packages by their __init__)."""
    names = set()
    for path in package_dir.rglob("*.py"):
        parts = path.relative_to(package_dir.parent).with_suffix("").parts
        if parts[1:2] == ("gui",) or parts[-1] == "__main__" or "__pycache__" in parts:
            continue
        names.add(".".join(parts[:-1] if parts[-1] == "__init__" else parts))
    return names


def test_non_gui_modules_do_not_import_qt():
    found = _probe(REPO)
    assert Path(found["package"]) == REPO / "robpath"
    assert found["qt"] == [], f"Qt imported outside robpath/gui/: {found['qt']}"
    assert {"robpath.cli", "robpath.engine.simulation", "robpath.plots.field_plot", "robpath.hardware.udp"} \
        <= set(found["imported"])


def test_the_walk_imports_every_module_outside_gui():
    found = _probe(REPO)
    assert set(found["imported"]) == _source_modules(REPO / "robpath")
    assert not any(name.startswith("robpath.gui") for name in found["imported"])


def test_a_qt_import_in_a_new_engine_module_is_caught(tmp_path):
    shutil.copytree(REPO / "robpath", tmp_path / "robpath", ignore=shutil.ignore_patterns("__pycache__"))
    (tmp_path / "robpath" / "engine" / "qt_probe.py").write_text("import PySide6.QtCore  # noqa: F401\n")
    env = dict(os.environ, PYTHONPATH=str(tmp_path))
    found = _probe(tmp_path, env)
    assert Path(found["package"]) == tmp_path / "robpath"
    assert "robpath.engine.qt_probe" in found["imported"]
    assert "PySide6.QtCore" in found["qt"]
