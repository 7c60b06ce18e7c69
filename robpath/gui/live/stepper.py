"""What the live run needs from whatever advances the world: the ``Stepper`` protocol, and the simulated one.

The window's run (``SimulationController``) calls ``advance(sim)`` once a step and ``stop()`` on every pause, and
reads the four attributes below; it never asks which stepper it has. ``SimulatedStepper`` integrates the engine's
own commands; ``real_mode.RealStepper`` reads real robots' poses and sends them the engine's commands.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Stepper(Protocol):
    """Advances a Simulation one step at a time for the live run.

    name : what moves the robots ("simulation", "real robots"), for the readouts.
    period : [s] of wall time between two steps that the stepper needs (real robots' command period; the run
        then takes one step every period), or None: the run's own pace (Faster, Slower) decides.
    step_budget : True when the run pauses at the scenario's step budget (``sim.max_steps``) as ``robpath run``
        does; real robots go on until they arrive.
    state : (N,) int8 per-robot connection state (``hardware.realmode.LinkState``) for the "connection"
        colouring, or None when the stepper has no connections.
    advance(sim) : one step of ``sim``; returns the step's events (none while a step is not taken yet).
    stop() : the robots stand still; called on every pause, so it is cheap to call twice.
    """

    name: str
    period: float | None
    step_budget: bool
    state: np.ndarray | None

    def advance(self, sim) -> list: ...

    def stop(self) -> None: ...


class SimulatedStepper:
    """Advances the engine by integrating its own commands (the Simulation mode)."""

    name = "simulation"
    period = None
    step_budget = True
    state = None

    def advance(self, sim) -> list:
        return sim.step()

    def stop(self) -> None:
        """Nothing to stop: the simulated robots stand still when the engine does."""
