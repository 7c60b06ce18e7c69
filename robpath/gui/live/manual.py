"""Robot Behaviour: drive one robot by hand (keys or buttons, or "go to a point") while the others navigate.

``ManualDriver`` takes the hand commands into the live run and turns a go-to point into (v, ω) before every
engine step;
``RobotBehaviourDialog`` is the non-modal window that sets them.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QEvent, Qt, Signal
from PySide6.QtWidgets import (
    QAbstractSpinBox,
    QApplication,
    QDialog,
    QDoubleSpinBox,
    QFormLayout,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QPlainTextEdit,
    QPushButton,
    QTextEdit,
    QVBoxLayout,
)

GOAL_TOLERANCE = 0.15     # [m] a go-to robot stops this close to its point
TURN_GAIN = 3.0           # [1/s] ω = gain · heading error, within the robot's turn-rate limit
DEFAULT_SPEED = 0.6       # [m/s] of the arrow keys and buttons
DEFAULT_TURN = 60.0       # [deg/s]
ARROWS = (Qt.Key.Key_Up, Qt.Key.Key_Down, Qt.Key.Key_Left, Qt.Key.Key_Right)
TEXT_FIELDS = (QLineEdit, QAbstractSpinBox, QTextEdit, QPlainTextEdit)    # where the arrows edit text


def typing_in_text_field() -> bool:
    """True while the keyboard focus is in a field the user types into (the arrows and Space belong to it)."""
    return isinstance(QApplication.focusWidget(), TEXT_FIELDS)


class ManualDriver:
    """Hand commands of the live run's robots: ``drive``, ``go_to`` and ``release`` (the Robot behaviour dialog's),
    and ``apply(sim)`` before every step, which steers each go-to robot toward its point.

    ``ManualDriver(run)``: ``run`` (the SimulationController) gives the Simulation with ``live_simulation()``
    (built if needed, and shown on the canvas) and shows a new command at once with ``redraw()``.
    """

    def __init__(self, run):
        self.run = run
        self.goals: dict[int, tuple[float, float]] = {}

    def clear(self):
        self.goals.clear()

    def go_to(self, robot: int, x: float, y: float):
        sim = self.run.live_simulation()
        if sim is not None:
            self.goals[robot] = (float(x), float(y))
            sim.drive(robot, 0.0, 0.0)

    def drive(self, robot: int, v: float, omega_deg: float):
        sim = self.run.live_simulation()
        if sim is not None:
            self.goals.pop(robot, None)
            sim.drive(robot, v, omega_deg)
            self.run.redraw()

    def release(self, robot: int):
        sim = self.run.sim
        if sim is not None:
            self.goals.pop(robot, None)
            if 0 <= robot < sim.n_robots:
                sim.release(robot)
            self.run.redraw()

    def apply(self, sim):
        """Steer every go-to robot toward its point: turn toward it, slow down when facing away, stop on it."""
        for robot, (x, y) in list(self.goals.items()):
            if robot >= sim.n_robots:
                del self.goals[robot]
                continue
            dx, dy = x - sim.pos[robot, 0], y - sim.pos[robot, 1]
            distance = math.hypot(dx, dy)
            if distance <= GOAL_TOLERANCE:
                sim.drive(robot, 0.0, 0.0)
                continue
            error = math.atan2(math.sin(math.atan2(dy, dx) - sim.heading[robot]),
                               math.cos(math.atan2(dy, dx) - sim.heading[robot]))
            limit = float(sim.max_turn_rate[robot])
            omega = float(np.clip(TURN_GAIN * error, -limit, limit))
            v = float(sim.max_speed[robot]) * max(0.0, math.cos(error)) ** 2
            v = min(v, distance / sim.dt)
            sim.drive(robot, v, math.degrees(omega))

    def reached(self, sim, robot: int) -> bool:
        goal = self.goals.get(robot)
        return goal is not None and math.hypot(goal[0] - sim.pos[robot, 0],
                                               goal[1] - sim.pos[robot, 1]) <= GOAL_TOLERANCE


class RobotBehaviourDialog(QDialog):
    """Pick a robot (by id, or by clicking it on the canvas) and drive it. Non-modal.

    Signals: ``pickRequested()`` (the next canvas click picks the robot), ``closedByUser()``.
    ``simulation`` is the SimulationController it drives through.
    """

    pickRequested = Signal()
    closedByUser = Signal()

    def __init__(self, simulation, parent=None):
        super().__init__(parent)
        self.setObjectName("robotBehaviourDialog")
        self.setWindowTitle("Robot behaviour")
        self.setModal(False)
        self.simulation = simulation
        self.robot = -1
        self._v = 0.0
        self._omega = 0.0
        layout = QVBoxLayout(self)
        form = QFormLayout()
        row = QHBoxLayout()
        self.id_edit = QLineEdit(objectName="manualRobotIdEdit")
        self.id_edit.setPlaceholderText("robot id")
        self.id_edit.returnPressed.connect(self._on_id_entered)
        pick = QPushButton("Pick on canvas", objectName="manualPickButton")
        pick.setAutoDefault(False)           # Enter in the id field chooses by id; it does not press this
        pick.clicked.connect(self.pickRequested)
        row.addWidget(self.id_edit)
        row.addWidget(pick)
        form.addRow("Robot", row)
        self.speed = QDoubleSpinBox(objectName="manualSpeedSpin", minimum=0.0, maximum=10.0, value=DEFAULT_SPEED,
                                    singleStep=0.1, suffix=" m/s")
        self.turn = QDoubleSpinBox(objectName="manualTurnSpin", minimum=0.0, maximum=720.0, value=DEFAULT_TURN,
                                   singleStep=10.0, suffix=" °/s")
        form.addRow("Speed", self.speed)
        form.addRow("Turn rate", self.turn)
        layout.addLayout(form)
        pad = QGridLayout()
        for name, text, r, c, slot in (("manualForwardButton", "Forward ↑", 0, 1, self.forward),
                                       ("manualLeftButton", "← Left", 1, 0, self.left),
                                       ("manualStopButton", "Stop", 1, 1, self.stop),
                                       ("manualRightButton", "Right →", 1, 2, self.right),
                                       ("manualBackButton", "Back ↓", 2, 1, self.back)):
            button = QPushButton(text, objectName=name)
            button.setFocusPolicy(Qt.FocusPolicy.NoFocus)     # the arrow keys stay with the dialog
            button.setAutoDefault(False)
            button.clicked.connect(slot)
            pad.addWidget(button, r, c)
        layout.addLayout(pad)
        goto = QHBoxLayout()
        self.goal_x = QDoubleSpinBox(objectName="manualGoalXSpin", minimum=-1e6, maximum=1e6, decimals=2)
        self.goal_y = QDoubleSpinBox(objectName="manualGoalYSpin", minimum=-1e6, maximum=1e6, decimals=2)
        go = QPushButton("Go to point", objectName="manualGoButton")
        go.setAutoDefault(False)
        go.clicked.connect(self.go)
        goto.addWidget(QLabel("x"))
        goto.addWidget(self.goal_x)
        goto.addWidget(QLabel("y"))
        goto.addWidget(self.goal_y)
        goto.addWidget(go)
        layout.addLayout(goto)
        release = QPushButton("Release (back to the technique)", objectName="manualReleaseButton")
        release.setAutoDefault(False)
        release.clicked.connect(self.release)
        layout.addWidget(release)
        self.status = QLabel("No robot chosen", objectName="manualStatusLabel")
        layout.addWidget(self.status)
        simulation.rebuilt.connect(self._forget_robot)       # Start Again, an edit of the robots: a new engine
        simulation.discarded.connect(self._forget_robot)     # New, Open: no engine

    # --- choosing -------------------------------------------------------------------------------------------
    def choose(self, robot: int) -> bool:
        """Drive robot ``robot`` (an index into the simulation's robots) from now on; the previous one is released."""
        sim = self.simulation.ensure_simulation()
        if sim is None or not 0 <= robot < sim.n_robots:
            self.status.setText("No such robot")
            return False
        if self.robot >= 0 and self.robot != robot:
            self.release()
        self.robot = int(robot)
        self._v = self._omega = 0.0
        self.id_edit.setText(sim.ids[robot])
        self.goal_x.setValue(float(sim.pos[robot, 0]))
        self.goal_y.setValue(float(sim.pos[robot, 1]))
        self.simulation.manual.drive(self.robot, 0.0, 0.0)
        self.status.setText(f"Driving {sim.ids[robot]}: arrows or the buttons; Release hands it back")
        # From now on the arrows drive it wherever the focus is in the window or this dialog (but in a text
        # field): the id field gives the focus up, and the application's keys are watched.
        if isinstance(self.focusWidget(), TEXT_FIELDS):
            self.setFocus()
        QApplication.instance().installEventFilter(self)
        return True

    def _forget_robot(self):
        """The simulation was rebuilt or dropped: its hand commands are gone, and so is the chosen robot."""
        if self.robot >= 0:
            self.robot = -1
            self._v = self._omega = 0.0
            self.status.setText("No robot chosen: the simulation started again; choose one to drive")
        self._stop_watching_keys()

    def _stop_watching_keys(self):
        app = QApplication.instance()
        if app is not None:
            app.removeEventFilter(self)

    def choose_id(self, robot_id: str) -> bool:
        sim = self.simulation.ensure_simulation()
        if sim is None or robot_id not in sim.ids:
            self.status.setText(f"No robot called {robot_id!r}")
            return False
        return self.choose(sim.ids.index(robot_id))

    def _on_id_entered(self):
        self.choose_id(self.id_edit.text().strip())

    # --- commands -------------------------------------------------------------------------------------------
    def _send(self, v: float | None = None, omega: float | None = None):
        """Change the speed [m/s] or the turn rate [deg/s] (None: keep it) and drive the chosen robot so."""
        self._v = self._v if v is None else v
        self._omega = self._omega if omega is None else omega
        if self.robot >= 0:
            self.simulation.manual.drive(self.robot, self._v, self._omega)

    def forward(self):
        self._send(v=self.speed.value())

    def back(self):
        self._send(v=-self.speed.value())

    def left(self):
        self._send(omega=self.turn.value())

    def right(self):
        self._send(omega=-self.turn.value())

    def stop(self):
        self._send(0.0, 0.0)

    def go(self):
        if self.robot >= 0:
            self.simulation.manual.go_to(self.robot, self.goal_x.value(), self.goal_y.value())
            self.status.setText(f"Going to ({self.goal_x.value():.2f}, {self.goal_y.value():.2f})")

    def release(self):
        if self.robot >= 0:
            self.simulation.manual.release(self.robot)
            self.status.setText("Released: the technique drives it again")
        self.robot = -1
        self._stop_watching_keys()

    def eventFilter(self, watched, event) -> bool:
        """The arrows drive the chosen robot from any widget of the main window or of this dialog."""
        kind = event.type()
        if kind not in (QEvent.Type.KeyPress, QEvent.Type.KeyRelease) or self.robot < 0 \
                or event.key() not in ARROWS or event.modifiers() & ~Qt.KeyboardModifier.KeypadModifier:
            return False
        window = watched.window() if hasattr(watched, "window") else None
        if window is None or window not in (self, self.parent()) or typing_in_text_field():
            return False
        if kind == QEvent.Type.KeyPress:
            self._press_arrow(event.key())
        elif not event.isAutoRepeat() and event.key() in (Qt.Key.Key_Left, Qt.Key.Key_Right):
            self._send(omega=0.0)        # turning lasts while the key is held; speed stays until Stop
        return True

    def _press_arrow(self, key):
        {Qt.Key.Key_Up: self.forward, Qt.Key.Key_Down: self.back, Qt.Key.Key_Left: self.left,
         Qt.Key.Key_Right: self.right}[Qt.Key(key)]()

    def event(self, event):
        # Space is the window's Start/Pause; in this dialog it stops the robot, so the dialog takes the key
        if event.type() == QEvent.Type.ShortcutOverride and event.key() == Qt.Key.Key_Space \
                and not isinstance(self.focusWidget(), TEXT_FIELDS):
            event.accept()
            return True
        return super().event(event)

    def keyPressEvent(self, event):
        if event.key() == Qt.Key.Key_Space:      # in this dialog Space stops the robot (in the window it runs)
            self.stop()
            event.accept()
            return
        super().keyPressEvent(event)

    def done(self, result):
        self.release()
        self.closedByUser.emit()
        super().done(result)
