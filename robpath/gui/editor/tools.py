"""The canvas's tools: one protocol for every tool, editing and live alike, and the one registry of them.

A tool is a ``CanvasTool`` subclass: class attributes say what it is called, where its action goes (menu, toolbar,
shortcut, icon) and how the canvas looks while it is on; its hooks get the canvas's mouse and key events while it
is the active tool. The registry is the one ordered list of tool classes: the canvas makes one of each, and the
menus, the toolbar, the shortcut table and the status bar's tool label are all built from it, in its order. A new
tool is one class and one ``register`` call (``docs/extending.md``, "A canvas tool").
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import import_module
from typing import Any, ClassVar

from PySide6.QtCore import QPointF, Qt
from PySide6.QtGui import QKeySequence

from robpath.gui.shortcuts import ACTION_SHORTCUTS, CANVAS_KEYS

SELECT = "select"           # the tool the canvas starts with and goes back to (Esc, V)

# The modules of the built-in tools, each listing its tool classes in ``TOOLS``, in menu and toolbar order.
_BUILTIN_MODULES = ("robpath.gui.editor.edit_tools", "robpath.gui.live.live_tools")


@dataclass
class ToolContext:
    """What a tool acts on: the canvas (``EditorScene``) and, for the live tools, the editor controller (edits
    as undo steps) and the simulation controller (the engine, patched live). A canvas without a window has
    only the scene: its editing tools work, its live tools do not."""

    scene: Any
    editor: Any = None
    simulation: Any = None


class CanvasTool:
    """One tool of the canvas. Subclass it, set the attributes, override the hooks you need, ``register`` it.

    Attributes (class attributes)
    -----------------------------
    name : the registry's key ("rect", "drag-obstacle"); ``scene.set_tool(name)`` chooses it
    action : the object name of its QAction ("drawRectAction"); "" for a tool that has no action of its own
    label : its menu text, ``&`` before the mnemonic
    title, hint : the status bar's tool label reads "title: hint"
    tooltip : the action's status tip
    icon : its toolbar icon as an SVG document; a tool without one has no toolbar button
    shortcut : its key sequence ("R"), "" for none; checked against every other key of the window
    menu : the object name of the menu that lists it ("obstacleMenu", "manualMenu", ...); "" for none
    live : a live tool (Manual Command: works on the running engine) rather than an editing tool. A live tool's
        action turns it off when chosen again, and Esc ends it at once (an editing tool's Esc first drops the
        gesture in progress)
    cursor : the canvas's cursor while it is on
    rubber_band : whether a press on empty canvas drags a selection band (Select's)

    Hooks get the scene's ``QGraphicsSceneMouseEvent`` (``scenePos()`` in metres, ``screenPos()`` in pixels) or
    the ``QKeyEvent``. A hook returns True when it handled the event, False to leave it to Qt's own handling
    (selecting and dragging items). ``press`` is called for the left button only; the right button on empty
    canvas is the window's Refresh Screen in every tool.
    """

    name: ClassVar[str] = ""
    action: ClassVar[str] = ""
    label: ClassVar[str] = ""
    title: ClassVar[str] = ""
    hint: ClassVar[str] = ""
    tooltip: ClassVar[str] = ""
    icon: ClassVar[str] = ""
    shortcut: ClassVar[str] = ""
    menu: ClassVar[str] = ""
    live: ClassVar[bool] = False
    cursor: ClassVar[Qt.CursorShape] = Qt.CursorShape.CrossCursor
    rubber_band: ClassVar[bool] = False

    def __init__(self, context: ToolContext):
        self.context = context
        self.scene = context.scene

    # --- the hooks ------------------------------------------------------------------------------------------
    def activate(self):
        """The tool was chosen (after the canvas said so), or chosen again while on: say how it is used, if that
        needs saying."""

    def press(self, event) -> bool:
        return False

    def move(self, event) -> bool:
        return False

    def release(self, event) -> bool:
        return False

    def double_click(self, event) -> bool:
        """A double click's second press; by default a second click."""
        return self.press(event) if event.button() == Qt.MouseButton.LeftButton else False

    def key(self, event) -> bool:
        """A key pressed on the canvas; Esc reaches it first, and the canvas's Esc rule applies if it returns
        False."""
        return False

    @property
    def busy(self) -> bool:
        """A gesture is in progress (a shape half drawn, an obstacle being dragged)."""
        return False

    def cancel(self):
        """Drop the gesture in progress: Esc, or another tool chosen. Nothing of it stays on the canvas."""

    def constrain_drag(self, offset: QPointF) -> QPointF:
        """Where an item that Qt drags by ``offset`` [m] may go (Select snaps it to the grid)."""
        return offset

    @property
    def status_text(self) -> str:
        """The status bar's tool label: "Rectangle: drag it out"."""
        return f"{self.title}: {self.hint}"


def normalised_key(sequence: str) -> str:
    """A key sequence as Qt spells it, so that "ctrl+d" and "Ctrl+D" compare equal."""
    return QKeySequence(sequence).toString(QKeySequence.SequenceFormat.PortableText)


class ToolRegistry:
    """The tool classes in menu and toolbar order; a name, an action name or a key given twice is an error."""

    def __init__(self, tools=()):
        self._tools: dict[str, type[CanvasTool]] = {}
        for tool in tools:
            self.register(tool)

    def register(self, tool: type[CanvasTool]) -> type[CanvasTool]:
        """Add ``tool`` after the others (a class decorator too: it returns the class)."""
        if not tool.name:
            raise ValueError(f"canvas tool {tool.__name__} has no name")
        for other in self._tools.values():
            if other.name == tool.name:
                raise ValueError(f"canvas tool {tool.name!r} is registered twice "
                                 f"({other.__name__} and {tool.__name__})")
            if tool.action and other.action == tool.action:
                raise ValueError(f"canvas tools {other.name!r} and {tool.name!r} both name the action {tool.action}")
        key = normalised_key(tool.shortcut) if tool.shortcut else ""
        if key:
            taken = {normalised_key(k): f"the action {name}" for name, k in ACTION_SHORTCUTS.items()}
            taken.update({normalised_key(k): f"the canvas's {name}" for name, k in CANVAS_KEYS.items()})
            taken.update({normalised_key(t.shortcut): f"the tool {t.name!r}"
                          for t in self._tools.values() if t.shortcut})
            if key in taken:
                raise ValueError(f"canvas tool {tool.name!r}: its key {tool.shortcut} is already {taken[key]}'s")
        self._tools[tool.name] = tool
        return tool

    def unregister(self, name: str):
        del self._tools[name]

    def __iter__(self):
        return iter(list(self._tools.values()))

    def __len__(self) -> int:
        return len(self._tools)

    def __contains__(self, name: str) -> bool:
        return name in self._tools

    def __getitem__(self, name: str) -> type[CanvasTool]:
        return self._tools[name]

    def shortcuts(self) -> dict[str, str]:
        """{action object name: key} of the tools that have both."""
        return {t.action: t.shortcut for t in self._tools.values() if t.action and t.shortcut}


_registry: ToolRegistry | None = None


def registry() -> ToolRegistry:
    """The one registry, holding the built-in tools (loaded on first use: they import the canvas's parts)."""
    global _registry
    if _registry is None:
        _registry = ToolRegistry(tool for module in _BUILTIN_MODULES for tool in import_module(module).TOOLS)
    return _registry


def register(tool: type[CanvasTool]) -> type[CanvasTool]:
    """Add ``tool`` to the registry: windows made from then on have it (menu entry, toolbar button, key)."""
    return registry().register(tool)


def unregister(name: str):
    registry().unregister(name)
