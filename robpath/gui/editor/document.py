"""The open scenario: its current value, undo stack, file path and modified state."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QUndoStack

from robpath.gui.editor.commands import ScenarioCommand
from robpath.model.scenario import Scenario


class ScenarioDocument(QObject):
    """Holds the Scenario being edited. Every change goes through ``push`` (an undo command).

    Signals: ``changed`` after every change of the scenario value, ``pathChanged`` when the file changes,
    ``dirtyChanged(bool)`` when the modified state flips, ``refused(message)`` when an edit was refused.
    """

    changed = Signal()
    refused = Signal(str)
    pathChanged = Signal()
    dirtyChanged = Signal(bool)

    def __init__(self, scenario: Scenario | None = None, path: str | Path | None = None, parent=None):
        super().__init__(parent)
        self._scenario = scenario if scenario is not None else Scenario()
        self._path = Path(path) if path is not None else None
        self.undo_stack = QUndoStack(self)
        self.undo_stack.cleanChanged.connect(self._on_clean_changed)

    @property
    def scenario(self) -> Scenario:
        return self._scenario

    @property
    def path(self) -> Path | None:
        return self._path

    @property
    def dirty(self) -> bool:
        return not self.undo_stack.isClean()

    def push(self, after: Scenario, text: str, merge_key=None) -> bool:
        """Record the edit ``scenario → after`` as one undo step; returns False (nothing recorded) if unchanged or
        if ``after`` is something the file format refuses (``refused`` then carries the loader's message).

        The document holds what its file will hold: ``after`` as written (numbers rounded to a micrometre) and
        checked by the loader, so that the editor accepts exactly what the file format accepts."""
        after, refused = self._as_written(after)
        if refused is not None:
            self.refused.emit(refused)
            return False
        if after == self._scenario:
            return False
        self.undo_stack.push(ScenarioCommand(self, self._scenario, after, text, merge_key))
        return True

    def refusal(self, after: Scenario) -> str | None:
        """The loader's message if the file format refuses ``after`` as an edit of this document, else None (what
        ``push`` would refuse, asked before a dialog closes so that it keeps what was typed)."""
        return self._as_written(after)[1]

    def _as_written(self, after: Scenario) -> tuple[Scenario | None, str | None]:
        """(``after`` as its file will hold it, None), or (None, the loader's message) when the format refuses it."""
        from robpath.errors import ScenarioError
        from robpath.io import as_written

        try:
            return as_written(after, checked=self._scenario), None
        except ScenarioError as err:
            return None, str(err)

    def reset(self, scenario: Scenario, path: str | Path | None = None):
        """Start over with ``scenario`` (New, Open): no undo history, not modified."""
        self.undo_stack.clear()
        self._path = Path(path) if path is not None else None
        self._set_scenario(scenario)
        self.undo_stack.setClean()
        self.pathChanged.emit()
        self.dirtyChanged.emit(False)

    def load(self, path: str | Path):
        """Replace the document by the file's scenario; raises ScenarioError and changes nothing on a bad file."""
        from robpath.io import load_scenario

        scenario = load_scenario(path)
        self.reset(scenario, path)

    def save(self, path: str | Path | None = None):
        """Write the scenario (atomically) to ``path`` or the current file and mark the document unmodified."""
        from robpath.io import save_scenario

        target = Path(path) if path is not None else self._path
        if target is None:
            raise ValueError("the document has no file yet; give a path")
        save_scenario(self._scenario, target)
        self.undo_stack.setClean()
        if target != self._path:
            self._path = target
            self.pathChanged.emit()

    def _set_scenario(self, scenario: Scenario):
        self._scenario = scenario
        self.changed.emit()

    def _on_clean_changed(self, clean: bool):
        self.dirtyChanged.emit(not clean)
