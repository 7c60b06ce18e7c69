"""Importing every non-GUI package leaves Qt out: checked in a fresh interpreter."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

PROBE = """
import importlib, importlib.util, sys
modules = ["robpath", "robpath.model", "robpath.model.shapes", "robpath.model.placement", "robpath.io",
           "robpath.cli"]
for optional in ["robpath.engine", "robpath.hardware"]:
    if importlib.util.find_spec(optional) is not None:
        modules.append(optional)
for name in modules:
    importlib.import_module(name)
qt = sorted(m for m in sys.modules if m.startswith("PySide6"))
print("imported:", ", ".join(modules))
print("qt:", ", ".join(qt))
sys.exit(1 if qt else 0)
"""


def test_non_gui_modules_do_not_import_qt():
    result = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, cwd=REPO, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "robpath.io" in result.stdout
