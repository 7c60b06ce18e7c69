"""RobPath: navigate many mobile robots with potential fields.

Importing this package has no side effects and does not import Qt.
"""

__version__ = "0.1.0"


def __getattr__(name):
    # ``robpath.sweep(...)`` runs a sweep; the package (and the engine) load only when it is first asked for
    if name == "sweep":
        import importlib
        return importlib.import_module("robpath.sweep")
    raise AttributeError(f"module 'robpath' has no attribute {name!r}")
