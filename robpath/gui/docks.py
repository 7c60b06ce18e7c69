"""A panel of the window: docked, hidden until wanted, and shown or hidden from the View menu."""

from __future__ import annotations

from PySide6.QtGui import QAction
from PySide6.QtWidgets import QDockWidget, QMainWindow, QMenu


def install_dock(window: QMainWindow, dock: QDockWidget, area, action_name: str, text: str, tip: str,
                 separator: bool = False) -> QAction:
    """Dock ``dock`` in ``area`` of ``window``, hidden, and add its own toggle action to the View menu (after a
    separator if asked) as ``action_name`` with ``text`` and the status tip ``tip``; returns that action."""
    window.addDockWidget(area, dock)
    dock.hide()
    toggle = dock.toggleViewAction()
    toggle.setObjectName(action_name)
    toggle.setText(text)
    toggle.setStatusTip(tip)
    view_menu = window.findChild(QMenu, "viewMenu")
    if view_menu is not None:
        if separator:
            view_menu.addSeparator()
        view_menu.addAction(toggle)
    return toggle
