"""The live run's clock: one QTimer and its pace (engine steps per tick, milliseconds between ticks)."""

from __future__ import annotations

import time

from PySide6.QtCore import Qt, QTimer

TICK_MS = 15                  # [ms] timer interval at normal speed (~60 frames per second)
MAX_STEPS_PER_TICK = 512
MAX_TICK_MS = 960             # slowest: one step almost every second
FRAME_BUDGET_S = 0.25         # [s] a tick's steps stop once they have taken this long, so that the window still
                              # answers the mouse and the keys (Pause, Slower) four times a second however heavy
                              # each step is at 512 steps a frame


class RunClock:
    """``RunClock(parent, on_tick)``: while running, ``timer`` calls ``on_tick()`` every ``timer.interval()`` ms,
    and each tick is ``steps_per_tick`` engine steps.

    A tick stops stepping early once its steps have taken FRAME_BUDGET_S (``frame_deadline``), at least one step
    done. Faster doubles the steps per tick once the interval is back at TICK_MS; Slower halves them down to one, then
    doubles the interval up to MAX_TICK_MS. ``follow(period)`` ties the tick to a stepper's period [s] (one step
    every period, on a precise timer); ``follow(None)`` gives the pace back to Faster and Slower.
    """

    def __init__(self, parent, on_tick, now=time.perf_counter):
        self.steps_per_tick = 1
        self.now = now                                # [s] the clock the frame budget is measured on
        self.timer = QTimer(parent)
        self.timer.setInterval(TICK_MS)
        self.timer.timeout.connect(on_tick)

    @property
    def running(self) -> bool:
        return self.timer.isActive()

    def start(self) -> bool:
        """Start ticking; True if it was stopped (False: it runs already)."""
        if self.timer.isActive():
            return False
        self.timer.start()
        return True

    def stop(self) -> bool:
        """Stop ticking; True if it was running."""
        if not self.timer.isActive():
            return False
        self.timer.stop()
        return True

    def frame_deadline(self) -> float:
        """The time (``now()``) by which a tick's steps should stop: FRAME_BUDGET_S from now."""
        return self.now() + FRAME_BUDGET_S

    def follow(self, period: float | None):
        if period is not None:
            self.steps_per_tick = 1
            self.timer.setTimerType(Qt.TimerType.PreciseTimer)
            self.timer.setInterval(max(1, round(period * 1000)))
        else:
            self.timer.setTimerType(Qt.TimerType.CoarseTimer)
            self.timer.setInterval(TICK_MS)

    def faster(self):
        if self.timer.interval() > TICK_MS:
            self.timer.setInterval(self.timer.interval() // 2)
        else:
            self.steps_per_tick = min(MAX_STEPS_PER_TICK, self.steps_per_tick * 2)

    def slower(self):
        if self.steps_per_tick > 1:
            self.steps_per_tick //= 2
        else:
            self.timer.setInterval(min(MAX_TICK_MS, max(TICK_MS, self.timer.interval()) * 2))

    def pace_text(self) -> str:
        """"2 steps per frame, a frame every 15 ms"."""
        steps = self.steps_per_tick
        return f"{steps} step{'s' if steps > 1 else ''} per frame, a frame every {self.timer.interval()} ms"
