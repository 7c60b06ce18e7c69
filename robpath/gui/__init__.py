"""The PySide6 desktop editor (importing this package imports Qt; ``robpath`` itself does not)."""

from robpath.gui.main_window import MainWindow

__all__ = ["MainWindow"]
