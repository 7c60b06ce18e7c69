"""All targets drawn by one cached TargetsItem; the per-target items only pick, select and drag (and paint while
selected)."""

import numpy as np
import pytest
from PySide6.QtGui import QImage, QPainter
from PySide6.QtWidgets import QStyleOptionGraphicsItem
from scipy import ndimage

from robpath.gui.editor.canvas import TARGET_LABEL_LIMIT
from robpath.model.entities import Target
from robpath.model.scenario import Scenario

SPOTS = ((10.0, 10.0), (30.0, 20.0), (50.0, 40.0), (70.0, 15.0), (85.0, 50.0))


def with_targets(window, spots=SPOTS, radius=1.5):
    s = Scenario(name="targets", targets=tuple(Target(id=f"t{k + 1}", position=p, radius=radius)
                                               for k, p in enumerate(spots)))
    window.document.reset(s)
    return s


def render_targets_layer(window) -> np.ndarray:
    """The targets item alone, painted as the canvas shows it: (H, W) alpha of each pixel."""
    view, item = window.view, window.scene.targets_item
    image = QImage(view.viewport().size(), QImage.Format.Format_ARGB32_Premultiplied)
    image.fill(0)
    option = QStyleOptionGraphicsItem()
    option.exposedRect = item.boundingRect()
    painter = QPainter(image)
    painter.setRenderHints(view.renderHints())
    painter.setTransform(view.viewportTransform())
    item.paint(painter, option)
    painter.end()
    pixels = np.frombuffer(image.constBits(), np.uint32).reshape(image.height(), image.bytesPerLine() // 4)
    return (pixels[:, :image.width()] >> 24).astype(np.uint8)


def on_screen(window, xy):
    p = window.view.mapFromScene(*xy)
    return p.y(), p.x()


def test_one_item_paints_every_target_where_it_is(window):
    with_targets(window)
    window.scene.targets_item.labels = False           # discs only: one blob per target
    alpha = render_targets_layer(window)
    blobs, count = ndimage.label(alpha > 0)
    assert count == len(SPOTS)
    for xy in SPOTS:
        row, col = on_screen(window, xy)
        assert alpha[row - 1:row + 2, col - 1:col + 2].max() == 255       # the cross's centre, opaque
    assert window.scene.targets_item.count == len(SPOTS)


def test_target_items_paint_nothing_unless_selected(window, ui):
    with_targets(window)
    items = window.scene.target_items()
    assert len(items) == len(SPOTS) and not any(item.painted for item in items)
    ui.click(SPOTS[2])
    assert [item.painted for item in items] == [False, False, True, False, False]
    assert window.scene.targets_item.skipped.tolist() == [False, False, True, False, False]
    row, col = on_screen(window, SPOTS[2])
    assert render_targets_layer(window)[row, col] == 0           # the selected item draws it, highlighted
    ui.click((50.0, 5.0))                                      # empty ground: nothing selected
    assert not any(item.painted for item in items) and not window.scene.targets_item.skipped.any()
    assert render_targets_layer(window)[row, col] == 255


def test_dragging_a_target_moves_it(window, ui):
    with_targets(window)
    ui.click(SPOTS[1])
    ui.drag(SPOTS[1], (SPOTS[1][0] + 5.0, SPOTS[1][1] - 4.0))
    moved = window.document.scenario.targets[1].position
    assert moved == pytest.approx((SPOTS[1][0] + 5.0, SPOTS[1][1] - 4.0), abs=2 * ui.pixel)
    assert window.scene.targets_item.xy[1] == pytest.approx(moved)


def test_rubber_band_still_selects_targets(window, ui):
    with_targets(window)
    ui.drag((25.0, 45.0), (75.0, 10.0))                    # around t2, t3, t4
    assert sorted(key for key in window.scene.selected_keys()) == [("target", 1), ("target", 2), ("target", 3)]


def test_labels_only_for_a_few_targets(window):
    with_targets(window)
    assert window.scene.targets_item.labels
    alpha = render_targets_layer(window)
    row, col = on_screen(window, (SPOTS[0][0] + 2.5, SPOTS[0][1] - 0.5))     # right of t1: its id
    assert alpha[row - 6:row + 12, col - 2:col + 20].max() > 0
    spots = [(1.0 + (k % 50) * 1.9, 1.0 + (k // 50) * 1.9) for k in range(TARGET_LABEL_LIMIT + 1)]
    with_targets(window, spots, radius=0.5)
    assert not window.scene.targets_item.labels and window.scene.targets_item.count == len(spots)
