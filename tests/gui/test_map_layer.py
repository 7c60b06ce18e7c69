"""File ▸ Import Map…, the map drawn under everything, editing on top of it, and the wavefront overlay."""

import shutil
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPointF

from robpath.gui.editor import map_layer
from robpath.model import MapObstacle

DATA = Path(__file__).resolve().parent.parent / "data" / "movingai"


@pytest.fixture
def map_files(tmp_path):
    for name in ("loop.map", "loop.scen", "random-32-32-20.map"):
        shutil.copy(DATA / name, tmp_path / name)
    return tmp_path


def answer_dialog(monkeypatch, path):
    asked = []

    def ask(cls, parent, directory=""):
        asked.append(directory)
        return str(path) if path else None

    monkeypatch.setattr(map_layer.MapDialogs, "ask", classmethod(ask))
    return asked


def grab_colour(window, xy):
    """The colour the view shows at world point ``xy``."""
    window.view.viewport().repaint()
    image = window.view.viewport().grab().toImage()
    p = window.view.mapFromScene(QPointF(*xy))
    return image.pixelColor(p.x(), p.y())


def test_import_map_opens_the_map_with_its_agents(window, ui, monkeypatch, map_files):
    asked = answer_dialog(monkeypatch, map_files / "loop.map")
    ui.trigger("importMapAction")
    assert asked == [""]
    scenario = window.document.scenario
    assert isinstance(scenario.obstacles[0], MapObstacle) and scenario.technique == "wavefront"
    assert len(scenario.robots) == 3 and (scenario.world.width, scenario.world.height) == (4.0, 4.0)
    assert len(window.map_layer.maps) == 1
    # the block in the middle is drawn dark, the free corridor is not
    block, free = grab_colour(window, (2.0, 2.0)), grab_colour(window, (3.5, 2.0))
    assert block.lightness() < 90 < free.lightness()
    # the robots and targets are drawn above the map: the map sits under everything
    assert window.map_layer.zValue() < min(item.zValue() for item in window.scene.items()
                                           if item is not window.map_layer)


def test_import_map_is_in_the_file_menu(window):
    file_menu = window.menuBar().actions()[0].menu()
    assert "importMapAction" in [a.objectName() for a in file_menu.actions()]


def test_a_robot_is_placed_on_free_cells_only(window, ui, monkeypatch, map_files):
    answer_dialog(monkeypatch, map_files / "loop.map")
    ui.trigger("importMapAction")
    before = len(window.document.scenario.robots)
    ui.trigger("placeRobotAction")
    ui.click((2.0, 2.0))                       # on the block
    assert len(window.document.scenario.robots) == before
    ui.click((3.5, 3.5))                       # in the corridor
    assert len(window.document.scenario.robots) == before + 1


def test_a_bad_map_is_reported_and_the_document_stays(window, ui, monkeypatch, map_files, dialog_log):
    (map_files / "bad.map").write_text("type octile\nheight 1\nwidth 2\nmap\n.x\n")
    answer_dialog(monkeypatch, map_files / "bad.map")
    before = window.document.scenario
    ui.trigger("importMapAction")
    assert window.document.scenario is before
    assert len(dialog_log.errors) == 1 and "bad.map:5: expected a cell symbol" in dialog_log.errors[0]


def test_cancelling_the_dialog_changes_nothing(window, ui, monkeypatch):
    answer_dialog(monkeypatch, None)
    before = window.document.scenario
    ui.trigger("importMapAction")
    assert window.document.scenario is before


def test_the_overlay_shows_the_wavefront_field(window, ui, monkeypatch, map_files):
    answer_dialog(monkeypatch, map_files / "random-32-32-20.map")
    ui.trigger("importMapAction")
    from dataclasses import replace

    from robpath.model import RobotSpec, Target
    s = window.document.scenario
    window.document.push(replace(s, robots=(RobotSpec(id="r", position=(0.5, 31.5), target="t"),),
                                 targets=(Target(id="t", position=(31.5, 0.5), radius=0.3),)), "add")
    ui.trigger("potentialOverlayAction")
    assert window.simulation.overlay.isVisible()
    # the overlay's image comes from the wavefront technique's own fields
    assert window.simulation.overlay.boundingRect().width() == 32.0
    from robpath.gui.live.overlay import potential_image
    image, rect, u = potential_image(window.document.scenario, 0.3)
    assert not image.isNull() and rect.width() == 32.0
    assert np.nanmin(u) < 1.0 and np.nanmax(u) > 40         # a distance field: 0 at the target, ~45 m away
    assert np.isnan(u).any()                                  # blocked cells are left out
