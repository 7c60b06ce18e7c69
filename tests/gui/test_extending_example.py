"""The canvas tool of ``docs/extending.md`` ("A canvas tool") runs as written: registered from outside RobPath, it
is in the Edit menu and on the toolbar, its key chooses it, and a drag on the canvas measures."""

import re
from pathlib import Path

import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QAction
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QLabel, QMenu, QToolBar

from robpath.gui.editor import tools

DOC = Path(__file__).resolve().parents[2] / "docs" / "extending.md"


def example_code() -> str:
    section = DOC.read_text(encoding="utf-8").split("## A canvas tool", 1)[1]
    (code,) = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    return code


@pytest.fixture
def ruler():
    namespace = {}
    exec(compile(example_code(), str(DOC), "exec"), namespace)       # registers RulerTool
    yield namespace["RulerTool"]
    tools.unregister("ruler")


@pytest.fixture
def window(ruler, window):
    """The shared window fixture, made once the example is registered."""
    return window


def test_the_ruler_of_the_docs_is_a_tool_of_the_window(window, ui, ruler):
    action = window.findChild(QAction, "rulerAction")
    assert action in window.findChild(QMenu, "editMenu").actions()
    assert action in window.findChild(QToolBar, "mainToolBar").actions() and not action.icon().isNull()
    window.view.setFocus()
    QTest.keyClick(window.view, Qt.Key.Key_M)
    assert isinstance(window.scene.tool, ruler) and action.isChecked()
    assert window.findChild(QLabel, "modeLabel").text() == "Ruler: drag to measure"
    ui.press((10.0, 10.0))
    for k in range(1, 5):
        ui.move_to((10.0 + 0.75 * k, 10.0 + k))                 # to (13, 14): 5 m away
    length, unit = window.statusBar().currentMessage().split()
    assert unit == "m" and float(length) == pytest.approx(5.0, abs=3 * ui.pixel)
    ui.key(Qt.Key.Key_Escape)
    assert not window.scene.drawing
    ui.release((13.0, 14.0))
    assert window.undo_stack.count() == 0 and window.scene.tool.name == "ruler"
