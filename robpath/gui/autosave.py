"""Nothing is ever lost: while the document has unsaved changes it is written every minute to a recovery file; the
next start after a crash or a kill offers to restore it; saving, New, Open and a clean close remove it.

A recovery is two files in the user's data folder (``recovery_dir()``, under Qt's GenericDataLocation, so
``XDG_DATA_HOME`` moves it): ``<pid>-<n>.yaml``, the scenario as ``save_scenario`` writes it (atomically), and
``<pid>-<n>.json`` beside it, saying which file it belongs to. A recovery whose process still runs belongs to a
window that is open, and is not offered.
"""

from __future__ import annotations

import itertools
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

from PySide6.QtCore import QObject, QStandardPaths, QTimer, Signal
from PySide6.QtWidgets import QMessageBox

from robpath.errors import RobpathError

AUTOSAVE_MS = 60_000          # [ms] between two autosaves while there are unsaved changes
RESTORE_TEXT = "Restore unsaved changes"
_serial = itertools.count(1)


def recovery_dir() -> Path:
    base = QStandardPaths.writableLocation(QStandardPaths.StandardLocation.GenericDataLocation)
    return Path(base or Path.home() / ".local" / "share") / "RobPath" / "recovery"


@dataclass(frozen=True)
class Recovery:
    """One recovery file left by a window that did not close: the scenario file, what it belongs to, when."""

    scenario: Path            # the autosaved scenario (.yaml)
    meta: Path                # its description (.json)
    document: str | None      # the file the work belongs to (None: never saved)
    name: str                 # the document's name in the window title
    saved: float              # time.time() of the autosave

    def remove(self):
        for path in (self.scenario, self.meta):
            try:
                path.unlink()
            except FileNotFoundError:
                pass


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:       # someone else's process: alive
        return True
    return True


def pending_recoveries(folder: Path | None = None) -> list[Recovery]:
    """The recoveries left by processes that no longer run, newest first."""
    folder = recovery_dir() if folder is None else folder
    found = []
    for meta in folder.glob("*.json") if folder.is_dir() else ():
        try:
            info = json.loads(meta.read_text(encoding="utf-8"))
            pid = int(info["pid"])
        except (OSError, ValueError, KeyError, TypeError):
            continue
        scenario = meta.with_suffix(".yaml")
        if _alive(pid) or not scenario.is_file():
            continue
        found.append(Recovery(scenario, meta, info.get("document"), str(info.get("name", "Untitled")),
                              float(info.get("saved", 0.0))))
    return sorted(found, key=lambda r: r.saved, reverse=True)


class RecoveryDialog:
    """Asks whether to restore a recovery; tests replace ``ask``."""

    RESTORE, DISCARD, LATER = "restore", "discard", "later"

    @classmethod
    def ask(cls, parent, recovery: Recovery) -> str:
        when = time.strftime("%Y-%m-%d %H:%M", time.localtime(recovery.saved))
        box = QMessageBox(QMessageBox.Icon.Question, "RobPath",
                          f"RobPath did not close properly. Restore the unsaved changes to {recovery.name}, "
                          f"autosaved at {when}?", QMessageBox.StandardButton.NoButton, parent)
        box.setObjectName("recoveryBox")
        restore = box.addButton("Restore", QMessageBox.ButtonRole.AcceptRole)
        discard = box.addButton("Discard", QMessageBox.ButtonRole.DestructiveRole)
        box.addButton("Not Now", QMessageBox.ButtonRole.RejectRole)
        box.setDefaultButton(restore)
        box.exec()
        clicked = box.clickedButton()
        return cls.RESTORE if clicked is restore else cls.DISCARD if clicked is discard else cls.LATER


class Autosave(QObject):
    """``Autosave(window, interval_ms=AUTOSAVE_MS)``: autosaves ``window.document`` (a ScenarioDocument) while it
    is modified. ``timer`` is the QTimer (tests trigger ``timer.timeout`` or give a tiny interval); ``path`` the
    recovery scenario file; ``saved(path)`` is emitted after each autosave."""

    saved = Signal(str)

    def __init__(self, window, interval_ms: int | None = None):
        super().__init__(window)
        self.window = window
        self.document = window.document
        stem = f"{os.getpid()}-{next(_serial)}"
        self.path = recovery_dir() / f"{stem}.yaml"
        self.meta = self.path.with_suffix(".json")
        self._written = None                  # the scenario value last autosaved
        self._failed = False
        self.timer = QTimer(self)
        self.timer.setInterval(AUTOSAVE_MS if interval_ms is None else interval_ms)
        self.timer.timeout.connect(self.autosave)
        self.document.dirtyChanged.connect(self._on_dirty)

    def _on_dirty(self, dirty: bool):
        if dirty:
            if not self.timer.isActive():
                self.timer.start()
        else:
            self.timer.stop()
            self.remove()

    def autosave(self) -> bool:
        """Write the document to the recovery file now, if it has unsaved changes not written yet."""
        document = self.document
        if not document.dirty or document.scenario is self._written:
            return False
        from robpath.io import save_scenario
        from robpath.io.atomic import atomic_write_text

        info = {"pid": os.getpid(), "document": str(document.path.resolve()) if document.path else None,
                "name": self.window._display_name(), "saved": time.time()}
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            save_scenario(document.scenario, self.path)
            atomic_write_text(self.meta, json.dumps(info) + "\n")
        except (RobpathError, OSError) as err:
            if not self._failed:               # say it once, not every minute
                self.window.show_status(f"Autosave failed: {err}")
            self._failed = True
            return False
        self._failed = False
        self._written = document.scenario
        self.saved.emit(str(self.path))
        return True

    def remove(self):
        """No unsaved work any more (saved, New, Open, closed): forget the recovery file."""
        self._written = None
        Recovery(self.path, self.meta, None, "", 0.0).remove()

    def stop(self):
        self.timer.stop()
        self.remove()


def read_recovery(path: Path):
    """A saved scenario read like a scenario file but without the checks a finished file must pass (the fuzz
    test tells a file that reads back different from one the loader refuses)."""
    from robpath.io.scenario_file import scenario_from_data
    from robpath.io.yamlnodes import Source, compose

    data, lines = compose(path.read_text(encoding="utf-8"), str(path))
    return scenario_from_data(data, Source(str(path), lines))


def offer_recovery(window) -> bool:
    """At start: offer the newest recovery left by a crashed or killed window; True if one was restored.

    Restore puts the autosaved scenario into ``window`` as one undoable edit of the file it belongs to (Undo shows
    the file as saved), unsaved, so that Save writes it there; Discard deletes the recovery; Not Now keeps it.
    """
    from robpath.gui.dialogs import MessageBox
    from robpath.io import load_scenario

    pending = pending_recoveries()
    if not pending:
        return False
    recovery = pending[0]
    answer = RecoveryDialog.ask(window, recovery)
    if answer == RecoveryDialog.DISCARD:
        recovery.remove()
        return False
    if answer != RecoveryDialog.RESTORE:
        return False
    try:
        restored = load_scenario(recovery.scenario)     # the editor holds only what the loader accepts
    except RobpathError as err:
        MessageBox.show_error(window, f"The recovery file cannot be read and is kept: {err}")
        return False
    document = window.document
    window.simulation.discard()
    base, path = None, None
    if recovery.document:
        try:
            base, path = load_scenario(recovery.document), recovery.document
        except RobpathError:
            path = None                    # the file is gone or broken: the work comes back untitled
    from robpath.model.scenario import Scenario

    document.reset(base if base is not None else Scenario(), path)
    document.push(restored, RESTORE_TEXT)
    window.view.fit_world()
    recovery.remove()
    window.show_status(f"Restored the unsaved changes to {recovery.name}")
    return True
