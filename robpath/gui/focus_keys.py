"""Space belongs to a focused check box or radio button, not to the window's Start/Pause shortcut.

Qt offers a key to the focused widget before any shortcut only if the widget asks for it (a ShortcutOverride
accepted); text fields do, check boxes do not, so Space on a focused check box in the properties panel or a dock
started the run instead of toggling the box. ``TogglesKeepSpace`` asks for them: it watches the focus and puts
itself as an event filter on every check box or radio button of its window that gets the focus.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QObject, Qt
from PySide6.QtWidgets import QApplication, QCheckBox, QRadioButton

TOGGLES = (QCheckBox, QRadioButton)      # what Space toggles; a push button keeps Space for Start/Pause


class TogglesKeepSpace(QObject):
    """``TogglesKeepSpace(window)``: in ``window`` and its docks (floating too), Space toggles a focused toggle."""

    def __init__(self, window):
        super().__init__(window)
        self.window_ = window
        QApplication.instance().focusChanged.connect(self._on_focus)

    def _on_focus(self, _old, new):
        if isinstance(new, TOGGLES) and self._owns(new):
            new.installEventFilter(self)          # a second install is no second filter (Qt moves it to the front)

    def _owns(self, widget) -> bool:
        while widget is not None and widget is not self.window_:
            widget = widget.parentWidget()        # a floating dock is a window of its own, still our child
        return widget is self.window_

    def eventFilter(self, watched, event) -> bool:
        if event.type() == QEvent.Type.ShortcutOverride and event.key() == Qt.Key.Key_Space \
                and not event.modifiers() and isinstance(watched, TOGGLES):
            event.accept()                        # the key press goes to the box, which toggles on release
            return True
        return False
