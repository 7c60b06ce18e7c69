"""The technique registry: named navigation techniques behind one small protocol.

A technique chooses the repulsion (classic or modified) and may replace the force a robot steers by (the escape
layer does). ``robpath techniques``, ``robpath run --technique`` and the GUI's Techniques menu all read this
registry. It holds the built-ins and, from the first question asked of it on, every technique another installed
package announces in the entry-point group ``robpath.techniques`` (``docs/api.md``); ``robpath.techniques`` is
the public face of this package.
"""

from __future__ import annotations

import importlib
from importlib.metadata import entry_points

from robpath.engine.techniques.base import StepContext, Surroundings, Technique
from robpath.errors import RobpathError, ScenarioError

ENTRY_POINT_GROUP = "robpath.techniques"
BUILTIN_MODULES = ("robpath.engine.techniques.potential", "robpath.engine.techniques.escape",
                   "robpath.engine.techniques.wavefront")   # in menu order

_REGISTRY: dict[str, type[Technique]] = {}
_loaded = False
_loading = False


class TechniqueError(RobpathError, ValueError):
    """A technique cannot be registered: no name, a name taken by another class, or a plug-in that fails."""


def _where(cls: type) -> str:
    return f"{cls.__module__}.{cls.__qualname__}"


def register(cls: type[Technique]) -> type[Technique]:
    """Class decorator adding a technique under ``cls.name``.

    Raises TechniqueError for a class that is not a Technique, has no name, or takes a name another class
    holds (the same class imported again replaces itself).
    """
    if not (isinstance(cls, type) and issubclass(cls, Technique)):
        raise TechniqueError(f"expected a subclass of robpath.techniques.Technique, got {cls!r}")
    name = cls.name
    if not isinstance(name, str) or not name.strip():
        raise TechniqueError(f"the technique {_where(cls)} has no name: give the class a 'name' attribute")
    held = _REGISTRY.get(name)
    if held is not None and _where(held) != _where(cls):
        raise TechniqueError(f"the technique name '{name}' is taken by {_where(held)}; "
                             f"{_where(cls)} needs another name")
    _REGISTRY[name] = cls
    return cls


def technique_names() -> list[str]:
    """The registered names: the built-ins in their fixed order, then the plug-ins and scripts' techniques."""
    _load()
    return list(_REGISTRY)


def technique_summaries() -> dict[str, str]:
    """name → one-line description."""
    _load()
    return {name: cls.summary for name, cls in _REGISTRY.items()}


def make_technique(name: str) -> Technique:
    """A fresh technique instance; an unknown name is a ScenarioError listing the registered ones."""
    _load()
    try:
        return _REGISTRY[name]()
    except KeyError:
        import difflib
        close = difflib.get_close_matches(name, list(_REGISTRY), n=1)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        raise ScenarioError(f"expected a technique, one of {', '.join(_REGISTRY)}; got '{name}'{hint}",
                            path="technique") from None


def _load() -> None:
    """The built-ins, then the plug-ins of the entry-point group, once (a plug-in may import this package)."""
    global _loaded, _loading
    if _loaded or _loading:
        return
    _loading = True
    try:
        for module in BUILTIN_MODULES:      # importing a module registers its techniques
            importlib.import_module(module)
        for point in entry_points(group=ENTRY_POINT_GROUP):
            try:
                cls = point.load()
            except Exception as err:
                raise TechniqueError(f"the technique plug-in '{point.name}' ({point.value}) cannot be loaded: "
                                     f"{type(err).__name__}: {err}") from err
            register(cls)
        # the built-ins first, in their fixed order, whichever module was imported first; then the others
        rank = {name: BUILTIN_MODULES.index(cls.__module__) if cls.__module__ in BUILTIN_MODULES
                else len(BUILTIN_MODULES) for name, cls in _REGISTRY.items()}
        ordered = {name: _REGISTRY[name] for name in sorted(_REGISTRY, key=rank.__getitem__)}
        _REGISTRY.clear()
        _REGISTRY.update(ordered)
        _loaded = True
    finally:
        _loading = False


__all__ = ["ENTRY_POINT_GROUP", "Technique", "TechniqueError", "StepContext", "Surroundings", "register",
           "technique_names", "technique_summaries", "make_technique"]
