"""The live simulation in the window: one Simulation built from the document, one QTimer, one canvas update a tick.

Each tick runs ``steps_per_tick`` engine steps through the *stepper* (the simulated one now; a real-robot stepper
can take its place), then hands the engine's arrays to the robots item by reference and repaints once. Edits of
the document reach the engine at once: obstacles, targets, field parameters and the technique are patched in, an
edit of the robots or the world rebuilds the simulation (see ``engine_sync``).
"""

from __future__ import annotations

import time
from collections import deque

import numpy as np
from PySide6.QtCore import QEvent, QObject, Qt, QTimer, Signal
from PySide6.QtWidgets import QGraphicsView

from robpath.errors import RobpathError
from robpath.gui import engine_sync
from robpath.gui.live_layers import Legend, OverlayItem, TrailsItem, colour_indices, live_palette
from robpath.gui.manual import ManualDriver
from robpath.gui.robots_item import DEFAULT_PALETTE

TICK_MS = 15                  # [ms] timer interval at normal speed (~60 frames per second)
MAX_STEPS_PER_TICK = 512
MAX_TICK_MS = 960             # slowest: one step almost every second
RATE_WINDOW_S = 1.0           # [s] the fps and speed readouts average over this much wall time
COLOURINGS = ("state", "mode", "target", "connection")
LEGEND_TITLES = {"state": "Petri-net state", "mode": "Escape mode", "target": "Target", "connection": "Connection"}


class SimulatedStepper:
    """Advances the engine by integrating its own commands (the Simulation mode)."""

    name = "simulation"

    def advance(self, sim):
        return sim.step()

    def stop(self):
        """Nothing to stop: the simulated robots stand still when the engine does."""


class SimulationController(QObject):
    """Owns the Simulation of ``document`` and the timer that runs it on ``view``'s scene.

    Signals: ``stepped(step_count)`` after every tick that stepped; ``stateChanged(running)`` on Start/Pause;
    ``rebuilt()`` when a new Simulation was built; ``discarded()`` when it was dropped (New, Open);
    ``finished()`` when every robot has arrived (the run pauses);
    ``statusChanged()`` when the readouts (``status_text``) changed; ``statusMessage(text)`` for the status bar.
    """

    stepped = Signal(int)
    stateChanged = Signal(bool)
    rebuilt = Signal()
    discarded = Signal()
    finished = Signal()
    statusChanged = Signal()
    statusMessage = Signal(str)

    def __init__(self, document, scene, view, editor, parent=None):
        super().__init__(parent)
        self.document = document
        self.scene = scene
        self.view = view
        self.editor = editor                  # EditorController: the robots' expansion and the editor's redraw
        self.sim = None
        self.stepper = SimulatedStepper()
        self.manual = ManualDriver()
        self.live = False                     # the canvas shows the engine's state, not the document's robots
        self.steps_per_tick = 1
        self.colouring = "state"
        self.trails_on = True
        self.legend_on = True
        self.overlay_on = False
        self.tick_count = 0
        self.frame_hook = None                # called with the view after each frame (recording)
        self._synced = None                   # the scenario the engine reflects
        self._preview = None                  # (obstacle index, dx, dy) of an obstacle being dragged live
        self._overlay_key = None
        self._frames = deque()                # wall times of painted frames
        self._samples = deque()               # (wall time, simulated time)
        self._last_status = 0.0
        self.timer = QTimer(self)
        self.timer.setInterval(TICK_MS)
        self.timer.timeout.connect(self.tick)
        self.trails = TrailsItem()
        self.overlay = OverlayItem()
        self.overlay.setVisible(False)
        scene.addItem(self.trails)
        scene.addItem(self.overlay)
        self.legend = Legend(view)             # floats over the canvas: it never changes the world's fit
        self.legend.setVisible(self.legend_on)
        self._apply_palette()
        view.viewport().installEventFilter(self)
        view.zoomChanged.connect(self.trails.set_density)
        self.trails.set_density(view.pixels_per_metre)
        document.changed.connect(self.on_document_changed)

    # --- the simulation ---------------------------------------------------------------------------------------
    @property
    def running(self) -> bool:
        return self.timer.isActive()

    def ensure_simulation(self):
        """The Simulation of the current document, built if needed; None (and a message) if it cannot be."""
        if self.sim is None:
            self._build()
        return self.sim

    def _build(self) -> bool:
        from robpath.engine.simulation import Simulation

        scenario = self.document.scenario
        try:
            sim = Simulation(scenario)
        except RobpathError as err:
            self.sim = None
            self.statusMessage.emit(f"Cannot simulate this scenario: {err}")
            return False
        self.sim = sim
        self._synced = scenario
        self._preview = None
        self.manual.clear()
        self.trails.set_world(scenario.world.width, scenario.world.height)
        self.rebuilt.emit()
        return True

    def discard(self):
        """Forget the simulation (New, Open): the canvas shows the document again."""
        self.pause()
        self.sim = None
        self._synced = None
        self.manual.clear()
        self._set_live(False)
        self.trails.clear()
        self.statusChanged.emit()
        self.discarded.emit()

    def set_stepper(self, stepper):
        """Use another way of advancing the engine (``stepper.advance(sim) -> events``; ``stepper.stop()`` on
        every pause), e.g. real robots. A stepper with a ``period`` [s] sets the tick: one step every period."""
        self.pause()
        self.stepper = stepper
        period = getattr(stepper, "period", None)
        if period is not None:
            self.steps_per_tick = 1
            self.timer.setTimerType(Qt.TimerType.PreciseTimer)
            self.timer.setInterval(max(1, round(period * 1000)))
        else:
            self.timer.setTimerType(Qt.TimerType.CoarseTimer)
            self.timer.setInterval(TICK_MS)
        self.statusChanged.emit()

    # --- Run menu ---------------------------------------------------------------------------------------------
    def start(self):
        if self.ensure_simulation() is None:
            return
        if self.sim.n_robots == 0:
            self.statusMessage.emit("Nothing to run: place robots first")
            return
        self._set_live(True)
        if not self.timer.isActive():
            self._frames.clear()
            self._samples.clear()
            # The world and its grid do not change while running: paint them once, not every frame.
            self.view.setCacheMode(QGraphicsView.CacheModeFlag.CacheBackground)
            self.view.resetCachedContent()
            self.timer.start()
            self.stateChanged.emit(True)
        self.statusChanged.emit()

    def pause(self):
        """Stop the clock; the stepper stops the robots too (real robots are sent stop commands)."""
        self.stepper.stop()
        if self.timer.isActive():
            self.timer.stop()
            self.view.setCacheMode(QGraphicsView.CacheModeFlag.CacheNone)
            self.stateChanged.emit(False)
            self.statusChanged.emit()

    def step_once(self):
        """Exactly one engine step and one frame; pauses a running simulation first."""
        self.pause()
        if self.ensure_simulation() is None:
            return
        self._set_live(True)
        self._advance(1)
        self._frame()
        if self.run_ended():
            self._end_run()

    def faster(self):
        if self.timer.interval() > TICK_MS:
            self.timer.setInterval(self.timer.interval() // 2)
        else:
            self.steps_per_tick = min(MAX_STEPS_PER_TICK, self.steps_per_tick * 2)
        self._speed_message()

    def slower(self):
        if self.steps_per_tick > 1:
            self.steps_per_tick //= 2
        else:
            self.timer.setInterval(min(MAX_TICK_MS, max(TICK_MS, self.timer.interval()) * 2))
        self._speed_message()

    def _speed_message(self):
        self.statusMessage.emit(f"{self.steps_per_tick} step{'s' if self.steps_per_tick > 1 else ''} per frame, "
                                f"a frame every {self.timer.interval()} ms")
        self.statusChanged.emit()

    def tick(self):
        """One timer tick: k engine steps, then one frame."""
        if self.sim is None:
            self.pause()
            return
        self._advance(self.steps_per_tick)
        self._frame()
        if self.run_ended():
            self._end_run()

    def run_ended(self) -> bool:
        """Every robot has arrived (and none is driven by hand), or a simulated run's step count is the scenario's
        step budget (``sim.max_steps``, where ``robpath run`` stops); Start goes on past the budget."""
        sim = self.sim
        if sim is None:
            return False
        if sim.all_arrived and not sim.manual.any():
            return True
        return self.stepper.name == SimulatedStepper.name and sim.step_count == self.document.scenario.sim.max_steps

    def _end_run(self):
        """Pause and say so: the status bar, and ``finished`` for the run summary."""
        self.pause()
        sim = self.sim
        if sim.all_arrived:
            self.statusMessage.emit(f"Every robot arrived after {sim.step_count} steps ({sim.time:.1f} s)")
        else:
            self.statusMessage.emit(f"Step budget of {sim.step_count} steps spent ({sim.time:.1f} s): "
                                    f"{int(np.count_nonzero(sim.arrived))} of {sim.n_robots} arrived")
        self.finished.emit()

    def _advance(self, steps: int):
        sim = self.sim
        colours = self._colours()
        for _ in range(steps):
            if self.manual.goals:
                self.manual.apply(sim)
            self.stepper.advance(sim)
            if self.trails_on:
                self.trails.stamp(sim.pos, colours)
            if self.run_ended():          # a fast run stops where `robpath run` would, not a few steps later
                break
        self.tick_count += 1
        self._samples.append((time.perf_counter(), sim.time))
        self.stepped.emit(sim.step_count)

    # --- Manual Command menu ----------------------------------------------------------------------------------
    def start_again(self):
        """Back to the initial state exactly: a fresh Simulation of the document, paused at step 0."""
        self.pause()
        self._build()
        self.trails.clear()
        self._set_live(self.sim is not None)
        self._frame()
        self.statusMessage.emit("Started again from the initial state")

    def redraw(self):
        """One frame of the current state (colours included), without stepping."""
        self._frame()

    def refresh_screen(self):
        """Clear the trails and redraw."""
        self.trails.clear()
        self._frame()

    def drive(self, robot: int, v: float, omega_deg: float):
        sim = self.ensure_simulation()
        if sim is not None:
            self._set_live(True)
            self.manual.drive(sim, robot, v, omega_deg)
            self._frame()

    def go_to(self, robot: int, x: float, y: float):
        sim = self.ensure_simulation()
        if sim is not None:
            self._set_live(True)
            self.manual.go_to(sim, robot, x, y)

    def release(self, robot: int):
        if self.sim is not None:
            self.manual.release(self.sim, robot)
            self._frame()

    def preview_obstacle_offset(self, index: int, dx: float, dy: float):
        """While obstacle ``index`` of the document is dragged by (dx, dy) [m], the engine has it there already."""
        if self.sim is None or self._synced is None or index >= len(self._synced.obstacles):
            return
        from robpath.model.obstacles import translated

        obstacles = list(self._synced.obstacles)
        obstacles[index] = translated(obstacles[index], dx, dy)
        self._preview = (index, dx, dy) if (dx or dy) else None
        engine_sync.set_obstacles(self.sim, obstacles)

    # --- the document -----------------------------------------------------------------------------------------
    def on_document_changed(self):
        after = self.document.scenario
        if not self.live:
            self._apply_palette()             # the editor's key names the targets
        if self.sim is None or self._synced is None:
            self._refresh_overlay()
            return
        plan = engine_sync.plan_sync(self._synced, after)
        if plan.rebuild:
            running = self.running
            self.pause()
            if self._build():
                self.view.resetCachedContent()
                self.trails.clear()
                self.statusMessage.emit("Robots or world edited: the simulation was rebuilt from the scenario")
                if running:
                    self.start()
        elif plan.anything or self._preview is not None:
            self._patch(after, plan)
        self._refresh_overlay()
        if self.live:
            self._frame()

    def _patch(self, after, plan):
        sim = self.sim
        try:
            if plan.technique:
                sim.set_technique(after.technique)
            if plan.field:
                engine_sync.set_field(sim, after.field)
            if plan.obstacles or self._preview is not None:
                engine_sync.set_obstacles(sim, after.obstacles)
            if plan.targets:
                robots = self.editor.expanded_robots()[0]
                engine_sync.set_targets(sim, after, [r.target for r in robots])
        except RobpathError as err:
            self.statusMessage.emit(str(err))
        self._preview = None
        self._synced = after

    # --- View ------------------------------------------------------------------------------------------------
    def set_colouring(self, colouring: str):
        if colouring not in COLOURINGS:
            raise ValueError(f"expected a colouring, one of {', '.join(COLOURINGS)}; got {colouring!r}")
        self.colouring = colouring
        self._apply_palette()          # the trails drawn so far keep their colours: recolouring erases nothing
        self._frame()

    def set_trails(self, on: bool):
        self.trails_on = bool(on)
        self.trails.setVisible(self.trails_on)
        if not on:
            self.trails.clear()

    def set_legend(self, on: bool):
        """Show the key to the robot colours in the canvas corner (over the canvas; the view does not move)."""
        self.legend_on = bool(on)
        self.legend.setVisible(self.legend_on)

    def set_overlay(self, on: bool):
        self.overlay_on = bool(on)
        self._refresh_overlay()
        self.overlay.setVisible(self.overlay_on)

    def _refresh_overlay(self):
        if not self.overlay_on:
            return
        from robpath.gui.overlay import overlay_key, potential_image

        scenario = self.document.scenario
        radius = float(np.min(self.sim.radius)) if self.sim is not None and self.sim.n_robots else \
            scenario.robot_defaults.radius
        key = overlay_key(scenario, radius)
        if key == self._overlay_key:
            return
        try:
            image, rect, _ = potential_image(scenario, radius)
        except RobpathError as err:
            self.statusMessage.emit(f"No potential overlay: {err}")
            image, rect = None, None
        self._overlay_key = key
        if image is None or image.isNull():
            self.overlay.setVisible(False)
            if image is not None:
                self.statusMessage.emit("No potential overlay: the scenario has no target")
            return
        self.overlay.set_image(image, rect)

    # --- drawing ----------------------------------------------------------------------------------------------
    def _set_live(self, live: bool):
        if live == self.live:
            return
        self.live = live
        self._apply_palette()
        if not live:
            self.scene.robots_item.set_palette(DEFAULT_PALETTE)
            self.editor.refresh()             # the document's robots, where the file puts them

    def _apply_palette(self):
        colours, names = live_palette(self.colouring, DEFAULT_PALETTE)
        self._palette_size = len(colours)
        self.trails.set_palette(colours)
        if self.live:
            self.scene.robots_item.set_palette(colours)
            shown = [(c, n) for c, n in zip(colours, names)]
            if self.colouring == "state":
                shown = shown[:-2] + shown[-1:]
            if self.colouring == "target":
                shown = shown[:1 + len(self.document.scenario.targets)] + shown[-2:]
            if self.colouring == "connection":
                shown = shown[:-2]
            self.legend.show_palette(LEGEND_TITLES[self.colouring], *zip(*shown))
        else:
            # before a run the editor colours the robots by target (see EditorScene.show_scenario)
            ids = [t.id for t in self.document.scenario.targets][:len(DEFAULT_PALETTE) - 1]
            self.legend.show_palette("Target", DEFAULT_PALETTE[:1 + len(ids)], ["nearest at start"] + ids)

    def _colours(self) -> np.ndarray:
        target_colours = None
        if self.colouring == "target":
            target_colours = np.where(self.sim.target_index >= 0,
                                      1 + self.sim.target_index % (len(DEFAULT_PALETTE) - 1), 0)
        return colour_indices(self.sim, self.colouring, self._palette_size, target_colours,
                              getattr(self.stepper, "state", None))

    def _frame(self):
        """Feed the robots item the engine's arrays (by reference) and repaint once."""
        sim = self.sim
        if sim is None or not self.live:
            return
        self.scene.robots_item.set_state(sim.pos, sim.heading, sim.radius, self._colours())
        self._place_moving_obstacles()
        self.trails.update()
        self.view.viewport().update()
        if self.frame_hook is not None:
            self.frame_hook(self.view)
        now = time.perf_counter()
        if now - self._last_status > 0.25 or not self.running:
            self._last_status = now
            self.statusChanged.emit()

    def _place_moving_obstacles(self):
        from PySide6.QtGui import QTransform

        sim = self.sim
        items = self.scene.obstacle_items()
        for k in sim.motion.moving:
            if k < len(items):
                dx, dy = sim.motion.offset[k]
                items[k].setTransform(QTransform.fromTranslate(float(dx), float(dy)))

    def eventFilter(self, watched, event) -> bool:
        if event.type() == QEvent.Type.Paint:
            now = time.perf_counter()
            self._frames.append(now)
            while self._frames and now - self._frames[0] > RATE_WINDOW_S:
                self._frames.popleft()
        return False

    # --- readouts --------------------------------------------------------------------------------------------
    def frames_per_second(self) -> float:
        if len(self._frames) < 2 or not self.running:
            return 0.0
        return (len(self._frames) - 1) / max(self._frames[-1] - self._frames[0], 1e-9)

    def real_time_factor(self) -> float:
        while len(self._samples) > 2 and self._samples[-1][0] - self._samples[0][0] > RATE_WINDOW_S:
            self._samples.popleft()
        if len(self._samples) < 2 or not self.running:
            return 0.0
        (w0, s0), (w1, s1) = self._samples[0], self._samples[-1]
        return (s1 - s0) / max(w1 - w0, 1e-9)

    def status_text(self) -> str:
        sim = self.sim
        if sim is None:
            return "not started"
        reachable = int(np.count_nonzero(sim.target_index >= 0))
        arrived = f"arrived {int(np.count_nonzero(sim.arrived))}/{reachable if reachable else sim.n_robots}"
        clock = f"step {sim.step_count} · t {sim.time:.2f} s"
        if not self.running:
            return f"paused · {clock} · {arrived}"           # the speed is on the toolbar
        return (f"running · {clock} · {self.real_time_factor():.1f}× real time · {arrived} · "
                f"{self.frames_per_second():.0f} fps")
