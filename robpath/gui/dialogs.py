"""The editor's dialogs, each behind a classmethod that tests replace (no modal dialog ever runs in a test)."""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFileDialog,
    QFormLayout,
    QMessageBox,
    QSpinBox,
    QWidget,
)

SCENARIO_FILTER = "Scenarios (*.yaml *.yml);;All files (*)"
MAX_AREA_ROBOTS = 1000


def titled_form(dialog: QDialog, title: str, name: str) -> QFormLayout:
    """The dialog's title and object name set, and its form layout (rows are added to it, OK/Cancel last)."""
    dialog.setWindowTitle(title)
    dialog.setObjectName(name)
    return QFormLayout(dialog)


def add_ok_cancel(dialog: QDialog, form: QFormLayout) -> None:
    """The last row of a form dialog: OK accepts it, Cancel rejects it."""
    buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel)
    buttons.accepted.connect(dialog.accept)
    buttons.rejected.connect(dialog.reject)
    form.addRow(buttons)


class MessageBox:
    @classmethod
    def show_error(cls, parent, text: str):
        QMessageBox.critical(parent, "RobPath", text)

    @classmethod
    def show_info(cls, parent, text: str):
        QMessageBox.information(parent, "RobPath", text)


class CheckedDialog(QDialog):
    """A form dialog that asks ``refusal(value())`` before it closes (None: accepted). On a refusal it says why,
    after ``refused_heading``, and stays open with what was typed, the box ``refused_box`` names focused."""

    refused_heading = ""

    def __init__(self, parent, refusal=None):
        super().__init__(parent)
        self._refusal = refusal

    def value(self):
        raise NotImplementedError

    def refused_box(self, text: str) -> QWidget | None:
        return None

    def accept(self):
        text = self._refusal(self.value()) if self._refusal is not None else None
        if text is None:
            super().accept()
            return
        MessageBox.show_error(self, self.refused_heading + text)
        box = self.refused_box(text)
        if box is not None:
            box.setFocus()
            box.selectAll()


class UnsavedChanges:
    SAVE, DISCARD, CANCEL = "save", "discard", "cancel"

    @classmethod
    def ask(cls, parent, name: str) -> str:
        """"save", "discard" or "cancel" for the unsaved document called ``name``."""
        box = QMessageBox(QMessageBox.Icon.Warning, "RobPath", f"Save the changes to {name}?",
                          QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard
                          | QMessageBox.StandardButton.Cancel, parent)
        answer = box.exec()
        return {QMessageBox.StandardButton.Save: cls.SAVE,
                QMessageBox.StandardButton.Discard: cls.DISCARD}.get(QMessageBox.StandardButton(answer), cls.CANCEL)


class Confirm:
    @classmethod
    def ask(cls, parent, text: str) -> bool:
        """True when the user answers OK to ``text``."""
        answer = QMessageBox.question(parent, "RobPath", text,
                                      QMessageBox.StandardButton.Ok | QMessageBox.StandardButton.Cancel,
                                      QMessageBox.StandardButton.Cancel)
        return answer == QMessageBox.StandardButton.Ok


class NewWorldDialog(QDialog):
    """File ▸ New: the size of the new world and whether its border is a wall."""

    def __init__(self, parent, world):
        super().__init__(parent)
        form = titled_form(self, "New scenario", "newWorldDialog")
        self.width_box = QDoubleSpinBox(objectName="newWorldWidthSpin")
        self.height_box = QDoubleSpinBox(objectName="newWorldHeightSpin")
        for box, value, what in ((self.width_box, world.width, "Width"), (self.height_box, world.height, "Height")):
            box.setRange(0.1, 1e6)
            box.setDecimals(2)
            box.setSuffix(" m")
            box.setValue(float(value))
            box.setToolTip(f"{what} of the world [metres]")
        self.walls = QCheckBox("The border is a wall", objectName="newWorldWallsCheck")
        self.walls.setChecked(bool(world.walls))
        form.addRow("World width", self.width_box)
        form.addRow("World height", self.height_box)
        form.addRow(self.walls)
        add_ok_cancel(self, form)

    def world(self):
        from robpath.model.params import World

        return World(self.width_box.value(), self.height_box.value(), self.walls.isChecked())

    @classmethod
    def ask(cls, parent, world):
        """The World of the new scenario (``world`` proposed), or None when cancelled."""
        dialog = cls(parent, world)
        return dialog.world() if dialog.exec() == QDialog.DialogCode.Accepted else None


class FileDialogs:
    @classmethod
    def open_path(cls, parent, directory: str = "") -> str | None:
        path, _ = QFileDialog.getOpenFileName(parent, "Open scenario", directory, SCENARIO_FILTER)
        return path or None

    @classmethod
    def save_path(cls, parent, suggestion: str = "") -> str | None:
        path, _ = QFileDialog.getSaveFileName(parent, "Save scenario", suggestion, SCENARIO_FILTER)
        return path or None

    @classmethod
    def record_path(cls, parent, suggestion: str = "run.gif") -> str | None:
        path, _ = QFileDialog.getSaveFileName(parent, "Record the run", suggestion, RECORDING_FILTER)
        return path or None


RECORDING_FILTER = "Animations (*.gif *.mp4);;All files (*)"


@dataclass(frozen=True)
class AreaPlacement:
    count: int
    kind: str            # "grid" | "random"
    as_group: bool       # keep one group entry, or write the robots out one by one


class PlaceRobotsDialog(CheckedDialog):
    """How many robots to put in the dragged area, and how; a placement that cannot be made (more robots than fit)
    keeps it open, so that the count can be lowered without dragging the area again."""

    def __init__(self, parent=None, count: int = 20, refusal=None):
        super().__init__(parent, refusal)     # AreaPlacement → why it cannot be placed, or None
        form = titled_form(self, "Place robots in area", "placeRobotsDialog")
        self.count = QSpinBox(objectName="robotCountSpin")
        self.count.setRange(1, MAX_AREA_ROBOTS)
        self.count.setValue(count)
        self.kind = QComboBox(objectName="robotLayoutCombo")
        self.kind.addItem("Grid", "grid")
        self.kind.addItem("Random", "random")
        self.as_group = QCheckBox("Keep as one group entry in the file", objectName="robotGroupCheck")
        self.as_group.setChecked(True)
        form.addRow("Number of robots", self.count)
        form.addRow("Layout", self.kind)
        form.addRow(self.as_group)
        add_ok_cancel(self, form)

    def placement(self) -> AreaPlacement:
        return AreaPlacement(self.count.value(), self.kind.currentData(), self.as_group.isChecked())

    value = placement

    def refused_box(self, text: str) -> QWidget:
        return self.count

    @classmethod
    def ask(cls, parent, area, refusal=None) -> AreaPlacement | None:
        """The placement for the dragged ``area``, or None when cancelled; ``refusal`` (AreaPlacement → message or
        None) keeps the dialog open on a placement that cannot be made."""
        dialog = cls(parent, refusal=refusal)
        return dialog.placement() if dialog.exec() == QDialog.DialogCode.Accepted else None


NEAREST = None          # the "nearest target at start" choice of AssignTargetDialog


class AssignTargetDialog(QDialog):
    """Choose a target id, or "nearest", for the selected robots."""

    def __init__(self, parent, target_ids):
        super().__init__(parent)
        form = titled_form(self, "Assign target", "assignTargetDialog")
        self.target = QComboBox(objectName="assignTargetCombo")
        self.target.addItem("Nearest at start", NEAREST)
        for target_id in target_ids:
            self.target.addItem(target_id, target_id)
        form.addRow("Target", self.target)
        add_ok_cancel(self, form)

    @classmethod
    def ask(cls, parent, target_ids) -> tuple[bool, str | None]:
        """(accepted, target id or None for the nearest)."""
        dialog = cls(parent, target_ids)
        if dialog.exec() != QDialog.DialogCode.Accepted:
            return False, None
        return True, dialog.target.currentData()


# (FieldParams attribute, label, minimum, maximum, decimals, suffix) of the Parameters dialog, in the file's order
FIELD_ROWS = (
    ("delta", "Attractive gain δ", 0.0, 1e4, 3, " 1/s"),
    ("m", "Attraction exponent m", 0.01, 10.0, 2, ""),
    ("alpha", "Obstacle repulsive gain α", 0.0, 1e6, 3, ""),
    ("rho0", "Obstacle influence ρ0", 0.0, 1e3, 3, " m"),
    ("n", "Target-factor exponent n", 0.0, 20.0, 2, ""),
    ("length_scale", "Length scale L_g", 1e-3, 1e4, 3, " m"),
    ("robot_alpha", "Robot repulsive gain α", 0.0, 1e6, 3, ""),
    ("robot_rho0", "Robot influence ρ0", 0.0, 1e3, 3, " m"),
    ("robot_vortex", "Rotational weight between robots", 0.0, 100.0, 2, ""),
    ("robot_horizon", "Avoidance horizon τ (0: off)", 0.0, 60.0, 2, " s"),
)
# (FieldParams attribute, label) of its switches
FIELD_SWITCHES = (("robot_bounded_push", "Bounded push between moving robots"),)


class ParametersDialog(CheckedDialog):
    """The potential-field parameters of the scenario: the paper's (δ, m, α, ρ0, n, L_g, robot α, robot ρ0) and the
    crowd terms (the rotational weight, the avoidance horizon, the bounded push; ``docs/crowds.md``)."""

    refused_heading = "Not applied: "

    def __init__(self, parent, field_params, refusal=None):
        super().__init__(parent, refusal)     # FieldParams → the loader's message, or None when accepted
        self._params = field_params
        form = titled_form(self, "Field parameters", "parametersDialog")
        self.boxes: dict[str, QDoubleSpinBox] = {}
        for name, label, low, high, decimals, suffix in FIELD_ROWS:
            box = QDoubleSpinBox(objectName=f"parameter_{name}Spin")
            box.setRange(low, high)
            box.setDecimals(decimals)
            box.setSuffix(suffix)
            box.setValue(float(getattr(field_params, name)))
            self.boxes[name] = box
            form.addRow(label, box)
        self.switches: dict[str, QCheckBox] = {}
        for name, label in FIELD_SWITCHES:
            check = QCheckBox(label, objectName=f"parameter_{name}Check")
            check.setChecked(bool(getattr(field_params, name)))
            self.switches[name] = check
            form.addRow(check)
        add_ok_cancel(self, form)

    def params(self):
        names = {f.name for f in fields(self._params)}
        values = {k: box.value() for k, box in self.boxes.items()}
        values.update({k: check.isChecked() for k, check in self.switches.items()})
        return replace(self._params, **{k: v for k, v in values.items() if k in names})

    value = params

    def refused_box(self, text: str) -> QWidget | None:
        """The box of the parameter the loader's message names (``field.rho0: ...``)."""
        key = text.split("field.", 1)[-1].split(":", 1)[0] if "field." in text else None
        return self.boxes.get(key)

    @classmethod
    def ask(cls, parent, field_params, refusal=None):
        """The edited FieldParams, or None when cancelled; ``refusal`` (FieldParams → message or None) keeps the
        dialog open on values the file format refuses."""
        dialog = cls(parent, field_params, refusal)
        return dialog.params() if dialog.exec() == QDialog.DialogCode.Accepted else None
