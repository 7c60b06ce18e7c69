"""Zoomed far in, a robot's sprite is megabytes: the sprite cache holds a bounded number of bytes, not of sprites.

Found by the GUI fuzz test: wheel turns to the largest zoom on a turning robot took one 27 MB pixmap per heading,
until the process was killed for want of memory.
"""

from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QWheelEvent
from PySide6.QtWidgets import QApplication

from robpath.gui.editor import robots_item
from robpath.model.entities import RobotSpec
from robpath.model.params import World
from robpath.model.scenario import Scenario


def cached_bytes(cache) -> int:
    return sum(p.width() * p.height() * 4 for p in cache.values())


def wheel_in(view, at: QPointF, turns: int):
    viewport = view.viewport()
    for _ in range(turns):
        event = QWheelEvent(at, QPointF(viewport.mapToGlobal(at.toPoint())), QPoint(0, 0), QPoint(0, 120),
                            Qt.MouseButton.NoButton, Qt.KeyboardModifier.NoModifier, Qt.ScrollPhase.NoScrollPhase,
                            False)
        QApplication.sendEvent(viewport, event)


def test_zoomed_in_on_a_turning_robot_the_sprites_stay_within_the_byte_budget(window, ui):
    window.document.reset(Scenario(world=World(10.0, 10.0), robots=(RobotSpec(id="r1", position=(5.0, 5.0)),)))
    window.view.fit_world()
    wheel_in(window.view, QPointF(window.view.mapFromScene(QPointF(5.0, 5.0))), 40)
    assert window.view.pixels_per_metre == window.view.MAX_SCALE
    item = window.scene.robots_item
    pos, radius, colours = item.pos_xy.copy(), item.radius.copy(), item.colour_index.copy()
    for k in range(12):              # the robot turns, as the engine feeds it: a new heading bin every frame
        item.set_state(pos, [k * 0.5236], radius, colours)
        window.view.viewport().repaint()
    assert len(item._pixmaps) >= 1
    assert cached_bytes(item._pixmaps) <= robots_item.PIXMAP_CACHE_BYTES


def test_the_trails_of_a_huge_world_stay_within_their_pixel_budget(qapp):
    """Found by the GUI fuzz test: a world typed 1,000,000 m wide took 480 MB of trail pixels at the minimum
    density; the pixel budget wins over the minimum density."""
    from robpath.gui.live.live_layers import TRAIL_MAX_PIXELS, TrailsItem

    trails = TrailsItem()
    trails.set_density(20.0)
    trails.set_world(1e6, 30.0)
    assert trails._pixels.size <= TRAIL_MAX_PIXELS * 1.01
    trails.set_world(60.0, 40.0)                       # an ordinary world keeps the view's density
    assert trails._pixels.shape == (800, 1200)
