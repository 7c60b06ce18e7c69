"""The undo commands: every edit replaces the document's Scenario value with an edited copy."""

from __future__ import annotations

from PySide6.QtGui import QUndoCommand

from robpath.model.scenario import Scenario

MERGE_PROPERTY = 1   # QUndoCommand.id() of property edits: consecutive edits of one field merge into one step


class ScenarioCommand(QUndoCommand):
    """Swap between two Scenario values (the model is immutable, so both are kept whole; they share entries).

    ``merge_key`` names what was edited (e.g. ``("obstacle", 2, "center.x")``); consecutive commands with the
    same key merge, so spinning a spin box is one undo step.
    """

    def __init__(self, document, before: Scenario, after: Scenario, text: str, merge_key=None):
        super().__init__(text)
        self._document = document
        self.before = before
        self.after = after
        self.merge_key = merge_key

    def redo(self):
        self._document._set_scenario(self.after)

    def undo(self):
        self._document._set_scenario(self.before)

    def id(self) -> int:
        return MERGE_PROPERTY if self.merge_key is not None else -1

    def mergeWith(self, other: QUndoCommand) -> bool:
        if not isinstance(other, ScenarioCommand) or other.merge_key != self.merge_key:
            return False
        self.after = other.after
        return True
