"""Every keyboard shortcut of the main window, in one table (action object name → key sequence).

Keys the canvas handles itself are listed in CANVAS_KEYS so that no action is given one of them.
"""

SHORTCUTS: dict[str, str] = {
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
    "selectModeAction": "V",
    # View
    "fitWorldAction": "Ctrl+0",
    "zoomInAction": "Ctrl+=",
    "zoomOutAction": "Ctrl+-",
    "showGridAction": "Ctrl+G",
    "snapToGridAction": "Ctrl+Shift+G",
    # Obstacle
    "drawRectAction": "R",
    "drawCircleAction": "C",
    "drawPointAction": "P",
    "drawPolygonAction": "G",
    "drawWallAction": "W",
    "drawUAction": "U",
    "drawLAction": "L",
    # Number of Robots
    "placeRobotAction": "B",
    "placeRobotsInAreaAction": "Shift+B",
    # Target
    "placeTargetAction": "T",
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
    "dragObsAction": "Ctrl+D",
    "obsDeleteAction": "Ctrl+Shift+D",
    # View (live)
    "showTrailsAction": "Ctrl+Shift+T",
    "potentialOverlayAction": "Ctrl+Shift+P",
}

CANVAS_KEYS: dict[str, str] = {
    "cancelDrawing": "Esc",
    "finishDrawing": "Return",
    "removeLastPoint": "Backspace",
}
