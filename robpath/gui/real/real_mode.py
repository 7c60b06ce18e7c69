"""The Run menu's Real robots mode: the window's engine plans for robots behind a hardware link.

Entering the mode reads the document's ``hardware:`` section (none: the defaults), opens the link and puts a
``RealStepper`` into the SimulationController, so each timer tick (every ``run.period``) reads the measured poses,
plans and sends the commands. Pause, Start Again and the all-arrived pause send stop commands; leaving the mode
and closing the window also close the link. While the mode is on, the robots are coloured by connection state and
a status-bar label counts connected, lost and never-seen robots and the link's dropped datagrams.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QObject, Qt, QTimer
from PySide6.QtWidgets import QLabel

from robpath.errors import HardwareError, RobpathError, ScenarioError
from robpath.gui.dialogs import Confirm, MessageBox
from robpath.gui.live.stepper import SimulatedStepper
from robpath.hardware.realmode import WAIT_FOR_ROBOTS, LinkState

IDLE_POLL_MS = 250        # [ms] while paused, the link is still read this often (connection states stay current)
SIM_ONLY_ACTIONS = ("stepAction", "fasterAction", "slowerAction")    # meaningless for real robots: disabled
DROP_LABELS = (("dropped_malformed", "malformed"), ("dropped_oversized", "oversized"),
               ("dropped_unknown_id", "unknown id"), ("dropped_stale_seq", "stale"),
               ("dropped_bad_mac", "unsigned"), ("dropped_wrong_sender", "wrong sender"))


class RealStepper:
    """The ``Stepper`` of real robots: ``advance(sim)`` is one ``RealRun.tick()``.

    As ``run_real`` does, the engine does not step until every robot has sent a pose, or until ``wait`` [s] have
    passed since Start and some robot is connected (the silent ones then start as lost): a fleet that is still
    switching on is not planned for as if it were stuck. ``period`` [s] is the command period the controller's
    timer follows; ``stop()`` commands every robot to stand still. ``on_error(err)`` is called (once) when the
    link fails during a tick.
    """

    name = "real robots"
    step_budget = False           # real robots run until they arrive (or Pause): no step budget

    def __init__(self, run, on_error=None, wait: float = WAIT_FOR_ROBOTS):
        self.run = run
        self.on_error = on_error
        self.wait = wait
        self.failed = None
        self._started = None               # run.clock() time of the first advance since Start [s]

    @property
    def period(self) -> float:
        return self.run.period

    @property
    def state(self) -> np.ndarray:
        """(N,) int8 LinkState of every robot."""
        return self.run.state

    @property
    def waiting(self) -> bool:
        """True while the engine waits for the robots' first poses (see the class)."""
        run = self.run
        if run.ticks > 0 or run.all_seen():
            return False
        if not np.any(run.state == LinkState.CONNECTED):
            return True
        return self._started is None or run.clock() - self._started < self.wait

    def advance(self, sim):
        if self.failed is not None:
            return []
        try:
            if self._started is None:
                self._started = self.run.clock()
            if self.waiting:
                self.run.read_poses()
                if self.waiting:
                    return []
            return self.run.tick()
        except HardwareError as err:
            self._fail(err)
            return []

    def poll(self) -> bool:
        """While paused: read the robots' poses without stepping, so that their connection states stay current.
        False when the link failed (reported as in ``advance``)."""
        if self.failed is not None:
            return False
        try:
            self.run.read_poses()
        except RobpathError as err:
            self._fail(err)
            return False
        return True

    def _fail(self, err):
        self.failed = err
        if self.on_error is not None:
            self.on_error(err)

    def stop(self):
        self._started = None
        try:
            self.run.stop()
        except HardwareError:
            pass             # the link is gone; the robots' watchdog stops them


class RealMode(QObject):
    """Switches ``window`` (a MainWindow) between Simulation and Real robots mode; ``active`` tells which.

    ``link``, ``run`` and ``stepper`` exist while the mode is on; ``label`` is the status-bar readout. The Run
    menu's two checkable actions show the mode.
    """

    def __init__(self, window, actions, parent=None):
        super().__init__(parent or window)
        self.window = window
        self.actions = actions                # the window's LiveActions
        self.simulation = window.simulation
        self.active = False
        self.config = None
        self.link = None
        self.run = None
        self.stepper = None
        self._link_ids = ()
        self._colouring_before = None
        self._failure = None
        self.label = QLabel()
        self.label.setObjectName("realRobotsLabel")
        self.label.setTextFormat(Qt.TextFormat.RichText)
        self.label.setStyleSheet("QLabel { padding: 0 10px; }")
        self.label.hide()
        window.statusBar().insertPermanentWidget(0, self.label)
        self.idle = QTimer(self)
        self.idle.setInterval(IDLE_POLL_MS)
        self.idle.timeout.connect(self._poll_idle)
        self.simulation.rebuilt.connect(self._on_rebuilt)
        self.simulation.stateChanged.connect(self._on_running)
        self.simulation.statusChanged.connect(self.show_counts)

    # --- entering and leaving -------------------------------------------------------------------------------
    def enter(self) -> bool:
        """Open the link of the document's scenario and drive its robots; False (and an error shown) if not."""
        if self.active:
            return True
        from robpath.model.hardware import HardwareConfig

        ctl = self.simulation
        scenario = self.window.document.scenario
        try:
            config = HardwareConfig.from_mapping(scenario.hardware, base=self._folder())
        except ScenarioError as err:
            return self._refuse(f"The scenario's hardware section is not valid: {err}")
        if ctl.sim is not None and ctl.sim.step_count > 0 and not Confirm.ask(
                self.window, f"Real robots start from where they really are, so the run (now at step "
                             f"{ctl.sim.step_count}) goes back to step 0. Drive the real robots?"):
            self.actions.show_simulation_mode()
            return False
        ctl.start_again()                 # a fresh engine: real robots start wherever they really are
        sim = ctl.sim
        if sim is None:
            return self._refuse("Cannot drive real robots: the scenario cannot be simulated (see the status bar)")
        if sim.n_robots == 0:
            return self._refuse("Cannot drive real robots: the scenario has no robots; place robots first")
        try:
            self._open(config, sim)
        except (HardwareError, ScenarioError) as err:
            return self._refuse(f"Cannot drive real robots: {err}")
        self.active = True
        self._failure = None
        ctl.set_stepper(self.stepper)
        self._colouring_before = ctl.colouring
        self._set_sim_only_actions(False)
        self.actions.show_connection_colouring(True)
        self.label.show()
        self.idle.start()
        self._poll_idle()
        insecure = " (INSECURE: datagrams are not authenticated)" if config.insecure and config.link == "udp" else ""
        self.window.show_status(f"Real robots on {self._where()}{insecure}: Start drives them")
        return True

    def _folder(self):
        """The folder of the document's file, where ``hardware.key_file`` is read from (None when unsaved)."""
        path = self.window.document.path
        return None if path is None else path.parent

    def leave(self, message: bool = True):
        """Stop the robots, close the link and go back to the simulated stepper (idempotent)."""
        if not self.active:
            return
        ctl = self.simulation
        self.active = False
        self.idle.stop()
        ctl.set_stepper(SimulatedStepper())   # pauses first: the real stepper sends the stop commands
        self._close()
        self._set_sim_only_actions(True)
        colouring = ctl.colouring if ctl.colouring != "connection" else self._colouring_before or "state"
        self.actions.show_connection_colouring(False, colouring)
        self.label.hide()
        self.label.clear()
        if message:
            self.window.show_status("Simulation mode: the robots were stopped and the link closed")

    def _open(self, config, sim):
        from robpath.hardware.realmode import RealRun, make_link

        link = make_link(config, sim.ids)
        try:
            run = RealRun(sim, link, config)
            link.connect()
        except BaseException:
            link.close()
            raise
        self.config, self.link, self.run = config, link, run
        self._link_ids = tuple(sim.ids)
        self.stepper = RealStepper(run, on_error=self._on_link_error)

    def _close(self):
        link, self.link, self.run, self.stepper = self.link, None, None, None
        if link is not None:
            link.close()

    def _refuse(self, text: str) -> bool:
        MessageBox.show_error(self.window, text)
        self.actions.show_simulation_mode()
        return False

    def _where(self) -> str:
        config = self.config
        if config.link == "udp":
            try:
                host, port = self.link.address
            except (AttributeError, HardwareError):
                host, port = config.bind
            return f"UDP {host}:{port}"
        return f"rosbridge ws://{config.server[0]}:{config.server[1]}"

    # --- while on -------------------------------------------------------------------------------------------
    def _on_rebuilt(self):
        """The controller built a new Simulation (Start Again, an edit of the robots, Open): follow it."""
        if not self.active:
            return
        from robpath.model.hardware import HardwareConfig

        sim = self.simulation.sim
        try:
            config = HardwareConfig.from_mapping(self.window.document.scenario.hardware, base=self._folder())
            if config == self.config and tuple(sim.ids) == self._link_ids:
                from robpath.hardware.realmode import RealRun

                self.run = RealRun(sim, self.link, config)
                self.stepper.run = self.run
            else:                         # other robots or another link: a new link
                self.stepper.stop()
                self._close()
                if sim.n_robots == 0:
                    raise HardwareError("the scenario has no robots any more")
                self._open(config, sim)
                self.simulation.set_stepper(self.stepper)
        except (HardwareError, ScenarioError) as err:
            self._fail(f"Real robots mode ended: {err}")

    def _on_link_error(self, err):
        self._failure = f"Real robots mode ended: the link failed: {err}"
        QTimer.singleShot(0, self._end_after_failure)

    def _end_after_failure(self):
        if self._failure is not None and self.active:
            self._fail(self._failure)

    def _fail(self, text: str):
        self._failure = None
        self.leave(message=False)
        self._refuse(text)

    def _on_running(self, running: bool):
        if not self.active:
            return
        if running:
            self.idle.stop()
        else:
            self.idle.start()

    def _poll_idle(self):
        """While paused, keep reading the link: the connection colours and counts stay current."""
        if not self.active or self.stepper is None or self.simulation.running:
            return
        if not self.stepper.poll():
            return
        self.simulation.redraw()
        self.show_counts()

    # --- readouts -------------------------------------------------------------------------------------------
    def counts(self) -> dict[str, int]:
        """{"connected", "lost", "never-seen"}: how many robots are in each state now."""
        from robpath.hardware.realmode import STATE_NAMES

        state = self.run.state if self.run is not None else np.zeros(0, np.int8)
        return {name: int(np.count_nonzero(state == k)) for k, name in enumerate(STATE_NAMES)}

    def _drops(self) -> str:
        stats = self.link.stats
        dropped = [f"{getattr(stats, key)} {text}" for key, text in DROP_LABELS if getattr(stats, key)]
        return f"{stats.dropped} dropped" + (f" ({', '.join(dropped)})" if dropped else "")

    def status_text(self) -> str:
        """"Real robots: 4 connected · 1 lost · 0 never seen · 2 dropped (2 malformed)" ("" when off)."""
        if not self.active or self.run is None:
            return ""
        c = self.counts()
        return (f"Real robots: {c['connected']} connected · {c['lost']} lost · {c['never-seen']} never seen · "
                f"{self._drops()}")

    def show_counts(self):
        if not self.active or self.link is None:
            return
        from robpath.gui.live.live_layers import CONNECTION_NAMES, CONNECTION_PALETTE

        c = self.counts()
        parts = [f"<span style='color:{colour}'>&#9679;</span>&nbsp;{c[key]} {name}" for colour, name, key in
                 zip(CONNECTION_PALETTE, CONNECTION_NAMES, ("never-seen", "connected", "lost"))]
        parts = parts[1:] + parts[:1]         # connected, lost, never seen
        self.label.setText(f"<b>Real robots</b> &nbsp;{' &nbsp;'.join(parts)} &nbsp;· {self._drops()}")
        stats = self.link.stats.as_dict()
        ids = self._link_ids
        names = self.run.state_names()
        lines = [f"{self._where()}, a command every {self.run.period * 1000:.0f} ms"]
        lines += [f"{key.replace('_', ' ')}: {value}" for key, value in stats.items()]
        lines += [f"{rid}: {name}" for rid, name in list(zip(ids, names))[:20]]
        if len(ids) > 20:
            lines.append(f"... ({len(ids)} robots)")
        self.label.setToolTip("\n".join(lines))

    def _set_sim_only_actions(self, enabled: bool):
        for name in SIM_ONLY_ACTIONS:
            self.actions[name].setEnabled(enabled)
