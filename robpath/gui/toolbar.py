"""The main toolbar: the menus' own QActions (the same objects, with their object names) with icons, and the speed.

File and run commands take the style's standard icons; the canvas tools that have an icon (``CanvasTool.icon``:
Select, every obstacle kind's drawing tool, the robot and target tools, and any tool registered later) stand
between them, in registry order, each with its own. The toolbar only shows actions; the menus own them.
"""

from __future__ import annotations

from PySide6.QtCore import QByteArray, QSize, Qt
from PySide6.QtGui import QIcon, QKeySequence, QPainter, QPixmap
from PySide6.QtSvg import QSvgRenderer
from PySide6.QtWidgets import QLabel, QStyle, QToolBar

from robpath.gui.editor.menus import TOOLS_HERE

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

ICON_SIDES = (24, 48)     # [px] the sizes each tool's icon is rendered at (48 for high-density screens)
# TOOLS_HERE: the canvas tools that have an icon
LAYOUT = ("newAction", "openAction", "saveAction", "-", TOOLS_HERE, "-",
          "startPauseAction", "stepAction", "startAgainAction", "-", "slowerAction", "speed", "fasterAction")


def markup_icon(svg: str) -> QIcon:
    """An icon drawn from an SVG document (a canvas tool's)."""
    renderer = QSvgRenderer(QByteArray(svg.encode()))
    icon = QIcon()
    for side in ICON_SIDES:
        pixmap = QPixmap(side, side)
        pixmap.fill(Qt.GlobalColor.transparent)
        painter = QPainter(pixmap)
        renderer.render(painter)
        painter.end()
        icon.addPixmap(pixmap)
    return icon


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
            elif name == "speed":
                self.addWidget(self.speed_label)
            elif name == TOOLS_HERE:
                for tool in window.scene.tools.values():
                    if tool.icon and tool.action:
                        self._add(self._find(tool.action), markup_icon(tool.icon))
            else:
                self._add(self._find(name), style.standardIcon(STYLE_ICONS[name]) if name in STYLE_ICONS else None)
        self._play = style.standardIcon(PLAY_ICON)
        self._pause = style.standardIcon(PAUSE_ICON)
        self.simulation.stateChanged.connect(self._show_running)
        self.simulation.statusChanged.connect(self._show_speed)
        self._show_running(self.simulation.running)
        self._show_speed()

    def _add(self, action, icon):
        if icon is not None:
            action.setIcon(icon)
        self.addAction(action)
        key = action.shortcut().toString(QKeySequence.SequenceFormat.NativeText)
        text = action.text().replace("&", "").rstrip(".")
        action.setToolTip(f"{text} ({key})" if key else text)

    def _find(self, name: str):
        w = self.window_
        return w.actions.by_name.get(name) or w.live_actions.by_name[name]

    def _show_running(self, running: bool):
        self._find("startPauseAction").setIcon(self._pause if running else self._play)

    def _show_speed(self):
        ctl = self.simulation
        self.speed_label.setText(f"{ctl.steps_per_tick} step{'s' if ctl.steps_per_tick != 1 else ''}/frame, "
                                 f"every {ctl.timer.interval()} ms")
