"""The live run drives whatever ``Stepper`` it is given: a stepper of the test's own, started and paused with
Space, moves the robots its way, is stopped on every pause, sets the tick with its period, keeps or ignores the
step budget, and colours the robots by its connection states."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from robpath.gui.live.run_clock import TICK_MS
from robpath.gui.live.stepper import SimulatedStepper, Stepper
from robpath.gui.real.real_mode import RealStepper
from robpath.model.entities import RobotSpec
from robpath.model.params import SimParams, World
from robpath.model.scenario import Scenario

SLIDE = 0.1           # [m] the test's stepper moves every robot this far along +x a step


class SlidingStepper:
    """Every step slides every robot SLIDE along +x, measured as real robots' poses are (``sim.observe``)."""

    name = "sliding"

    def __init__(self, n_robots: int, period=None, step_budget=False):
        self.period = period
        self.step_budget = step_budget
        self.state = np.array([1, 2] * n_robots, np.int8)[:n_robots]      # connected, lost, ...
        self.steps = 0
        self.stops = 0

    def advance(self, sim):
        self.steps += 1
        return sim.observe(sim.pos + (SLIDE, 0.0), sim.heading)

    def stop(self):
        self.stops += 1


def two_robots(max_steps: int = 20000) -> Scenario:
    """Two robots and no target: nothing ever arrives, so only Pause or the step budget ends a run."""
    return Scenario(world=World(50.0, 10.0, False), sim=SimParams(max_steps=max_steps),
                    robots=(RobotSpec(id="a", position=(1.0, 3.0)), RobotSpec(id="b", position=(1.0, 7.0))))


def opened(window, scenario, stepper):
    window.document.reset(scenario)
    window.view.fit_world()
    ctl = window.simulation
    assert ctl.ensure_simulation() is not None
    ctl.set_stepper(stepper)
    window.view.setFocus()
    return ctl


def space(window):
    QTest.keyClick(window.view, Qt.Key.Key_Space)


def test_both_steppers_follow_the_protocol():
    run = type("Run", (), {"period": 0.05, "state": np.zeros(2, np.int8)})()
    assert isinstance(SimulatedStepper(), Stepper) and isinstance(RealStepper(run), Stepper)
    assert isinstance(SlidingStepper(2), Stepper)
    assert not isinstance(object(), Stepper)


def test_space_runs_the_given_stepper_and_pausing_stops_it(window, qtbot):
    stepper = SlidingStepper(2)
    ctl = opened(window, two_robots(), stepper)
    start_x = ctl.sim.pos[:, 0].copy()
    space(window)
    assert ctl.running
    qtbot.waitUntil(lambda: stepper.steps >= 3)
    stops = stepper.stops
    space(window)
    assert not ctl.running and stepper.stops == stops + 1
    sim = ctl.sim
    assert sim.step_count == stepper.steps                 # every step was the stepper's, none the engine's own
    np.testing.assert_allclose(sim.pos[:, 0], start_x + SLIDE * stepper.steps)
    np.testing.assert_allclose(sim.pos[:, 1], (3.0, 7.0))


@pytest.mark.parametrize("step_budget", [True, False])
def test_the_step_budget_ends_a_run_only_for_a_stepper_that_keeps_one(window, qtbot, step_budget):
    stepper = SlidingStepper(2, step_budget=step_budget)
    ctl = opened(window, two_robots(max_steps=4), stepper)
    if step_budget:
        with qtbot.waitSignal(ctl.finished):
            space(window)
        assert not ctl.running and ctl.sim.step_count == 4 and stepper.stops >= 1
    else:
        space(window)
        qtbot.waitUntil(lambda: ctl.sim.step_count > 8)
        assert ctl.running
        space(window)
        assert not ctl.running


def test_a_stepper_with_a_period_sets_the_tick_and_its_states_colour_the_robots(window, qtbot):
    stepper = SlidingStepper(2, period=0.04)
    ctl = opened(window, two_robots(), stepper)
    assert ctl.timer.interval() == 40 and ctl.timer.timerType() == Qt.TimerType.PreciseTimer
    ctl.set_colouring("connection")
    space(window)
    qtbot.waitUntil(lambda: stepper.steps >= 1)
    space(window)
    assert list(window.scene.robots_item.colour_index) == [1, 2]          # the stepper's connection states
    ctl.set_stepper(SimulatedStepper())
    assert ctl.timer.interval() == TICK_MS and ctl.timer.timerType() == Qt.TimerType.CoarseTimer


def test_a_link_failure_while_paused_is_reported_once_and_no_step_follows():
    from robpath.errors import HardwareError

    class BrokenRun:
        period, state, ticks = 0.05, np.zeros(2, np.int8), 0

        def read_poses(self):
            raise HardwareError("the socket closed")

        def tick(self):
            raise AssertionError("a failed link is not ticked")

    errors = []
    stepper = RealStepper(BrokenRun(), on_error=errors.append)
    assert stepper.poll() is False and stepper.poll() is False
    assert [str(e) for e in errors] == ["the socket closed"]
    assert stepper.advance(None) == []


class SlowStepper(SlidingStepper):
    """Each step takes 0.1 s of the run clock's time (a clock of the test's own, so nothing sleeps)."""

    def __init__(self, n_robots: int):
        super().__init__(n_robots)
        self.now = 0.0

    def clock(self) -> float:
        return self.now

    def advance(self, sim):
        self.now += 0.1
        return super().advance(sim)


def test_a_frame_of_heavy_steps_stops_at_its_budget_so_the_window_answers(window, qtbot):
    """At 512 steps a frame, a world whose steps take 5 ms froze the window for 2.6 s a frame (a fuzzer's world
    with the wavefront replanning): a tick now stops once its steps have taken the frame budget."""
    from robpath.gui.live.run_clock import FRAME_BUDGET_S, MAX_STEPS_PER_TICK

    stepper = SlowStepper(2)
    ctl = opened(window, two_robots(), stepper)
    ctl.clock.now = stepper.clock
    for _ in range(12):
        QTest.keyClick(window.view, Qt.Key.Key_BracketRight)      # Faster, to the most steps a frame
    assert ctl.clock.steps_per_tick == MAX_STEPS_PER_TICK
    space(window)
    qtbot.waitUntil(lambda: ctl.tick_count >= 2)
    space(window)
    per_tick = int(FRAME_BUDGET_S / 0.1) + 1                       # the step that crosses the budget is the last
    assert stepper.steps == per_tick * ctl.tick_count
