"""The shortcut table: no key twice, every entry names a real action, and the actions carry their keys."""

from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import QMenu

from robpath.gui.editor.edit_tools import DRAWN_KINDS
from robpath.gui.shortcuts import CANVAS_KEYS, SHORTCUTS


def normalised(sequence: str) -> str:
    return QKeySequence(sequence).toString(QKeySequence.SequenceFormat.PortableText)


def test_no_key_is_used_twice():
    keys = [normalised(s) for s in list(SHORTCUTS.values()) + list(CANVAS_KEYS.values())]
    assert all(keys), "a key sequence did not parse"
    duplicates = sorted({k for k in keys if keys.count(k) > 1})
    assert duplicates == []


def test_every_shortcut_belongs_to_an_action_of_the_window(window):
    for name, sequence in SHORTCUTS.items():
        action = window.findChild(QAction, name)
        assert action is not None, name
        assert action.shortcut() == QKeySequence(sequence), name


def test_menus_and_their_actions_have_object_names(window):
    for name in ("fileMenu", "editMenu", "obstacleMenu", "robotsMenu", "targetMenu"):
        menu = window.findChild(QMenu, name)
        assert menu is not None, name
        for action in menu.actions():
            assert action.isSeparator() or action.menu() is not None or action.objectName(), action.text()
    obstacle_menu = window.findChild(QMenu, "obstacleMenu")
    assert len(obstacle_menu.actions()) == len(DRAWN_KINDS)         # one entry per drawn obstacle kind
