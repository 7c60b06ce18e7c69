"""The potential overlay's image: U on a grid from the engine's fieldmap, through a colour table, cached.

The grid is recomputed only when something it depends on changes (obstacles, targets, field, technique, world,
robot radius); moving obstacles are not part of it. With several targets each robot descends toward its own, so
the image shows, at every point, the lowest of the targets' landscapes. For the wavefront technique the landscape
is its own attraction: the distance to the target through free space.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QRectF
from PySide6.QtGui import QImage

OVERLAY_CELL = 0.1          # [m] wanted grid spacing
OVERLAY_MAX_SIDE = 320      # samples along the longer side at most (320 × 240 ≈ 80k points, ~0.1–0.3 s)
OVERLAY_MIN_SIDE = 32
MAX_OVERLAY_TARGETS = 8     # beyond this many targets the first ones are shown (each costs one grid)
LOW_PERCENTILE, HIGH_PERCENTILE = 1.0, 97.0
OVERLAY_ALPHA = 165


def _colour_table(alpha: int) -> np.ndarray:
    """(256,) premultiplied ARGB32 of viridis; matplotlib is a dependency of the plots anyway."""
    from matplotlib import colormaps

    rgba = colormaps["viridis"](np.linspace(0.0, 1.0, 256))
    a = alpha / 255.0
    r, g, b = (np.round(rgba[:, k] * 255 * a).astype(np.uint32) for k in range(3))
    return (np.uint32(alpha) << 24) | (r << 16) | (g << 8) | b


def overlay_key(scenario, robot_radius: float):
    return (scenario.obstacles, scenario.targets, scenario.field, scenario.technique, scenario.world,
            round(float(robot_radius), 9))


def grid_shape(width: float, height: float) -> tuple[int, int]:
    longest = max(width, height)
    cell = max(OVERLAY_CELL, longest / OVERLAY_MAX_SIDE)
    nx = int(np.clip(round(width / cell) + 1, OVERLAY_MIN_SIDE, OVERLAY_MAX_SIDE))
    ny = int(np.clip(round(height / cell) + 1, OVERLAY_MIN_SIDE, OVERLAY_MAX_SIDE))
    return nx, ny


def potential_image(scenario, robot_radius: float = 0.0) -> tuple[QImage, QRectF, np.ndarray]:
    """(image, rect [m] to draw it in, U (ny, nx)) of the scenario's potential; an empty image without targets.

    Row 0 of the image is y = 0 (the view flips y). Blocked points (inside obstacles) are transparent; the colour
    scale is logarithmic between two percentiles, so the valleys toward the targets stay visible next to the
    steep walls around obstacles.
    """
    from robpath.engine.fieldmap import potential_grid

    if not scenario.targets:
        return QImage(), QRectF(), np.empty((0, 0))
    # Moving obstacles are left out: the image is not redrawn as they move, and a stale one would mislead.
    scenario = scenario.with_(obstacles=tuple(o for o in scenario.obstacles if o.motion is None))
    w, h = scenario.world.width, scenario.world.height
    nx, ny = grid_shape(w, h)
    u = None
    if scenario.technique == "wavefront":
        u, (nx, ny) = _wavefront_grid(scenario, robot_radius)
    for target in () if u is not None else scenario.targets[:MAX_OVERLAY_TARGETS]:
        _, _, grid = potential_grid(scenario, scenario.technique, (nx, ny), robot_radius=robot_radius,
                                    target_xy=target.position)
        u = grid if u is None else np.fmin(u, grid)
    free = np.isfinite(u)
    image = QImage(nx, ny, QImage.Format.Format_ARGB32_Premultiplied)
    pixels = np.zeros((ny, nx), np.uint32)
    if free.any():
        level = np.log1p(np.maximum(u[free] - u[free].min(), 0.0))
        lo, hi = np.percentile(level, [LOW_PERCENTILE, HIGH_PERCENTILE])
        scaled = np.clip((level - lo) / max(hi - lo, 1e-12), 0.0, 1.0)
        pixels[free] = _colour_table(OVERLAY_ALPHA)[np.round(scaled * 255).astype(np.intp)]
    view = np.frombuffer(image.bits(), np.uint32, count=image.bytesPerLine() // 4 * ny).reshape(ny, -1)
    view[:, :nx] = pixels
    if scenario.technique == "wavefront":
        return image, QRectF(0.0, 0.0, w, h), u          # the field's nodes are cell centres
    # Samples sit on the grid's corners; each pixel covers the cell around its sample.
    cx, cy = w / (nx - 1), h / (ny - 1)
    return image, QRectF(-cx / 2, -cy / 2, w + cx, h + cy), u


def _wavefront_grid(scenario, robot_radius: float):
    """The wavefront technique's attraction: the lowest distance through free space to any of the first targets,
    on the technique's own grid (ny, nx), NaN where a robot cannot stand; and (nx, ny)."""
    from robpath.engine.wavefront_field import NavigationFields

    targets = np.array([t.position for t in scenario.targets[:MAX_OVERLAY_TARGETS]], float)
    f = scenario.field
    fields = NavigationFields(scenario.world, scenario.obstacles, targets, robot_radius, f.rho0, f.alpha)
    u = np.min(fields.fields, axis=0).astype(float)
    u[~(fields.clearance > 0) | ~np.isfinite(u)] = np.nan
    return u, (fields.nx, fields.ny)
