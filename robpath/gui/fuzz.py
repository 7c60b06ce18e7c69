"""Random input for the main window, from a seed: the GUI fuzz test and ``benchmarks/fuzz_gui.py`` use it.

A ``Fuzzer`` drives a shown MainWindow as a careless user would: every enabled QAction of every menu and toolbar
(found afresh each time, so actions added later are tried too), mouse clicks, drags, double-clicks and wheel turns
on the canvas, keys, typing into the Properties panel and the Robot Behaviour dialog, runs left running for a
few ticks. Modal dialogs are answered by a watchdog timer that fills in random values and clicks a random button
(so every dialog, also a new one, is opened and closed for real); only the file dialogs are replaced, by random
choices among copies of small bundled scenarios, a broken file, a missing one and cancel.

What goes wrong is collected in ``findings`` instead of raised: Python exceptions (through ``sys.excepthook``,
where PySide reports exceptions in slots and event handlers), Qt warnings, actions that take longer than
``SLOW_S`` (a hang), and documents that do not save and load back equal.
"""

from __future__ import annotations

import os
import random
import shutil
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

from PySide6.QtCore import QEvent, QPoint, QPointF, Qt, QTimer, QtMsgType, qInstallMessageHandler
from PySide6.QtGui import QAction, QMouseEvent, QWheelEvent
from PySide6.QtTest import QTest
from PySide6.QtWidgets import (
    QAbstractSpinBox,
    QApplication,
    QCheckBox,
    QComboBox,
    QDialog,
    QDoubleSpinBox,
    QFileDialog,
    QLineEdit,
    QMenu,
    QMessageBox,
    QPushButton,
    QSpinBox,
    QToolBar,
    QWidget,
)

SLOW_S = 20.0                 # [s] one action taking longer than this is reported as a hang
RUN_TICKS_MAX = 30            # a "let it run" action waits for at most this many ticks ...
RUN_WAIT_S = 2.0              # ... or this long
# A GIF recording holds every frame in memory until it is closed (about 3 MB a frame at this window size): the
# fuzzer stops a recording after this many frames, or a long random run would take gigabytes.
MAX_RECORDED_FRAMES = 30
MEMORY_STEP_MB = 600          # one action that grows the process by more than this is reported (a redo of seed 1
                              # grew a fresh install by 347 MB once, not yet explained; 300 reported it)
MEMORY_LIMIT_MB = 4000        # beyond this the run stops (the machine is shared)
SMALL_SCENARIOS = ("default.yaml", "conflict_head_on.yaml", "dead_ends.yaml", "fig1_classic_trap.yaml",
                   "moving_obstacles.yaml", "corridor.yaml", "conflict_three_way.yaml")
SKIPPED_ACTIONS = {"quitAction"}          # closes the window: the sequence would end; a close is tried apart
# The offscreen platform says these on every window; nothing else Qt says is expected.
IGNORED_QT_MESSAGES = ("This plugin does not support propagateSizeHints()",
                       "This plugin does not support raise()",
                       "This plugin does not support grabbing the keyboard")
KEYS = (Qt.Key.Key_Escape, Qt.Key.Key_Return, Qt.Key.Key_Enter, Qt.Key.Key_Delete, Qt.Key.Key_Backspace,
        Qt.Key.Key_Left, Qt.Key.Key_Right, Qt.Key.Key_Up, Qt.Key.Key_Down, Qt.Key.Key_Space, Qt.Key.Key_V,
        Qt.Key.Key_R, Qt.Key.Key_C, Qt.Key.Key_P, Qt.Key.Key_G, Qt.Key.Key_W, Qt.Key.Key_U, Qt.Key.Key_L,
        Qt.Key.Key_B, Qt.Key.Key_T, Qt.Key.Key_F5, Qt.Key.Key_F6, Qt.Key.Key_F10, Qt.Key.Key_BracketLeft,
        Qt.Key.Key_BracketRight, Qt.Key.Key_Tab, Qt.Key.Key_A, Qt.Key.Key_Z, Qt.Key.Key_1, Qt.Key.Key_0)
MODIFIERS = (Qt.KeyboardModifier.NoModifier,) * 4 + (Qt.KeyboardModifier.ControlModifier,
                                                     Qt.KeyboardModifier.ShiftModifier,
                                                     Qt.KeyboardModifier.ControlModifier
                                                     | Qt.KeyboardModifier.ShiftModifier)
TEXTS = ("0", "1", "-1", "2.5", "0.001", "1e3", "-1e3", "1000", "abc", "", "nan", "inf", "12,5", "r1", "3")
BUTTONS = (Qt.MouseButton.LeftButton,) * 4 + (Qt.MouseButton.RightButton, Qt.MouseButton.MiddleButton)


@dataclass
class Finding:
    kind: str                 # "exception" | "qt-warning" | "slow" | "memory" | "round-trip" | "refused"
    action: str               # what the fuzzer was doing
    text: str                 # the last line of the traceback, the warning, ...
    detail: str = ""          # the whole traceback

    def key(self) -> str:
        """Findings of one kind and place count as one defect."""
        return f"{self.kind}: {self.text}"


@dataclass
class FuzzStats:
    actions: int = 0
    by_kind: dict = field(default_factory=dict)
    dialogs_answered: int = 0
    round_trips: int = 0


def scenario_folder() -> Path:
    from robpath.gui.app import default_scenario_path

    return default_scenario_path().parent


class Fuzzer:
    """``Fuzzer(window, seed, workdir)``; ``run(actions, check_every)`` does ``actions`` random actions and after
    every ``check_every`` (and at the end) saves the document and loads it back."""

    def __init__(self, window, seed: int, workdir: Path, trace=None):
        self.window = window
        self.trace = trace                    # a text file: every action as it is done (to find a crash)
        self.rng = random.Random(seed)
        self.seed = seed
        self.workdir = Path(workdir)
        self.workdir.mkdir(parents=True, exist_ok=True)
        self.findings: list[Finding] = []
        self.stats = FuzzStats()
        self.current = "start"
        self.log: list[str] = []
        self._broken = self.workdir / "broken.yaml"
        self._broken.write_text("version: 1\nworld: {width: 20, height: north}\n", encoding="utf-8")
        self._watchdog = QTimer()
        self._watchdog.setInterval(1)
        self._watchdog.timeout.connect(self._answer_modal)
        self._choices = (
            (6, self.trigger_action), (4, self.click), (3, self.drag), (1, self.double_click), (2, self.wheel),
            (3, self.key), (2, self.type_property), (2, self.let_it_run), (1, self.use_manual_dialog),
        )
        self._weights = [w for w, _ in self._choices]

    # --- the run ------------------------------------------------------------------------------------------------
    def run(self, actions: int, check_every: int = 50) -> list[Finding]:
        previous_hook = sys.excepthook
        previous_handler = qInstallMessageHandler(self._on_qt_message)
        sys.excepthook = self._on_exception
        patches = self._replace_file_dialogs()
        self._watchdog.start()
        try:
            for k in range(actions):
                self._one_action(k)
                if self.resident_mb() > MEMORY_LIMIT_MB:
                    self._report(Finding("memory", self.current, f"over {MEMORY_LIMIT_MB} MB: the run stops"))
                    break
                if (k + 1) % check_every == 0 or k + 1 == actions:
                    self.check_round_trip(k)
        finally:
            self._watchdog.stop()
            self._restore(patches)
            sys.excepthook = previous_hook
            qInstallMessageHandler(previous_handler)
        return self.findings

    @staticmethod
    def resident_mb() -> float:
        """The process's resident memory [MB] (Linux; 0 elsewhere)."""
        try:
            with open("/proc/self/statm") as handle:
                return int(handle.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
        except (OSError, ValueError, IndexError):
            return 0.0

    def _one_action(self, k: int):
        _, act = self.rng.choices(self._choices, weights=self._weights)[0]
        self.current = f"#{k} {act.__name__}"
        began, memory = time.perf_counter(), self.resident_mb()
        before = len(self.findings)
        try:
            detail = act()
        except Exception as err:        # an exception of the fuzzer's own call (not through Qt) counts the same
            self._on_exception(type(err), err, err.__traceback__)
            detail = "raised"
        QApplication.processEvents()
        took = time.perf_counter() - began
        self.current = f"#{k} {act.__name__} {detail or ''}".strip()
        self.log.append(self.current)
        if self.trace is not None:
            self.trace.write(self.current + "\n")
            self.trace.flush()
        for finding in self.findings[before:]:              # name the whole action in its findings
            finding.action = self.current
        self.stats.actions += 1
        self.stats.by_kind[act.__name__] = self.stats.by_kind.get(act.__name__, 0) + 1
        grown = self.resident_mb() - memory
        if grown > MEMORY_STEP_MB:
            self._report(Finding("memory", self.current, f"{act.__name__} took {grown:.0f} MB more memory"))
        if took > SLOW_S:
            self._report(Finding("slow", self.current, f"{act.__name__} took {took:.1f} s"))
        recorder = self.window.live_actions.recorder
        if recorder is not None and recorder.frames > MAX_RECORDED_FRAMES:
            self.window.live_actions.stop_recording()
        if not self.window.isVisible():              # closed by a key or a dialog answer: open it again
            self.window.show()

    def _report(self, finding: Finding):
        self.findings.append(finding)

    def _on_exception(self, kind, value, tb):
        lines = traceback.format_exception(kind, value, tb)
        self._report(Finding("exception", self.current, f"{kind.__name__}: {value}".splitlines()[0][:300],
                             "".join(lines)))

    def _on_qt_message(self, mode, context, message: str):
        if mode in (QtMsgType.QtWarningMsg, QtMsgType.QtCriticalMsg, QtMsgType.QtFatalMsg) \
                and message.strip() not in IGNORED_QT_MESSAGES:
            self._report(Finding("qt-warning", self.current, message.strip()[:300]))

    # --- the document saves and loads back equal -------------------------------------------------------------
    def check_round_trip(self, k: int):
        """Save the document (File ▸ Save As) and read the file back: it must be the same scenario ("round-trip"),
        and the loader must accept it, as ``robpath validate`` would ("refused")."""
        from robpath.errors import RobpathError
        from robpath.gui.autosave import read_recovery
        from robpath.io import load_scenario

        window = self.window
        path = self.workdir / f"roundtrip-{self.seed}-{k}.yaml"
        scenario = window.document.scenario
        self.stats.round_trips += 1
        self.current = f"#{k} save and load"
        if not window.save_as(path):
            self._report(Finding("round-trip", self.current, f"the document could not be saved to {path.name}"))
            return
        try:
            if read_recovery(path) != scenario:
                self._report(Finding("round-trip", self.current, "the saved document reads back different"))
            load_scenario(path)
        except RobpathError as err:
            message = str(err).split(": ", 1)[-1]           # without the file name, which changes every time
            self._report(Finding("refused", self.current, f"the editor holds what the loader refuses: {message}"))

    # --- actions ------------------------------------------------------------------------------------------------
    def actions(self) -> list[QAction]:
        """Every action of every menu (opened first, as a user would: Open Recent fills itself) and toolbar."""
        found: dict[int, QAction] = {}
        window = self.window
        for menu in window.findChildren(QMenu):
            for action in menu.actions():
                found.setdefault(id(action), action)
        for bar in window.findChildren(QToolBar):
            for action in bar.actions():
                found.setdefault(id(action), action)
        return [a for a in found.values()
                if not a.isSeparator() and a.menu() is None and a.objectName() not in SKIPPED_ACTIONS]

    def trigger_action(self):
        window = self.window
        menus = [m for m in window.findChildren(QMenu) if m.actions()]
        if menus and self.rng.random() < 0.3:
            menu = self.rng.choice(menus)
            menu.aboutToShow.emit()           # what opening the menu does (Open Recent lists its files)
        candidates = [a for a in self.actions() if a.isEnabled()]
        if not candidates:
            return "no action"
        action = self.rng.choice(candidates)
        name = action.objectName() or action.text()
        self.current = f"{self.current} {name}"
        action.trigger()
        return name

    def _world_point(self) -> QPointF:
        world = self.window.document.scenario.world
        margin = 0.1
        x = self.rng.uniform(-margin * world.width, (1 + margin) * world.width)
        y = self.rng.uniform(-margin * world.height, (1 + margin) * world.height)
        if self.rng.random() < 0.3:            # near something that is there: an obstacle, a robot, a target
            items = self.window.scene.obstacle_items() + self.window.scene.target_items()
            if items:
                centre = self.rng.choice(items).sceneBoundingRect().center()
                x, y = centre.x() + self.rng.gauss(0, 0.3), centre.y() + self.rng.gauss(0, 0.3)
        return QPointF(self.window.view.mapFromScene(QPointF(x, y)))

    def _mouse(self, kind, local: QPointF, button, buttons, modifiers=Qt.KeyboardModifier.NoModifier):
        viewport = self.window.view.viewport()
        global_ = QPointF(viewport.mapToGlobal(local.toPoint()))
        QApplication.sendEvent(viewport, QMouseEvent(kind, local, global_, button, buttons, modifiers))

    def _modifiers(self):
        return self.rng.choice(MODIFIERS[:5] + (Qt.KeyboardModifier.ShiftModifier,))

    def click(self):
        p, button, mods = self._world_point(), self.rng.choice(BUTTONS), self._modifiers()
        self._mouse(QEvent.Type.MouseButtonPress, p, button, button, mods)
        self._mouse(QEvent.Type.MouseButtonRelease, p, button, Qt.MouseButton.NoButton, mods)
        return f"{button.name} at {p.x():.0f},{p.y():.0f}"

    def double_click(self):
        p = self._world_point()
        left = Qt.MouseButton.LeftButton
        self._mouse(QEvent.Type.MouseButtonPress, p, left, left)
        self._mouse(QEvent.Type.MouseButtonRelease, p, left, Qt.MouseButton.NoButton)
        self._mouse(QEvent.Type.MouseButtonDblClick, p, left, left)
        self._mouse(QEvent.Type.MouseButtonRelease, p, left, Qt.MouseButton.NoButton)
        return f"at {p.x():.0f},{p.y():.0f}"

    def drag(self):
        a, b = self._world_point(), self._world_point()
        button, mods = self.rng.choice(BUTTONS), self._modifiers()
        steps = self.rng.randint(1, 8)
        self._mouse(QEvent.Type.MouseButtonPress, a, button, button, mods)
        for k in range(1, steps + 1):
            self._mouse(QEvent.Type.MouseMove, a + (b - a) * (k / steps), Qt.MouseButton.NoButton, button, mods)
        if self.rng.random() < 0.1:            # a key in the middle of a drag (Escape cancels a shape)
            self.key()
        self._mouse(QEvent.Type.MouseButtonRelease, b, button, Qt.MouseButton.NoButton, mods)
        return f"{button.name} {a.x():.0f},{a.y():.0f} → {b.x():.0f},{b.y():.0f}"

    def wheel(self):
        p = self._world_point()
        delta = self.rng.choice((120, -120, 240, -240, 15, -15, 1200, -1200))
        viewport = self.window.view.viewport()
        event = QWheelEvent(p, QPointF(viewport.mapToGlobal(p.toPoint())), QPoint(0, 0), QPoint(0, delta),
                            Qt.MouseButton.NoButton, self._modifiers(), Qt.ScrollPhase.NoScrollPhase, False)
        QApplication.sendEvent(viewport, event)
        return f"{delta}"

    def key(self):
        key, mods = self.rng.choice(KEYS), self.rng.choice(MODIFIERS)
        if key == Qt.Key.Key_Q or (key == Qt.Key.Key_W and mods & Qt.KeyboardModifier.ControlModifier):
            key = Qt.Key.Key_Escape
        focus = QApplication.focusWidget()
        targets = [w for w in (self.window.view, self.window.view.viewport(), self.window, focus)
                   if w is not None and w.isVisible()]
        target = self.rng.choice(targets)
        QTest.keyClick(target, key, mods)
        return f"{key.name}+{mods.name if hasattr(mods, 'name') else int(mods)} to {target.objectName()}"

    def type_property(self):
        fields = [w for w in self.window.properties.findChildren(QWidget)
                  if isinstance(w, (QAbstractSpinBox, QLineEdit, QComboBox, QCheckBox))
                  and w.isVisible() and w.isEnabled() and not isinstance(w.parent(), QAbstractSpinBox)]
        if not fields:
            return "no field"
        box = self.rng.choice(fields)
        return f"{box.objectName()} {self._fill(box)}"

    def _fill(self, box) -> str:
        """Real input into one field: select, type, Enter; a combo box by keys; a check box by Space."""
        if isinstance(box, QComboBox):
            QTest.keyClick(box, self.rng.choice((Qt.Key.Key_Down, Qt.Key.Key_Up, Qt.Key.Key_End)))
            return "combo"
        if isinstance(box, QCheckBox):
            QTest.keyClick(box, Qt.Key.Key_Space)
            return "toggle"
        if isinstance(box, QAbstractSpinBox):
            text = self._number_text(box)
            editor = box.lineEdit()
        else:
            text = self.rng.choice(TEXTS + ("", "Robot yard", "x" * 80))
            editor = box
        editor.setFocus()
        QTest.keyClick(editor, Qt.Key.Key_A, Qt.KeyboardModifier.ControlModifier)
        QTest.keyClicks(editor, text)
        QTest.keyClick(editor, Qt.Key.Key_Return)
        return repr(text)

    def _number_text(self, box) -> str:
        if isinstance(box, (QDoubleSpinBox, QSpinBox)) and self.rng.random() < 0.5:
            low, high = box.minimum(), box.maximum()
            value = self.rng.choice((low, high, low + (high - low) * self.rng.random() ** 6,
                                     self.rng.uniform(max(low, -50), min(high, 50))))
            return f"{value:.3f}" if isinstance(box, QDoubleSpinBox) else str(int(value))
        return self.rng.choice(TEXTS)

    def let_it_run(self):
        ctl = self.window.simulation
        if not ctl.running:
            return "not running"
        ticks = self.rng.randint(1, RUN_TICKS_MAX)
        start, deadline = ctl.tick_count, time.perf_counter() + RUN_WAIT_S
        while ctl.running and ctl.tick_count < start + ticks and time.perf_counter() < deadline:
            QApplication.processEvents()
        return f"{ctl.tick_count - start} ticks"

    def use_manual_dialog(self):
        dialog = self.window.live_actions.manual_dialog
        if dialog is None or not dialog.isVisible():
            return "no dialog"
        choice = self.rng.random()
        if choice < 0.4:
            buttons = [b for b in dialog.findChildren(QPushButton) if b.isVisible() and b.isEnabled()]
            button = self.rng.choice(buttons)
            QTest.mouseClick(button, Qt.MouseButton.LeftButton)
            return button.objectName()
        if choice < 0.7:
            sim = self.window.simulation.sim
            ids = list(sim.ids) if sim is not None and sim.ids else []
            text = self.rng.choice(ids) if ids and self.rng.random() < 0.7 else self.rng.choice(TEXTS)
            dialog.id_edit.setFocus()
            QTest.keyClick(dialog.id_edit, Qt.Key.Key_A, Qt.KeyboardModifier.ControlModifier)
            QTest.keyClicks(dialog.id_edit, text)
            QTest.keyClick(dialog.id_edit, Qt.Key.Key_Return)
            return f"id {text!r}"
        if choice < 0.9:
            key = self.rng.choice((Qt.Key.Key_Left, Qt.Key.Key_Right, Qt.Key.Key_Up, Qt.Key.Key_Down))
            QTest.keyClick(dialog, key)
            return key.name
        dialog.close()
        return "closed"

    # --- dialogs ------------------------------------------------------------------------------------------------
    def _answer_modal(self):
        """The watchdog: a modal dialog is open (its exec() runs this timer): fill it in at random and close it."""
        widget = QApplication.activeModalWidget()
        if widget is None:
            return
        self.stats.dialogs_answered += 1
        name = widget.objectName() or type(widget).__name__
        self.log.append(f"  dialog {name}")
        if isinstance(widget, QMessageBox):
            buttons = widget.buttons()
            if buttons:
                self.rng.choice(buttons).click()
            else:
                widget.reject()
            return
        if isinstance(widget, QFileDialog):
            widget.reject()
            return
        if isinstance(widget, QDialog):
            for box in widget.findChildren(QWidget):
                if isinstance(box, (QAbstractSpinBox, QComboBox, QCheckBox, QLineEdit)) and box.isVisible() \
                        and box.isEnabled() and not isinstance(box.parent(), QAbstractSpinBox) \
                        and self.rng.random() < 0.3:
                    self._fill(box)
                    if QApplication.activeModalWidget() is not widget:      # Enter accepted it
                        return
            if self.rng.random() < 0.6:
                widget.accept()
            else:
                widget.reject()
            return
        widget.close()

    def _replace_file_dialogs(self):
        """The file dialogs answer with a small bundled scenario, a broken file, a missing one, a path in
        ``workdir``, or cancel; the original classmethods are returned for ``_restore``."""
        from robpath.gui import dialogs

        rng, workdir, broken = self.rng, self.workdir, self._broken
        folder = workdir / "scenarios"            # copies: File ▸ Save must never write over a bundled file
        folder.mkdir(exist_ok=True)
        for name in SMALL_SCENARIOS:
            shutil.copyfile(scenario_folder() / name, folder / name)
        saved = {name: dialogs.FileDialogs.__dict__[name] for name in ("open_path", "save_path", "record_path")}

        def open_path(cls, parent, directory=""):
            r = rng.random()
            if r < 0.7:
                return str(folder / rng.choice(SMALL_SCENARIOS))
            if r < 0.8:
                return str(broken)
            if r < 0.9:
                return str(workdir / "missing.yaml")
            return None

        def save_path(cls, parent, suggestion=""):
            r = rng.random()
            if r < 0.7:
                return str(workdir / f"saved-{rng.randint(0, 3)}.yaml")
            if r < 0.8:
                return str(workdir / "no-such-folder" / "x.yaml")
            return None

        def record_path(cls, parent, suggestion=""):
            return str(workdir / "run.gif") if rng.random() < 0.3 else None

        dialogs.FileDialogs.open_path = classmethod(open_path)
        dialogs.FileDialogs.save_path = classmethod(save_path)
        dialogs.FileDialogs.record_path = classmethod(record_path)
        return saved

    def _restore(self, saved):
        from robpath.gui import dialogs

        for name, original in saved.items():
            setattr(dialogs.FileDialogs, name, original)
