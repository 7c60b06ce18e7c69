"""New, Save, Open, Open Recent, broken files, the modified marker and the close prompt."""

from pathlib import Path

from PySide6.QtWidgets import QMenu

from robpath.gui import MainWindow, dialogs
from robpath.gui.dialogs import AreaPlacement
from robpath.io import load_scenario, save_scenario
from robpath.model.entities import RobotSpec, Target
from robpath.model.obstacles import (
    CircleObstacle,
    LObstacle,
    PointObstacle,
    PolygonObstacle,
    RectObstacle,
    UObstacle,
    WallObstacle,
)
from robpath.model.scenario import Scenario

EVERY_KIND = Scenario(
    name="Every kind",
    obstacles=(RectObstacle(id="o1", center=(10, 10), size=(4, 2), angle=15),
               CircleObstacle(id="o2", center=(20, 20), radius=1.5),
               PointObstacle(id="o3", position=(30, 30)),
               PolygonObstacle(id="o4", points=((2, 40), (6, 40), (4, 44))),
               WallObstacle(id="o5", points=((40, 5), (40, 25), (55, 25)), thickness=0.3),
               UObstacle(id="o6", center=(50, 45), size=(8, 6), thickness=0.5),
               LObstacle(id="o7", center=(70, 20), size=(6, 6), thickness=0.5, angle=90)),
    robots=(RobotSpec(id="r1", position=(5, 5)), RobotSpec(id="r2", position=(6, 9), heading=90, target="t2")),
    targets=(Target(id="t1", position=(90, 60)), Target(id="t2", position=(90, 10))),
)


def test_save_and_reopen_gives_an_equal_scenario(window, ui, dialog_log, tmp_path, settings):
    window.document.reset(EVERY_KIND)
    dialog_log.placement = AreaPlacement(40, "random", True)
    ui.trigger("placeRobotsInAreaAction")
    ui.drag((60, 50), (80, 65))
    ui.trigger("drawRectAction")
    ui.drag((80, 30), (85, 40))
    edited = window.document.scenario
    assert window.isWindowModified()
    path = tmp_path / "edited.yaml"
    assert window.save_as(path)
    assert not window.isWindowModified()
    assert window.document.path == path
    assert "edited.yaml" in window.windowTitle()
    assert load_scenario(path) == edited

    other = MainWindow(settings=settings)
    try:
        assert other.open_scenario(path)
        assert other.document.scenario == edited
        assert not other.isWindowModified()
        assert other.controller.expanded_robots()[2] is None
    finally:
        other.document.undo_stack.setClean()
        other.close()
        other.deleteLater()


def test_save_writes_to_the_current_file(window, ui, tmp_path):
    path = tmp_path / "s.yaml"
    save_scenario(EVERY_KIND, path)
    assert window.open_scenario(path)
    ui.trigger("drawPointAction")
    ui.click((60, 60))
    ui.trigger("saveAction")
    assert load_scenario(path).obstacles[-1] == window.document.scenario.obstacles[-1]
    assert not window.document.dirty


def test_open_a_broken_file_shows_the_message_and_keeps_the_document(window, ui, dialog_log, tmp_path):
    ui.trigger("drawRectAction")
    ui.drag((10, 10), (20, 15))
    before, steps = window.document.scenario, window.undo_stack.count()
    broken = tmp_path / "broken.yaml"
    broken.write_text("version: 1\nobstacles:\n  - {type: circle, center: north, radius: 1}\n")
    assert not window.open_scenario(broken)
    assert len(dialog_log.errors) == 1
    message = dialog_log.errors[0]
    assert "broken.yaml" in message and "\n" not in message
    assert window.document.scenario == before
    assert window.undo_stack.count() == steps and window.document.path is None
    assert window.isWindowModified()


def test_open_a_missing_file_is_reported(window, dialog_log, tmp_path):
    assert not window.open_scenario(tmp_path / "nowhere.yaml")
    assert len(dialog_log.errors) == 1 and "nowhere.yaml" in dialog_log.errors[0]


def test_title_shows_the_modified_marker(window, ui):
    assert window.windowTitle() == "Untitled[*] — RobPath"
    assert not window.isWindowModified()
    ui.trigger("drawPointAction")
    ui.click((20, 20))
    assert window.isWindowModified()
    ui.trigger("undoAction")
    assert not window.isWindowModified()


def test_close_with_unsaved_changes_asks(window, ui, dialog_log):
    ui.trigger("drawPointAction")
    ui.click((20, 20))
    dialog_log.unsaved_answer = dialogs.UnsavedChanges.CANCEL
    assert not window.close()
    assert dialog_log.unsaved_asked == 1 and window.isVisible()
    dialog_log.unsaved_answer = dialogs.UnsavedChanges.DISCARD
    assert window.close()
    assert dialog_log.unsaved_asked == 2


def test_new_asks_and_starts_empty(window, ui, dialog_log):
    ui.trigger("drawPointAction")
    ui.click((20, 20))
    dialog_log.unsaved_answer = dialogs.UnsavedChanges.CANCEL
    ui.trigger("newAction")
    assert len(window.document.scenario.obstacles) == 1
    dialog_log.unsaved_answer = dialogs.UnsavedChanges.DISCARD
    ui.trigger("newAction")
    assert window.document.scenario == Scenario() and window.undo_stack.count() == 0


def test_open_recent_lists_opened_files(window, tmp_path, monkeypatch):
    paths = []
    for name in ("a.yaml", "b.yaml"):
        paths.append(tmp_path / name)
        save_scenario(EVERY_KIND.with_(name=name), paths[-1])
        assert window.open_scenario(paths[-1])
    assert [Path(p).name for p in window.recent_files()] == ["b.yaml", "a.yaml"]
    menu = window.findChild(QMenu, "recentMenu")
    window.populate_recent_menu()
    entries = [a for a in menu.actions() if a.data()]
    assert [Path(a.data()).name for a in entries] == ["b.yaml", "a.yaml"]
    entries[1].trigger()
    assert window.document.scenario.name == "a.yaml"
