"""The property panel: edit the selected entry's numbers (or the scenario's, when nothing is selected).

Every change is one undo command; consecutive changes of one field merge into one step.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

from PySide6.QtCore import QSize, Signal
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDockWidget,
    QDoubleSpinBox,
    QFormLayout,
    QLabel,
    QLineEdit,
    QSpinBox,
    QWidget,
)

from robpath.errors import ScenarioError
from robpath.gui.editor import edits
from robpath.model.entities import GROUP_KINDS, RobotGroup, RobotSpec, Target
from robpath.model.obstacles import KINDS, translated
from robpath.model.placement import expand_robots

BIG = 1e6            # [m] spin-box bound: large enough for any world, finite so the box stays usable
DEFAULT_TEXT = "default"


@dataclass(frozen=True)
class FieldSpec:
    """One editable number (or text, flag, choice) of an entry. ``kind``: float | int | optional | text | bool |
    target | choice. ``optional`` floats show "default" for None (the robot_defaults value)."""

    name: str
    label: str
    get: Callable
    set: Callable
    kind: str = "float"
    minimum: float = -BIG
    maximum: float = BIG
    decimals: int = 3
    suffix: str = ""
    choices: tuple = ()
    tip: str = ""            # what the number means; the tooltip adds its unit (from the suffix)


def _coord(attr: str, i: int, label: str, **kw) -> FieldSpec:
    def get(e):
        return getattr(e, attr)[i]

    def set_(e, v):
        values = list(getattr(e, attr))
        values[i] = v
        return replace(e, **{attr: tuple(values)})
    return FieldSpec(f"{attr}.{i}", label, get, set_, **kw)


def _attr(attr: str, label: str, **kw) -> FieldSpec:
    return FieldSpec(attr, label, lambda e: getattr(e, attr), lambda e, v: replace(e, **{attr: v}), **kw)


def _first_vertex(attr: str, i: int, label: str) -> FieldSpec:
    """A coordinate of a point list's first vertex; editing it moves the whole obstacle."""
    def get(e):
        return getattr(e, attr)[0][i]

    def set_(e, v):
        delta = v - get(e)
        return translated(e, delta if i == 0 else 0.0, delta if i == 1 else 0.0)
    return FieldSpec(f"{attr}.0.{i}", label, get, set_, suffix=" m")


_POSITION = [_coord("position", 0, "x", suffix=" m", tip="x of the centre"),
             _coord("position", 1, "y", suffix=" m", tip="y of the centre")]
SMALLEST_SIZE = 1e-3         # [m] the least a size, radius or thickness box goes down to
SUFFIXES = {"m": " m", "deg": "°", "": ""}


def kind_fields(kind) -> list[FieldSpec]:
    """The panel's fields of an obstacle kind, from its ``FIELDS`` (``robpath.model.obstacles.base.Field``)."""
    specs = []
    for field in kind.FIELDS:
        if field.value in ("text", "choice") or not field.panel:
            continue                     # set in the file, not in the panel
        tips = field.tips or ("",) * len(field.labels)
        bounds = {"suffix": SUFFIXES[field.unit]}
        if field.unit == "deg":
            bounds.update(minimum=-360, maximum=360, decimals=1)
        elif field.value in ("size", "positive"):
            bounds.update(minimum=SMALLEST_SIZE)
        if field.value == "points":
            specs += [_first_vertex(field.name, i, label) for i, label in enumerate(field.labels)]
        elif len(field.labels) == 2:
            specs += [_coord(field.name, i, label, tip=tip, **bounds)
                      for i, (label, tip) in enumerate(zip(field.labels, tips))]
        else:
            specs.append(_attr(field.name, field.labels[0], tip=tips[0], **bounds))
    return specs


_ROBOT_COMMON = [
    _attr("heading", "Heading", minimum=-360, maximum=360, decimals=1, suffix="°",
          tip="Initial heading, counter-clockwise from +x"),
    _attr("max_speed", "Max speed", kind="optional", minimum=0, maximum=1e3, suffix=" m/s",
          tip="Top speed; \"default\" takes the scenario's robot max speed"),
    _attr("radius", "Radius", kind="optional", minimum=0, maximum=1e3, suffix=" m",
          tip="Body radius; \"default\" takes the scenario's robot radius"),
    _attr("target", "Target", kind="target", tip="The target it is sent to, or the nearest one at the start"),
]

FIELDS: dict[type, list[FieldSpec]] = {
    **{kind: kind_fields(kind) for kind in KINDS.values()},
    Target: _POSITION + [_attr("radius", "Radius", minimum=1e-3, suffix=" m",
                               tip="Radius of the region a robot must reach; the arrived robots park in it")],
    RobotSpec: _POSITION + _ROBOT_COMMON,
    RobotGroup: [_attr("kind", "Layout", kind="choice", choices=GROUP_KINDS, tip="Grid or random placement"),
                 _attr("count", "Count", kind="int", minimum=1, maximum=1_000_000,
                       tip="Number of robots placed in the area")]
                + [_coord("area", i, label, suffix=" m", tip=f"{edge} of the area the robots are placed in")
                   for i, (label, edge) in enumerate((("Area x0", "Left edge"), ("Area y0", "Bottom edge"),
                                                      ("Area x1", "Right edge"), ("Area y1", "Top edge")))]
                + _ROBOT_COMMON,
}


def _world(attr, label, **kw):
    return FieldSpec(f"world.{attr}", label, lambda s: getattr(s.world, attr),
                     lambda s, v: s.with_(world=replace(s.world, **{attr: v})), **kw)


def _defaults(attr, label, **kw):
    return FieldSpec(f"robot_defaults.{attr}", label, lambda s: getattr(s.robot_defaults, attr),
                     lambda s, v: s.with_(robot_defaults=replace(s.robot_defaults, **{attr: v})), **kw)


SCENARIO_FIELDS = [
    FieldSpec("name", "Name", lambda s: s.name, lambda s, v: s.with_(name=v), kind="text",
              tip="The scenario's name, shown in the title bar"),
    _world("width", "World width", minimum=0.1, suffix=" m", tip="Width of the world, from x = 0"),
    _world("height", "World height", minimum=0.1, suffix=" m", tip="Height of the world, from y = 0"),
    _world("walls", "Border is a wall", kind="bool", tip="Whether the robots are repelled by the world's border"),
    _defaults("radius", "Robot radius", minimum=0, maximum=1e3, suffix=" m",
              tip="Radius of every robot that does not set its own"),
    _defaults("max_speed", "Robot max speed", minimum=0, maximum=1e3, suffix=" m/s",
              tip="Top speed of every robot that does not set its own"),
]

UNIT_NAMES = {" m": "metres", " m/s": "metres per second", "°": "degrees"}
EDITOR_WIDTH = 170           # [px] every field's width: the panel is as wide for every selection (no relayout)


def tooltip(spec: FieldSpec) -> str:
    """The field's tooltip: what it means and, for a number, its unit."""
    unit = UNIT_NAMES.get(spec.suffix)
    return f"{spec.tip or spec.label} [{unit}]" if unit else (spec.tip or spec.label)


class _FormBody(QWidget):
    """The panel's body: as wide as its fixed minimum whatever form it holds, so a selection never resizes the
    dock (which would move the canvas under the cursor)."""

    def sizeHint(self) -> QSize:
        return QSize(self.minimumWidth(), super().sizeHint().height())


class PropertyPanel(QDockWidget):
    """A dock with one form for the selection. ``statusMessage(text)`` reports a refused edit."""

    statusMessage = Signal(str)

    def __init__(self, document, scene, parent=None):
        super().__init__("Properties", parent)
        self.setObjectName("propertiesDock")
        self.document = document
        self.scene = scene
        self._key = None             # the entry shown: a key, or None for the scenario itself
        self._signature = None       # what the form was built for; a different one rebuilds it
        self._fields: list[FieldSpec] = []
        self._editors: list[QWidget] = []
        self._body = _FormBody()
        self._body.setObjectName("propertiesBody")
        self._form = QFormLayout(self._body)
        self._form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        self._body.setMinimumWidth(self._widest_label() + EDITOR_WIDTH
                                   + 3 * max(self._form.horizontalSpacing(), 6) + 24)
        self.setWidget(self._body)
        document.changed.connect(self.refresh)
        scene.selectionKeysChanged.connect(self.refresh)
        self.refresh()

    def _widest_label(self) -> int:
        metrics = self.fontMetrics()
        specs = SCENARIO_FIELDS + [spec for fields in FIELDS.values() for spec in fields]
        return max(metrics.horizontalAdvance(spec.label) for spec in specs)

    def editor(self, name: str) -> QWidget:
        """The editor widget of field ``name`` in the current form (for scripts and tests)."""
        for spec, widget in zip(self._fields, self._editors):
            if spec.name == name:
                return widget
        raise KeyError(name)

    # --- form -------------------------------------------------------------------------------------------------
    def refresh(self):
        scenario = self.document.scenario
        keys = self.scene.selected_keys()
        if len(keys) > 1:
            self._show_message(f"{len(keys)} items selected")
            return
        self._key = keys[0] if keys else None
        value = scenario if self._key is None else edits.entry(scenario, self._key)
        fields = SCENARIO_FIELDS if self._key is None else FIELDS[type(value)]
        signature = (self._key, type(value), tuple(t.id for t in scenario.targets))
        if signature != self._signature:
            self._build(fields, signature)
        self._load(value)

    def _show_message(self, text: str):
        self._clear()
        self._signature = ("message", text)
        self._form.addRow(QLabel(text))

    def _clear(self):
        while self._form.rowCount():
            self._form.removeRow(0)
        self._fields, self._editors = [], []

    def _build(self, fields, signature):
        self._clear()
        self._signature = signature
        title = "Scenario" if self._key is None else self._title(signature)
        heading = QLabel(f"<b>{title}</b>")
        heading.setObjectName("propertiesTitle")
        self._form.addRow(heading)
        for index, spec in enumerate(fields):
            widget = self._make_editor(spec)
            widget.setMinimumWidth(EDITOR_WIDTH)
            widget.setToolTip(tooltip(spec))
            widget.setObjectName(f"property_{spec.name}")
            widget.setProperty("fieldIndex", index)
            self._fields.append(spec)
            self._editors.append(widget)
            self._form.addRow(spec.label, widget)
            self._form.labelForField(widget).setToolTip(widget.toolTip())

    def _title(self, signature) -> str:
        key, cls = signature[0], signature[1]
        entry = edits.entry(self.document.scenario, key)
        kind = getattr(cls, "type", None) or {RobotSpec: "robot", RobotGroup: "robot group", Target: "target"}[cls]
        name = getattr(entry, "id", "") or getattr(entry, "id_prefix", "") or ""
        return f"{kind} {name}".strip()

    def _make_editor(self, spec: FieldSpec) -> QWidget:
        if spec.kind in ("float", "optional"):
            box = QDoubleSpinBox()
            box.setDecimals(spec.decimals)
            low = spec.minimum - (1.0 if spec.kind == "optional" else 0.0)
            box.setRange(low, spec.maximum)
            box.setSingleStep(0.1 if spec.decimals >= 2 else 1.0)
            box.setSuffix(spec.suffix)
            if spec.kind == "optional":
                box.setSpecialValueText(DEFAULT_TEXT)     # shown at the minimum, which stands for None
            box.setKeyboardTracking(False)
            box.valueChanged.connect(self._on_edited)
            return box
        if spec.kind == "int":
            box = QSpinBox()
            box.setRange(int(spec.minimum), int(spec.maximum))
            box.setKeyboardTracking(False)
            box.valueChanged.connect(self._on_edited)
            return box
        if spec.kind == "text":
            line = QLineEdit()
            line.editingFinished.connect(self._on_edited)
            return line
        if spec.kind == "bool":
            check = QCheckBox()
            check.toggled.connect(self._on_edited)
            return check
        combo = QComboBox()
        if spec.kind == "target":
            combo.addItem("nearest at start", None)
            for target in self.document.scenario.targets:
                combo.addItem(target.id, target.id)
        else:
            for choice in spec.choices:
                combo.addItem(choice, choice)
        combo.currentIndexChanged.connect(self._on_edited)
        return combo

    def _load(self, value):
        for spec, widget in zip(self._fields, self._editors):
            current = spec.get(value)
            widget.blockSignals(True)
            try:
                if isinstance(widget, QDoubleSpinBox):
                    widget.setValue(widget.minimum() if current is None else float(current))
                elif isinstance(widget, QSpinBox):
                    widget.setValue(int(current))
                elif isinstance(widget, QLineEdit):
                    if widget.text() != current:
                        widget.setText(current)
                        widget.setCursorPosition(0)     # a long name too wide for the panel shows its start
                        widget.setToolTip(f"{tooltip(spec)}:\n{current}")    # and all of it here
                elif isinstance(widget, QCheckBox):
                    widget.setChecked(bool(current))
                elif isinstance(widget, QComboBox):
                    widget.setCurrentIndex(max(0, widget.findData(current)))
            finally:
                widget.blockSignals(False)

    # --- edits ------------------------------------------------------------------------------------------------
    def _on_edited(self, *_):
        widget = self.sender()
        index = widget.property("fieldIndex") if widget is not None else None
        if index is None or index >= len(self._fields):
            return
        spec = self._fields[index]
        value = self._read(spec, widget)
        scenario = self.document.scenario
        if self._key is None:
            after = spec.set(scenario, value)
        else:
            after = edits.replace_entry(scenario, self._key, spec.set(edits.entry(scenario, self._key), value))
        if self._key is not None and self._key[0] == edits.ROBOT and isinstance(edits.entry(after, self._key),
                                                                               RobotGroup):
            try:
                edits.check_group_area(after, self._key)
                expand_robots(after)
            except ScenarioError as err:
                self.statusMessage.emit(str(err))
                self.refresh()
                return
        if not self.document.push(after, f"Edit {spec.label.lower()}", merge_key=(self._key, spec.name)):
            self._load(self.document.scenario if self._key is None else
                       edits.entry(self.document.scenario, self._key))     # refused or unchanged: show what is

    def _read(self, spec: FieldSpec, widget):
        if isinstance(widget, QDoubleSpinBox):
            v = widget.value()
            return None if spec.kind == "optional" and v <= widget.minimum() else float(v)
        if isinstance(widget, QSpinBox):
            return int(widget.value())
        if isinstance(widget, QLineEdit):
            return widget.text()
        if isinstance(widget, QCheckBox):
            return widget.isChecked()
        return widget.currentData()


