"""Fixtures for the editor tests: a shown main window with private settings, dialogs replaced, mouse helpers."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QEvent, QPointF, QSettings, Qt, QtMsgType
from PySide6.QtGui import QAction, QMouseEvent
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

from robpath.gui import MainWindow, autosave, dialogs

# The offscreen platform cannot resize native windows and says so; nothing else Qt says is expected.
IGNORED_QT_MESSAGES = ("This plugin does not support propagateSizeHints()",
                       "This plugin does not support raise()")


@pytest.fixture(autouse=True)
def no_qt_warnings(qtlog):
    """Fail a test in which Qt printed a warning (other than the offscreen platform's own)."""
    yield
    bad = [r.message for r in qtlog.records
           if r.type in (QtMsgType.QtWarningMsg, QtMsgType.QtCriticalMsg, QtMsgType.QtFatalMsg)
           and r.message.strip() not in IGNORED_QT_MESSAGES]
    assert bad == [], f"Qt warned: {bad}"


@pytest.fixture(autouse=True)
def private_recovery_folder(tmp_path, monkeypatch):
    """Autosaves and recovery offers use a folder of the test's own, never the user's (Qt reads XDG_DATA_HOME)."""
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "xdg-data"))
    return tmp_path / "xdg-data" / "RobPath" / "recovery"


class DialogLog:
    """What the replaced dialogs were asked and will answer."""

    def __init__(self):
        self.errors: list[str] = []
        self.unsaved_answer = dialogs.UnsavedChanges.DISCARD
        self.unsaved_asked = 0
        self.placement: dialogs.AreaPlacement | None = None
        self.assign: tuple[bool, str | None] = (False, None)
        self.infos: list[str] = []
        self.parameters = None              # what the Parameters dialog answers (FieldParams or None)
        self.record_path: str | None = None
        self.recovery_answer = "later"      # what the recovery offer answers: "restore", "discard" or "later"
        self.recoveries: list = []          # the recoveries it was offered
        self.new_world = "proposed"          # File ▸ New answers the proposed world, or this World, or None
        self.confirm_answer = True
        self.confirmed: list[str] = []       # what Confirm.ask asked


@pytest.fixture
def dialog_log(monkeypatch):
    log = DialogLog()

    def show_error(cls, parent, text):
        log.errors.append(text)

    def ask_unsaved(cls, parent, name):
        log.unsaved_asked += 1
        return log.unsaved_answer

    def ask_placement(cls, parent, area, refusal=None):
        # the real dialog stays open on a refused placement; the user here then gives up
        refused = refusal(log.placement) if refusal is not None and log.placement is not None else None
        if refused is not None:
            log.errors.append(refused)
            return None
        return log.placement

    def ask_assign(cls, parent, target_ids):
        return log.assign

    def no_file_dialog(cls, parent, *args):
        raise AssertionError("a test opened a file dialog")

    def show_info(cls, parent, text):
        log.infos.append(text)

    def ask_parameters(cls, parent, field_params, refusal=None):
        return log.parameters

    def ask_record_path(cls, parent, *args):
        return log.record_path

    def ask_new_world(cls, parent, world):
        return world if log.new_world == "proposed" else log.new_world

    def ask_confirm(cls, parent, text):
        log.confirmed.append(text)
        return log.confirm_answer

    monkeypatch.setattr(dialogs.NewWorldDialog, "ask", classmethod(ask_new_world))
    monkeypatch.setattr(dialogs.Confirm, "ask", classmethod(ask_confirm))
    monkeypatch.setattr(dialogs.MessageBox, "show_error", classmethod(show_error))
    monkeypatch.setattr(dialogs.UnsavedChanges, "ask", classmethod(ask_unsaved))
    monkeypatch.setattr(dialogs.PlaceRobotsDialog, "ask", classmethod(ask_placement))
    monkeypatch.setattr(dialogs.AssignTargetDialog, "ask", classmethod(ask_assign))
    monkeypatch.setattr(dialogs.FileDialogs, "open_path", classmethod(no_file_dialog))
    monkeypatch.setattr(dialogs.FileDialogs, "save_path", classmethod(no_file_dialog))
    monkeypatch.setattr(dialogs.MessageBox, "show_info", classmethod(show_info))
    monkeypatch.setattr(dialogs.ParametersDialog, "ask", classmethod(ask_parameters))
    monkeypatch.setattr(dialogs.FileDialogs, "record_path", classmethod(ask_record_path))

    def ask_recovery(cls, parent, recovery):
        log.recoveries.append(recovery)
        return log.recovery_answer

    monkeypatch.setattr(autosave.RecoveryDialog, "ask", classmethod(ask_recovery))
    return log


@pytest.fixture
def settings(tmp_path):
    return QSettings(str(tmp_path / "settings.ini"), QSettings.Format.IniFormat)


@pytest.fixture
def window(qtbot, dialog_log, settings):
    win = MainWindow(settings=settings)
    qtbot.addWidget(win)
    win.resize(1100, 760)
    with qtbot.waitExposed(win):
        win.show()
    win.view.fit_world()
    yield win
    # Teardown closes the window; the replaced prompt answers "discard".
    win.simulation.pause()
    win.document.undo_stack.setClean()


class Driver:
    """Drives the window like a user: actions by object name, mouse events on the canvas in world metres."""

    def __init__(self, win):
        self.win = win
        self.view = win.view

    @property
    def pixel(self) -> float:
        """One screen pixel in metres: the precision of a simulated click."""
        return 1.0 / self.view.pixels_per_metre

    def trigger(self, name: str):
        action = self.win.findChild(QAction, name)
        assert action is not None, f"no action named {name}"
        action.trigger()

    def _send(self, kind, xy, **kw):
        self._send_px(kind, QPointF(self.view.mapFromScene(QPointF(*xy))), **kw)

    def _send_px(self, kind, local: QPointF, button=Qt.MouseButton.LeftButton, buttons=None,
                 modifiers=Qt.KeyboardModifier.NoModifier):
        viewport = self.view.viewport()
        global_ = QPointF(viewport.mapToGlobal(local.toPoint()))
        if buttons is None:
            buttons = Qt.MouseButton.NoButton if kind == QEvent.Type.MouseButtonRelease else button
        QApplication.sendEvent(viewport, QMouseEvent(kind, local, global_, button, buttons, modifiers))

    def press(self, xy, **kw):
        self._send(QEvent.Type.MouseButtonPress, xy, **kw)

    def move_to(self, xy, buttons=Qt.MouseButton.LeftButton, **kw):
        self._send(QEvent.Type.MouseMove, xy, button=Qt.MouseButton.NoButton, buttons=buttons, **kw)

    def release(self, xy, **kw):
        self._send(QEvent.Type.MouseButtonRelease, xy, **kw)

    def click(self, xy, **kw):
        self.press(xy, **kw)
        self.release(xy, **kw)

    def double_click(self, xy):
        self.click(xy)
        self._send(QEvent.Type.MouseButtonDblClick, xy)
        self.release(xy)

    def drag(self, start, end, steps: int = 6, button=Qt.MouseButton.LeftButton, **kw):
        """Press at ``start``, move in ``steps`` to ``end``, release: one drag, in world metres."""
        self.press(start, button=button, **kw)
        for k in range(1, steps + 1):
            t = k / steps
            self.move_to((start[0] + t * (end[0] - start[0]), start[1] + t * (end[1] - start[1])), buttons=button,
                         **kw)
        self.release(end, button=button, **kw)

    def drag_px(self, start: QPointF, end: QPointF, steps: int = 6, button=Qt.MouseButton.LeftButton):
        """The same drag in viewport pixels, for gestures that move the view itself (panning)."""
        self._send_px(QEvent.Type.MouseButtonPress, start, button=button)
        for k in range(1, steps + 1):
            self._send_px(QEvent.Type.MouseMove, start + (end - start) * (k / steps), button=Qt.MouseButton.NoButton,
                          buttons=button)
        self._send_px(QEvent.Type.MouseButtonRelease, end, button=button)

    def key(self, key):
        QTest.keyClick(self.view, key)


@pytest.fixture
def ui(window):
    return Driver(window)
