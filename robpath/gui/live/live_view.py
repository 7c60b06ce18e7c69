"""What the canvas shows of a run: the View menu's options (colouring, trails, legend, potential overlay) and the
frame drawn from the engine's arrays.

``LiveView`` knows nothing of the run's clock or of how the world advances: it is told whether the canvas shows
the engine (``set_live``) and is handed the Simulation to draw (``frame``).
"""

from __future__ import annotations

import numpy as np
from PySide6.QtGui import QTransform
from PySide6.QtWidgets import QGraphicsView

from robpath.engine.techniques.base import Technique
from robpath.errors import RobpathError
from robpath.gui.editor.robots_item import DEFAULT_PALETTE, target_colour, target_legend_names
from robpath.gui.live.live_layers import Legend, OverlayItem, TrailsItem, colour_indices, live_palette

COLOURINGS = ("state", "mode", "target", "connection")
LEGEND_TITLES = {"state": "Petri-net state", "mode": "Escape mode", "target": "Target", "connection": "Connection"}


class LiveView:
    """``LiveView(document, scene, view, editor, say)``: the trails, overlay and legend layers on ``view`` and
    how they are drawn; ``say(text)`` reports a problem (the status bar).

    ``live`` : the canvas shows the engine's robots (else the document's, drawn by ``editor``); ``colouring``,
    ``trails_on``, ``legend_on``, ``overlay_on`` : the View menu's choices.
    """

    def __init__(self, document, scene, view, editor, say):
        self.document = document
        self.scene = scene
        self.view = view
        self.editor = editor                  # EditorController: redraws the document's robots
        self.say = say
        self.live = False
        self.colouring = "state"
        self.modes = Technique.modes           # the running technique's (name, colour) modes
        self.trails_on = True
        self.legend_on = True
        self.overlay_on = False
        self._overlay_key = None
        self.trails = TrailsItem()
        self.overlay = OverlayItem()
        self.overlay.setVisible(False)
        scene.addItem(self.trails)
        scene.addItem(self.overlay)
        self.legend = Legend(view)             # floats over the canvas: it never changes the world's fit
        self.legend.setVisible(self.legend_on)
        self.apply_palette()
        view.zoomChanged.connect(self.trails.set_density)
        self.trails.set_density(view.pixels_per_metre)

    # --- the View menu -------------------------------------------------------------------------------------------
    def set_colouring(self, colouring: str):
        if colouring not in COLOURINGS:
            raise ValueError(f"expected a colouring, one of {', '.join(COLOURINGS)}; got {colouring!r}")
        self.colouring = colouring
        self.apply_palette()          # the trails drawn so far keep their colours: recolouring erases nothing

    def set_trails(self, on: bool):
        self.trails_on = bool(on)
        self.trails.setVisible(self.trails_on)
        if not on:
            self.trails.clear()

    def set_legend(self, on: bool):
        """Show the key to the robot colours in the canvas corner (over the canvas; the view does not move)."""
        self.legend_on = bool(on)
        self.legend.setVisible(self.legend_on)

    def set_overlay(self, on: bool, sim):
        self.overlay_on = bool(on)
        self.refresh_overlay(sim)
        self.overlay.setVisible(self.overlay_on)

    def refresh_overlay(self, sim):
        """The potential of the document's scenario under the robots, made again only when it changed."""
        if not self.overlay_on:
            return
        from robpath.gui.live.overlay import overlay_key, potential_image

        scenario = self.document.scenario
        radius = float(np.min(sim.radius)) if sim is not None and sim.n_robots else scenario.robot_defaults.radius
        key = overlay_key(scenario, radius)
        if key == self._overlay_key:
            return
        try:
            image, rect, _ = potential_image(scenario, radius)
        except RobpathError as err:
            self.say(f"No potential overlay: {err}")
            image, rect = None, None
        self._overlay_key = key
        if image is None or image.isNull():
            self.overlay.setVisible(False)
            if image is not None:
                self.say("No potential overlay: the scenario has no target")
            return
        self.overlay.set_image(image, rect)

    # --- drawing -------------------------------------------------------------------------------------------------
    def set_live(self, live: bool):
        if live == self.live:
            return
        self.live = live
        self.apply_palette()
        if not live:
            self.scene.robots_item.set_palette(DEFAULT_PALETTE)
            self.editor.refresh()             # the document's robots, where the file puts them

    def set_running(self, running: bool):
        """While running the world and its grid do not change: they are painted once, not every frame."""
        if running:
            self.view.setCacheMode(QGraphicsView.CacheModeFlag.CacheBackground)
            self.view.resetCachedContent()
        else:
            self.view.setCacheMode(QGraphicsView.CacheModeFlag.CacheNone)

    def apply_palette(self):
        colours, names = live_palette(self.colouring, DEFAULT_PALETTE, self.modes)
        self._palette_size = len(colours)
        self.trails.set_palette(colours)
        if self.live:
            self.scene.robots_item.set_palette(colours)
            shown = [(c, n) for c, n in zip(colours, names)]
            if self.colouring == "state":
                shown = shown[:-2] + shown[-1:]
            if self.colouring == "target":
                names = target_legend_names([t.id for t in self.document.scenario.targets])
                shown = shown[:1] + [(c, n) for (c, _), n in zip(shown[1:], names)] + shown[-2:]
            if self.colouring == "connection":
                shown = shown[:-2]
            self.legend.show_palette(LEGEND_TITLES[self.colouring], *zip(*shown))
        else:
            # before a run the editor colours the robots by target (see EditorScene.show_scenario)
            names = target_legend_names([t.id for t in self.document.scenario.targets])
            self.legend.show_palette("Target", DEFAULT_PALETTE[:1 + len(names)], ["nearest at start"] + names)

    def colours(self, sim, connection=None) -> np.ndarray:
        """(N,) palette index of every robot in the current colouring; ``connection`` : real robots' states."""
        target_colours = None
        if self.colouring == "mode" and sim.technique.modes != self.modes:     # a technique switched live
            self.modes = sim.technique.modes
            self.apply_palette()
        if self.colouring == "target":
            target_colours = target_colour(sim.target_index)
        return colour_indices(sim, self.colouring, self._palette_size, target_colours, connection)

    def frame(self, sim, connection=None):
        """Feed the robots item the engine's arrays (by reference) and repaint once."""
        self.scene.robots_item.set_state(sim.pos, sim.heading, sim.radius, self.colours(sim, connection))
        items = self.scene.obstacle_items()
        for k in sim.motion.moving:
            if k < len(items):
                dx, dy = sim.motion.offset[k]
                items[k].setTransform(QTransform.fromTranslate(float(dx), float(dy)))
        self.trails.update()
        self.view.viewport().update()
