"""The run's readouts: frames painted per second, simulated seconds per wall-clock second, and the status text."""

from __future__ import annotations

import time
from collections import deque

import numpy as np
from PySide6.QtCore import QEvent, QObject

RATE_WINDOW_S = 1.0           # [s] the fps and speed readouts average over this much wall time
STATUS_EVERY_S = 0.25         # [s] while running, the status text is refreshed at most this often


class RunReadouts(QObject):
    """``RunReadouts(viewport)``: counts the paints of ``viewport``; ``sample(sim_time)`` after every tick.

    The rates are 0 while paused (``running`` False); ``restart()`` when a run starts forgets the old samples.
    """

    def __init__(self, viewport, parent=None):
        super().__init__(parent)
        self._frames = deque()                # wall times of painted frames
        self._samples = deque()               # (wall time, simulated time)
        self._last_status = 0.0
        viewport.installEventFilter(self)

    def restart(self):
        self._frames.clear()
        self._samples.clear()

    def sample(self, sim_time: float):
        self._samples.append((time.perf_counter(), sim_time))

    def status_due(self, running: bool) -> bool:
        """True when the status text should be shown again: always when paused, else every STATUS_EVERY_S."""
        now = time.perf_counter()
        if now - self._last_status > STATUS_EVERY_S or not running:
            self._last_status = now
            return True
        return False

    def eventFilter(self, watched, event) -> bool:
        if event.type() == QEvent.Type.Paint:
            now = time.perf_counter()
            self._frames.append(now)
            while self._frames and now - self._frames[0] > RATE_WINDOW_S:
                self._frames.popleft()
        return False

    def frames_per_second(self, running: bool) -> float:
        if len(self._frames) < 2 or not running:
            return 0.0
        return (len(self._frames) - 1) / max(self._frames[-1] - self._frames[0], 1e-9)

    def real_time_factor(self, running: bool) -> float:
        while len(self._samples) > 2 and self._samples[-1][0] - self._samples[0][0] > RATE_WINDOW_S:
            self._samples.popleft()
        if len(self._samples) < 2 or not running:
            return 0.0
        (w0, s0), (w1, s1) = self._samples[0], self._samples[-1]
        return (s1 - s0) / max(w1 - w0, 1e-9)

    def status_text(self, sim, running: bool) -> str:
        """"running · step 120 · t 12.00 s · 3.1× real time · arrived 2/4 · 60 fps" (paused: no rates)."""
        if sim is None:
            return "not started"
        reachable = int(np.count_nonzero(sim.target_index >= 0))
        arrived = f"arrived {int(np.count_nonzero(sim.arrived))}/{reachable if reachable else sim.n_robots}"
        clock = f"step {sim.step_count} · t {sim.time:.2f} s"
        if not running:
            return f"paused · {clock} · {arrived}"           # the speed is on the toolbar
        return (f"running · {clock} · {self.real_time_factor(running):.1f}× real time · {arrived} · "
                f"{self.frames_per_second(running):.0f} fps")
