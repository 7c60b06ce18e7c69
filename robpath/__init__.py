"""RobPath: navigate many mobile robots with potential fields.

The public API (``docs/api.md``): ``load_scenario``, ``parse_scenario``, ``save_scenario``, ``Scenario``,
``Simulation``, ``run_to_end``, the ``techniques`` package and ``sweep`` (call it to run a sweep file). They are imported on first use, so importing this
package stays cheap, has no side effects and does not import Qt (nor NumPy).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

__version__ = "0.1.0"

# public name → the module that defines it
_LAZY = {
    "load_scenario": "robpath.io",
    "parse_scenario": "robpath.io",
    "save_scenario": "robpath.io",
    "Scenario": "robpath.model",
    "Simulation": "robpath.engine.simulation",
    "run_to_end": "robpath.engine.report",
    "RobpathError": "robpath.errors",
    "ScenarioError": "robpath.errors",
}

__all__ = ["load_scenario", "parse_scenario", "save_scenario", "Scenario", "Simulation", "run_to_end", "RobpathError",
           "ScenarioError", "sweep", "techniques", "__version__"]

if TYPE_CHECKING:
    from robpath import sweep, techniques
    from robpath.engine.report import run_to_end
    from robpath.engine.simulation import Simulation
    from robpath.errors import RobpathError, ScenarioError
    from robpath.io import load_scenario, parse_scenario, save_scenario
    from robpath.model import Scenario


def __getattr__(name: str):
    if name in ("techniques", "sweep"):          # robpath.sweep is a package that can be called: robpath.sweep(...)
        return importlib.import_module(f"robpath.{name}")
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'robpath' has no attribute '{name}'")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value          # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
