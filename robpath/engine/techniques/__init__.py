"""The technique registry: named navigation techniques behind one small protocol.

A technique chooses the repulsion (classic or modified) and may replace the force a robot steers by (the escape
layer does). ``robpath techniques`` and the GUI's Techniques menu list what is registered here.
"""

from __future__ import annotations

from robpath.engine.techniques.base import Technique, StepContext
from robpath.errors import ScenarioError

_REGISTRY: dict[str, type[Technique]] = {}


def register(cls: type[Technique]) -> type[Technique]:
    """Class decorator adding a technique under ``cls.name``."""
    _REGISTRY[cls.name] = cls
    return cls


def technique_names() -> list[str]:
    _load_builtin()
    return list(_REGISTRY)


def technique_summaries() -> dict[str, str]:
    """name → one-line description."""
    _load_builtin()
    return {name: cls.summary for name, cls in _REGISTRY.items()}


def make_technique(name: str) -> Technique:
    """A fresh technique instance; an unknown name is a ScenarioError listing the registered ones."""
    _load_builtin()
    try:
        return _REGISTRY[name]()
    except KeyError:
        import difflib
        close = difflib.get_close_matches(name, list(_REGISTRY), n=1)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        raise ScenarioError(f"expected a technique, one of {', '.join(_REGISTRY)}; got '{name}'{hint}",
                            path="technique") from None


def _load_builtin() -> None:
    if _REGISTRY:
        return
    from robpath.engine.techniques import potential  # noqa: F401  (registers classic, modified)
    try:
        from robpath.engine.techniques import escape  # noqa: F401  (registers modified-escape)
    except ImportError:
        pass
    from robpath.engine.techniques import wavefront  # noqa: F401  (registers wavefront)


__all__ = ["Technique", "StepContext", "register", "technique_names", "technique_summaries", "make_technique"]
