"""The main toolbar: the menus' own QActions (the same objects, with their object names) with icons, and the speed.

File and run commands take the style's standard icons; the editor's tools take the SVG icons shipped in
``robpath.gui.icons`` (``tool-*.svg``). The toolbar only shows actions; the menus own them.
"""

from __future__ import annotations

from importlib.resources import files

from PySide6.QtCore import QSize
from PySide6.QtGui import QIcon, QKeySequence
from PySide6.QtWidgets import QLabel, QStyle, QToolBar


# action object name -> the style's standard icon
STYLE_ICONS = {
    "newAction": QStyle.StandardPixmap.SP_FileIcon,
    "openAction": QStyle.StandardPixmap.SP_DialogOpenButton,
    "saveAction": QStyle.StandardPixmap.SP_DialogSaveButton,
    "stepAction": QStyle.StandardPixmap.SP_MediaSkipForward,
    "startAgainAction": QStyle.StandardPixmap.SP_MediaSkipBackward,
    "slowerAction": QStyle.StandardPixmap.SP_MediaSeekBackward,
    "fasterAction": QStyle.StandardPixmap.SP_MediaSeekForward,
}
PLAY_ICON, PAUSE_ICON = QStyle.StandardPixmap.SP_MediaPlay, QStyle.StandardPixmap.SP_MediaPause

# action object name -> assets/tool-NAME.svg
SVG_ICONS = {
    "selectModeAction": "select", "drawRectAction": "rect", "drawCircleAction": "circle",
    "drawPointAction": "point", "drawPolygonAction": "polygon", "drawWallAction": "wall", "drawUAction": "u",
    "drawLAction": "l", "placeRobotAction": "robot", "placeRobotsInAreaAction": "robots-area",
    "placeTargetAction": "target",
}

LAYOUT = ("newAction", "openAction", "saveAction", "-",
          "selectModeAction", "drawRectAction", "drawCircleAction", "drawPointAction", "drawPolygonAction",
          "drawWallAction", "drawUAction", "drawLAction", "placeRobotAction", "placeRobotsInAreaAction",
          "placeTargetAction", "-",
          "startPauseAction", "stepAction", "startAgainAction", "-", "slowerAction", "speed", "fasterAction")

def svg_icon(name: str) -> QIcon:
    return QIcon(str(files("robpath.gui.icons") / f"tool-{name}.svg"))


class MainToolBar(QToolBar):
    """``MainToolBar(window)``: the toolbar ``mainToolBar`` of a MainWindow with ``actions`` and ``live_actions``.

    ``speed_label`` (object name ``speedLabel``) shows the steps per frame and the frame interval.
    """

    def __init__(self, window):
        super().__init__("Main toolbar", window)
        self.setObjectName("mainToolBar")
        self.setIconSize(QSize(22, 22))
        self.window_ = window
        self.simulation = window.simulation
        style = self.style()
        self.speed_label = QLabel()
        self.speed_label.setObjectName("speedLabel")
        self.speed_label.setToolTip("Steps per frame × frames per second of the live view")
        self.speed_label.setStyleSheet("QLabel { padding: 0 4px; }")
        for name in LAYOUT:
            if name == "-":
                self.addSeparator()
                continue
            if name == "speed":
                self.addWidget(self.speed_label)
                continue
            action = self._find(name)
            if name in STYLE_ICONS:
                action.setIcon(style.standardIcon(STYLE_ICONS[name]))
            elif name in SVG_ICONS:
                action.setIcon(svg_icon(SVG_ICONS[name]))
            self.addAction(action)
            key = action.shortcut().toString(QKeySequence.SequenceFormat.NativeText)
            text = action.text().replace("&", "").rstrip(".")
            action.setToolTip(f"{text} ({key})" if key else text)
        self._play = style.standardIcon(PLAY_ICON)
        self._pause = style.standardIcon(PAUSE_ICON)
        self.simulation.stateChanged.connect(self._show_running)
        self.simulation.statusChanged.connect(self._show_speed)
        self._show_running(self.simulation.running)
        self._show_speed()

    def _find(self, name: str):
        w = self.window_
        return w.actions.by_name.get(name) or w.live_actions.by_name[name]

    def _show_running(self, running: bool):
        self._find("startPauseAction").setIcon(self._pause if running else self._play)

    def _show_speed(self):
        ctl = self.simulation
        self.speed_label.setText(f"{ctl.steps_per_tick} step{'s' if ctl.steps_per_tick != 1 else ''}/frame, "
                                 f"every {ctl.timer.interval()} ms")
