"""Every keyboard shortcut of the main window, in one table (action object name → key sequence).

The actions' keys are listed here; each canvas tool carries its own (``CanvasTool.shortcut``), and ``SHORTCUTS``
is the whole table: these and the registered tools' keys. Keys the canvas handles itself are listed in
CANVAS_KEYS so that no action is given one of them.
"""

ACTION_SHORTCUTS: dict[str, str] = {
    # File
    "newAction": "Ctrl+N",
    "openAction": "Ctrl+O",
    "saveAction": "Ctrl+S",
    "saveAsAction": "Ctrl+Shift+S",
    "quitAction": "Ctrl+Q",
    # Edit
    "undoAction": "Ctrl+Z",
    "redoAction": "Ctrl+Shift+Z",
    "deleteAction": "Delete",
    "selectAllAction": "Ctrl+A",
    # View
    "fitWorldAction": "Ctrl+0",
    "zoomInAction": "Ctrl+=",
    "zoomOutAction": "Ctrl+-",
    "showGridAction": "Ctrl+G",
    "snapToGridAction": "Ctrl+Shift+G",
    # Target
    "assignTargetAction": "Ctrl+T",
    # Run
    "startPauseAction": "Space",       # held with a drag on the canvas, it pans instead (the view tells them apart)
    "startAction": "F5",
    "pauseAction": "F6",
    "stepAction": "F10",
    "fasterAction": "]",
    "slowerAction": "[",
    "recordAction": "Ctrl+Shift+R",
    # Techniques
    "parametersAction": "Ctrl+P",
    # Manual Command
    "startAgainAction": "Ctrl+R",
    "refreshScreenAction": "Ctrl+L",
    "robotBehaviourAction": "Ctrl+M",
    # View (live)
    "showTrailsAction": "Ctrl+Shift+T",
    "potentialOverlayAction": "Ctrl+Shift+P",
}

CANVAS_KEYS: dict[str, str] = {
    "cancelDrawing": "Esc",
    "finishDrawing": "Return",
    "removeLastPoint": "Backspace",
}


def all_shortcuts() -> dict[str, str]:
    """The actions' keys and the registered canvas tools' (V, R, B, T, Ctrl+D, ...)."""
    from robpath.gui.editor.tools import registry  # the tools' registry reads this module's tables

    return {**ACTION_SHORTCUTS, **registry().shortcuts()}


def __getattr__(name: str):
    # SHORTCUTS is computed when asked for, so that it holds the tools registered by then
    if name == "SHORTCUTS":
        return all_shortcuts()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
