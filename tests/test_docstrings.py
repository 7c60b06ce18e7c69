"""The public functions of the engine's kernels, the scenario files and the model carry numpydoc sections with an
example; the examples themselves run as doctests (``--doctest-modules`` in pyproject.toml)."""

from __future__ import annotations

import importlib
import inspect

import pytest

MODULES = ["robpath.engine.fields", "robpath.engine.geometry", "robpath.engine.steering", "robpath.io",
           "robpath.io.scenario_file", "robpath.model.entities", "robpath.model.hardware",
           "robpath.model.obstacles", "robpath.model.params", "robpath.model.placement", "robpath.model.scenario",
           "robpath.model.shapes"]


def public_functions():
    for name in MODULES:
        module = importlib.import_module(name)
        for attr, value in vars(module).items():
            if inspect.isfunction(value) and not attr.startswith("_") and value.__module__ == module.__name__:
                yield f"{name}.{attr}", value


@pytest.mark.parametrize("qualname, function", list(public_functions()), ids=lambda v: v if isinstance(v, str)
                         else "")
def test_public_function_has_numpydoc_sections(qualname, function):
    doc = inspect.getdoc(function) or ""
    returns_nothing = inspect.signature(function).return_annotation in (None, "None")
    for section in ("Parameters", "Examples") if returns_nothing else ("Parameters", "Returns", "Examples"):
        assert f"\n{section}\n{'-' * len(section)}\n" in doc, f"{qualname}: no {section} section"
    assert ">>> " in doc, f"{qualname}: no example"


def test_the_doctests_are_collected(pytestconfig):
    assert pytestconfig.getini("testpaths") == ["tests", "robpath"]
    assert "--doctest-modules" in pytestconfig.getini("addopts")
