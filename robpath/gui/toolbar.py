"""The main toolbar: the menus' own QActions (the same objects, with their object names) with icons, and the speed.

File and run commands take the style's standard icons; the editor's tools take the SVG icons shipped in
``robpath.gui.icons`` (``tool-*.svg``), and the obstacle kinds' drawing tools the icons their kinds describe
(``Tool.icon``). The toolbar only shows actions; the menus own them.
"""

from __future__ import annotations

from importlib.resources import files

from PySide6.QtCore import QByteArray, QSize, Qt
from PySide6.QtGui import QIcon, QKeySequence, QPainter, QPixmap
from PySide6.QtSvg import QSvgRenderer
from PySide6.QtWidgets import QLabel, QStyle, QToolBar

from robpath.gui.canvas import DRAWN_KINDS
from robpath.gui.shortcuts import draw_action_name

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

# action object name -> robpath/gui/icons/tool-NAME.svg
SVG_ICONS = {
    "selectModeAction": "select", "placeRobotAction": "robot", "placeRobotsInAreaAction": "robots-area",
    "placeTargetAction": "target",
}
# action object name -> the SVG document of an obstacle kind's drawing tool, one a drawn kind of the registry
KIND_ICONS = {draw_action_name(name): kind.TOOL.svg for name, kind in DRAWN_KINDS.items()}
ICON_SIDES = (24, 48)     # [px] the sizes each kind's icon is rendered at (48 for high-density screens)

LAYOUT = ("newAction", "openAction", "saveAction", "-",
          "selectModeAction", *KIND_ICONS, "placeRobotAction", "placeRobotsInAreaAction",
          "placeTargetAction", "-",
          "startPauseAction", "stepAction", "startAgainAction", "-", "slowerAction", "speed", "fasterAction")


def svg_icon(name: str) -> QIcon:
    return QIcon(str(files("robpath.gui.icons") / f"tool-{name}.svg"))


def markup_icon(svg: str) -> QIcon:
    """An icon drawn from an SVG document (an obstacle kind's)."""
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
                continue
            if name == "speed":
                self.addWidget(self.speed_label)
                continue
            action = self._find(name)
            if name in STYLE_ICONS:
                action.setIcon(style.standardIcon(STYLE_ICONS[name]))
            elif name in SVG_ICONS:
                action.setIcon(svg_icon(SVG_ICONS[name]))
            elif name in KIND_ICONS:
                action.setIcon(markup_icon(KIND_ICONS[name]))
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
