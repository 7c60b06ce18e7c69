"""The live run in the window: the lifecycle of the one Simulation built from the document, driven step by step
by a ``Stepper`` on a ``RunClock``.

Each tick runs ``steps_per_tick`` steps through the stepper (the simulated one, or real robots: the controller
does not ask which), then draws one frame. The other jobs are parts of their own, which this class wires together
and speaks for (the menus, docks and tests talk to it alone):

- ``run_clock.RunClock`` : the timer and its pace;
- ``engine_sync.EngineFollower`` : edits of the document patched into the running engine, or a rebuild;
- ``manual.ManualDriver`` : robots driven by hand;
- ``live_view.LiveView`` : the View menu's options and the frame drawn from the engine;
- ``run_readouts.RunReadouts`` : frames per second, the real-time factor and the status text.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QObject, Signal

from robpath.errors import RobpathError
from robpath.gui.live.engine_sync import EngineFollower
from robpath.gui.live.live_view import LiveView
from robpath.gui.live.manual import ManualDriver
from robpath.gui.live.run_clock import TICK_MS, RunClock  # noqa: F401  (TICK_MS: the normal tick, imported from here)
from robpath.gui.live.run_readouts import RunReadouts
from robpath.gui.live.stepper import SimulatedStepper, Stepper


class SimulationController(QObject):
    """Owns the Simulation of ``document`` (``sim``, None until needed) and runs it on ``view``'s scene.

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
        self.view = view
        self.editor = editor                  # EditorController: the robots' expansion and the editor's redraw
        self.sim = None
        self.stepper: Stepper = SimulatedStepper()
        self.manual = ManualDriver(self)     # robots driven by hand (the Robot behaviour dialog)
        self.tick_count = 0
        self.frame_hook = None                # called with the view after each frame (recording)
        self.clock = RunClock(self, self.tick)
        self.follower = EngineFollower()
        self.drawing = LiveView(document, scene, view, editor, self.statusMessage.emit)
        self.readouts = RunReadouts(view.viewport(), self)
        document.changed.connect(self.on_document_changed)

    # --- the parts' state, as the window's code and its tests know it -----------------------------------------
    running = property(lambda self: self.clock.running)
    timer = property(lambda self: self.clock.timer)
    live = property(lambda self: self.drawing.live)
    colouring = property(lambda self: self.drawing.colouring)
    trails_on = property(lambda self: self.drawing.trails_on)
    legend_on = property(lambda self: self.drawing.legend_on)
    overlay_on = property(lambda self: self.drawing.overlay_on)
    trails = property(lambda self: self.drawing.trails)
    legend = property(lambda self: self.drawing.legend)
    overlay = property(lambda self: self.drawing.overlay)

    @property
    def steps_per_tick(self) -> int:
        return self.clock.steps_per_tick

    @steps_per_tick.setter
    def steps_per_tick(self, steps: int):
        self.clock.steps_per_tick = steps

    # --- the simulation ---------------------------------------------------------------------------------------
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
        self.follower.start(scenario)
        self.manual.clear()
        self.drawing.trails.set_world(scenario.world.width, scenario.world.height)
        self.rebuilt.emit()
        return True

    def discard(self):
        """Forget the simulation (New, Open): the canvas shows the document again."""
        self.pause()
        self.sim = None
        self.follower.stop()
        self.manual.clear()
        self.drawing.set_live(False)
        self.drawing.trails.clear()
        self.statusChanged.emit()
        self.discarded.emit()

    def start_again(self):
        """Back to the initial state exactly: a fresh Simulation of the document, paused at step 0."""
        self.pause()
        self._build()
        self.drawing.trails.clear()
        self.drawing.set_live(self.sim is not None)
        self.redraw()
        self.statusMessage.emit("Started again from the initial state")

    def set_stepper(self, stepper: Stepper):
        """Advance the engine with ``stepper`` from now on (pausing first); a stepper with a ``period`` sets the
        tick: one step every period."""
        self.pause()
        self.stepper = stepper
        self.clock.follow(stepper.period)
        self.statusChanged.emit()

    # --- Run menu ---------------------------------------------------------------------------------------------
    def start(self):
        if self.ensure_simulation() is None:
            return
        if self.sim.n_robots == 0:
            self.statusMessage.emit("Nothing to run: place robots first")
            return
        self.drawing.set_live(True)
        if self.clock.start():
            self.readouts.restart()
            self.drawing.set_running(True)
            self.stateChanged.emit(True)
        self.statusChanged.emit()

    def pause(self):
        """Stop the clock; the stepper stops the robots too (real robots are sent stop commands)."""
        self.stepper.stop()
        if self.clock.stop():
            self.drawing.set_running(False)
            self.stateChanged.emit(False)
            self.statusChanged.emit()

    def step_once(self):
        """Exactly one engine step and one frame; pauses a running simulation first."""
        self.pause()
        if self.ensure_simulation() is None:
            return
        self.drawing.set_live(True)
        self._run_steps(1)

    def tick(self):
        """One timer tick: k engine steps, then one frame."""
        if self.sim is None:
            self.pause()
            return
        self._run_steps(self.clock.steps_per_tick)

    def _run_steps(self, steps: int):
        self.advance(steps)
        self.redraw()
        if self.run_ended():
            self._end_run()

    def faster(self):
        self.clock.faster()
        self._speed_message()

    def slower(self):
        self.clock.slower()
        self._speed_message()

    def _speed_message(self):
        self.statusMessage.emit(self.clock.pace_text())
        self.statusChanged.emit()

    def run_ended(self) -> bool:
        """Every robot has arrived (and none is driven by hand), or the step count is the scenario's step budget
        (``sim.max_steps``, where ``robpath run`` stops) for a stepper that keeps one; Start goes on past it."""
        sim = self.sim
        if sim is None:
            return False
        if sim.all_arrived and not sim.manual.any():
            return True
        return self.stepper.step_budget and sim.step_count == self.document.scenario.sim.max_steps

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

    def advance(self, steps: int):
        """``steps`` steps of the stepper (fewer if the run ends, or once they have taken the clock's frame budget),
        stamping the trails; no frame is drawn."""
        sim = self.sim
        drawing = self.drawing
        colours = drawing.colours(sim, self.stepper.state)
        deadline = self.clock.frame_deadline()
        for done in range(steps):
            if done and self.clock.now() > deadline:
                break
            if self.manual.goals:
                self.manual.apply(sim)
            self.stepper.advance(sim)
            if drawing.trails_on:
                drawing.trails.stamp(sim.pos, colours)
            if self.run_ended():          # a fast run stops where `robpath run` would, not a few steps later
                break
        self.tick_count += 1
        self.readouts.sample(sim.time)
        self.stepped.emit(sim.step_count)

    # --- Manual Command menu, and the hand commands' way in -------------------------------------------------------
    def redraw(self):
        """One frame of the current state (colours included), without stepping."""
        if self.sim is None or not self.drawing.live:
            return
        self.drawing.frame(self.sim, self.stepper.state)
        if self.frame_hook is not None:
            self.frame_hook(self.view)
        if self.readouts.status_due(self.running):
            self.statusChanged.emit()

    def refresh_screen(self):
        """Clear the trails and redraw."""
        self.drawing.trails.clear()
        self.redraw()

    def live_simulation(self):
        """The Simulation, built if needed, with the canvas showing it (None if it cannot be built)."""
        sim = self.ensure_simulation()
        if sim is not None:
            self.drawing.set_live(True)
        return sim

    def preview_obstacle_offset(self, index: int, dx: float, dy: float):
        """While obstacle ``index`` of the document is dragged by (dx, dy) [m], the engine has it there already."""
        if self.sim is not None:
            self.follower.preview(self.sim, index, dx, dy)

    # --- the document -----------------------------------------------------------------------------------------
    def on_document_changed(self):
        if not self.drawing.live:
            self.drawing.apply_palette()      # the editor's key names the targets
        if self.sim is not None and self.follower.synced is not None:
            try:
                if self.follower.follow(self.sim, self.document.scenario, self._robot_targets):
                    self._rebuild_after_edit()
            except RobpathError as err:
                self.statusMessage.emit(str(err))
        self.drawing.refresh_overlay(self.sim)
        self.redraw()

    def _robot_targets(self) -> list:
        return [r.target for r in self.editor.expanded_robots()[0]]

    def _rebuild_after_edit(self):
        running = self.running
        self.pause()
        if self._build():
            self.view.resetCachedContent()
            self.drawing.trails.clear()
            self.statusMessage.emit("Robots or world edited: the simulation was rebuilt from the scenario")
            if running:
                self.start()

    # --- View -------------------------------------------------------------------------------------------------
    def set_colouring(self, colouring: str):
        self.drawing.set_colouring(colouring)
        self.redraw()

    def set_trails(self, on: bool):
        self.drawing.set_trails(on)

    def set_legend(self, on: bool):
        self.drawing.set_legend(on)

    def set_overlay(self, on: bool):
        self.drawing.set_overlay(on, self.sim)

    # --- readouts ---------------------------------------------------------------------------------------------
    def status_text(self) -> str:
        return self.readouts.status_text(self.sim, self.running)
