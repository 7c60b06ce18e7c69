"""The PySide6 desktop program (importing this package imports Qt; ``robpath`` itself does not).

Its parts:

* ``editor`` — the canvas and what edits the scenario document: the canvas tools and their registry, the items
  drawn for obstacles, robots and targets, the property panel, the undoable edits, the editing menus, the map
  background;
* ``live`` — the run in the window: the simulation controller and its parts (clock, engine follower, hand
  driving, view, readouts), the stepper it drives, the live layers and overlay, the live tools and menus, the
  charts, the run summary and the recorder;
* ``real`` — real-robots mode: the stepper that reads real robots' poses and sends them the engine's commands;
* at the top, what joins them into a program: the main window, the toolbar, the shortcut table, autosave, the
  shared dialogs and docks, the GUI fuzzer and the frame-rate bench, and ``app`` (``robpath gui``).
"""

from robpath.gui.main_window import MainWindow

__all__ = ["MainWindow"]
