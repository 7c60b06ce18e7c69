"""Turns the canvas's signals and the editing actions into undo commands on the document."""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QObject, Signal

from robpath.errors import RobpathError, ScenarioError
from robpath.gui.dialogs import AssignTargetDialog, MessageBox, PlaceRobotsDialog
from robpath.gui.editor import edits
from robpath.gui.editor.canvas import EditorScene
from robpath.gui.editor.document import ScenarioDocument
from robpath.model.entities import RobotGroup, RobotSpec
from robpath.model.parking import ROUND_OFF, room_radius
from robpath.model.placement import expand_robots
from robpath.model.shapes import clear_discs, obstacle_region


class EditorController(QObject):
    """Keeps the scene in step with the document and records every edit the user makes on it.

    ``statusMessage(text)`` reports refusals that need no dialog (no room for a robot here, ...).
    """

    statusMessage = Signal(str)

    def __init__(self, document: ScenarioDocument, scene: EditorScene, dialog_parent=None):
        super().__init__(document)
        self.document = document
        self.scene = scene
        self.dialog_parent = dialog_parent
        self._expansion_key = None
        self._expansion = ((), np.empty(0, dtype=np.intp), None)
        scene.obstacleDrawn.connect(self.add_obstacle)
        scene.robotRequested.connect(self.place_robot)
        scene.areaRequested.connect(self.place_robots_in_area)
        scene.targetRequested.connect(self.place_target)
        scene.moveFinished.connect(self.move)
        document.changed.connect(self.refresh)
        self.refresh()

    # --- view of the document ---------------------------------------------------------------------------------
    def expanded_robots(self):
        """(robots, robot_entry, error): the concrete robots, (N,) index of each one's entry in
        ``scenario.robots``, and the placement error message or None. Cached until robots or obstacles change."""
        s = self.document.scenario
        key = (s.robots, s.obstacles, s.targets, s.world, s.robot_defaults, s.sim.seed)
        if key != self._expansion_key:
            self._expansion_key = key
            counts = [e.count if isinstance(e, RobotGroup) else 1 for e in s.robots]
            try:
                robots = expand_robots(s)
                entry = np.repeat(np.arange(len(s.robots), dtype=np.intp), counts)
                error = None
            except ScenarioError as err:
                # A group that no longer fits (an obstacle was drawn over it): show the single robots only.
                singles = [i for i, e in enumerate(s.robots) if isinstance(e, RobotSpec)]
                robots = expand_robots(s.with_(robots=tuple(s.robots[i] for i in singles)))
                entry = np.asarray(singles, dtype=np.intp)
                error = str(err)
            self._expansion = (robots, entry, error)
        return self._expansion

    def refresh(self):
        robots, entry, error = self.expanded_robots()
        self.scene.show_scenario(self.document.scenario, robots, entry)
        if error:
            self.statusMessage.emit(f"Cannot place every robot: {error}")

    # --- edits from the canvas --------------------------------------------------------------------------------
    def add_obstacle(self, obstacle):
        self.document.push(edits.add_obstacle(self.document.scenario, obstacle), f"Draw {obstacle.type}")

    def place_robot(self, x: float, y: float):
        s = self.document.scenario
        radius = s.robot_defaults.radius
        if not self._room_for_robot(x, y, radius):
            self.statusMessage.emit(f"No room for a robot of radius {radius:g} m at ({x:.2f}, {y:.2f})")
            return
        self.document.push(edits.add_robot(s, x, y), "Place robot")

    def place_robots_in_area(self, x0: float, y0: float, x1: float, y1: float):
        area = (x0, y0, x1, y1)
        tried = {}          # the dialog asks before it closes: the placement it accepted is not made twice

        def placed(placement):
            """(the scenario with the robots placed, None) or (None, why they cannot be)."""
            if placement not in tried:
                try:
                    after = edits.add_robots_in_area(self.document.scenario, placement.kind, placement.count, area,
                                                     placement.as_group)
                    tried[placement] = after, self.document.refusal(after)
                except RobpathError as err:
                    tried[placement] = None, str(err)
            return tried[placement]

        placement = PlaceRobotsDialog.ask(self.dialog_parent, area, lambda p: placed(p)[1])
        if placement is None:
            return
        after, refused = placed(placement)
        if refused is not None:
            MessageBox.show_error(self.dialog_parent, refused)
            return
        self.document.push(after, f"Place {placement.count} robots")

    def place_target(self, x: float, y: float):
        w = self.document.scenario.world
        if not (0 <= x <= w.width and 0 <= y <= w.height):
            self.statusMessage.emit("A target must be inside the world")
            return
        s = self.document.scenario
        after = edits.add_target(s, x, y)
        new = after.targets[-1]
        try:
            robots = expand_robots(after)
        except ScenarioError:
            robots = ()
        sent = [r.radius for r in robots if r.target == new.id]
        needed = math.ceil(room_radius(sent) * 10 * (1 - ROUND_OFF)) / 10     # [m] up to a tenth
        if needed > new.radius:
            after = edits.add_target(s, x, y, radius=needed)         # sized for the robots it will draw
        if self.document.push(after, "Place target") and needed > new.radius:
            self.statusMessage.emit(f"Target {new.id} sized for the {len(sent)} robots it draws: radius {needed:g} m")

    def move(self, keys, dx: float, dy: float) -> bool:
        """Move the entries ``keys`` by (dx, dy) [m] as one undo step; False if the move was refused."""
        n = len(keys)
        return self.document.push(edits.move(self.document.scenario, keys, dx, dy),
                                  f"Move {n} item{'s' if n != 1 else ''}")

    # --- edits from actions -----------------------------------------------------------------------------------
    def delete_selection(self):
        keys = self.scene.selected_keys()
        if keys:
            self.scene.clear_selection()
            self.delete_keys(keys)

    def delete_keys(self, keys):
        """Delete the entries named by ``keys`` as one undo step."""
        if not keys:
            return
        self.document.push(edits.delete(self.document.scenario, keys),
                           f"Delete {len(keys)} item{'s' if len(keys) != 1 else ''}")

    def assign_target(self):
        s = self.document.scenario
        robots = [i for kind, i in self.scene.selected_keys() if kind == edits.ROBOT]
        if not robots:
            self.statusMessage.emit("Select robots first, then assign them a target")
            return
        accepted, target_id = AssignTargetDialog.ask(self.dialog_parent, [t.id for t in s.targets])
        if not accepted:
            return
        try:
            after = edits.assign_target(s, robots, target_id)
        except RobpathError as err:
            MessageBox.show_error(self.dialog_parent, str(err))
            return
        self.document.push(after, f"Assign target {target_id or 'nearest'}")

    # --- helpers ----------------------------------------------------------------------------------------------
    def _room_for_robot(self, x: float, y: float, radius: float) -> bool:
        s = self.document.scenario
        if not (radius <= x <= s.world.width - radius and radius <= y <= s.world.height - radius):
            return False
        regions = [obstacle_region(o) for o in s.obstacles]
        if not clear_discs(regions, np.array([[x, y]]), radius)[0]:
            return False
        if any(o.type == "map" for o in s.obstacles):
            from robpath.io.maps import clear_of_maps  # a map's cells are a raster, not regions
            if not clear_of_maps(s, np.array([[x, y]]), radius)[0]:
                return False
        robots = self.expanded_robots()[0]
        if robots:
            xy = np.array([r.position for r in robots], dtype=float)
            reach = np.array([r.radius for r in robots], dtype=float) + radius
            if np.any(np.hypot(xy[:, 0] - x, xy[:, 1] - y) < reach):
                return False
        return True
