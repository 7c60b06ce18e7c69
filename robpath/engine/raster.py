"""Map obstacles as rasters: the distance from robots to the occupied cells, and the hooks that mix them with shapes.

A map is one obstacle (one repulsive term) made of square cells. Its precomputed feature transform (SciPy's
Euclidean distance transform with indices: for every cell, the occupied cell whose centre is nearest) answers
"which occupied cells are near here" at any map size, and the exact distance from a point to a cell's square
finishes the job:

* candidates of a point are the nearest occupied cells of the 3 × 3 cells around it (an occupied cell is its own
  nearest), and the distance is the exact point-to-square distance to the best of them: never less than the true
  distance to the occupied set, and at most 2.2 cells more for a point on the map;
* within ``exact`` metres of the occupied set (the robot's radius plus what a step may cover), every occupied cell
  of the square block that reaches that far is measured too, so there the distance is exact: the speed cap and
  the zero-collision guarantee hold against a map as against a shape.

A centre inside an occupied cell gets a negative distance (the depth to the nearest free cell of the block).
``obstacle_index`` replaces ``ObstacleIndex`` for a geometry with maps: its ``pairs`` gives the shapes' pairs and
the maps' pairs in one ``ObstaclePairs``, sorted by robot and then obstacle.
"""

from __future__ import annotations

import math

import numpy as np

from robpath.engine.geometry import DTYPE, ObstacleIndex, ObstaclePairs, length, unit_rows

SQRT_HALF = math.sqrt(0.5)
MAX_EXACT_BLOCK = 41          # cells across the exact block at most (41² = 1,681 cells a robot near a wall)


class RasterObstacle:
    """One map obstacle at ``origin`` [m] (its bottom-left corner), cells of ``cell`` [m], row 0 at the bottom."""

    def __init__(self, occupied: np.ndarray, cell: float, origin=(0.0, 0.0), cache: dict | None = None):
        self.occupied = np.ascontiguousarray(occupied, dtype=bool)
        self.cell = float(cell)
        self.origin = np.asarray(origin, DTYPE).reshape(2)
        self.rows, self.cols = self.occupied.shape
        self.any = bool(self.occupied.any())
        self.nearest = feature_transform(self.occupied, cache)      # (rows, cols) int32: row · cols + col

    @classmethod
    def of(cls, obstacle) -> "RasterObstacle":
        """The raster of a scenario's map obstacle (its grid, loaded with the scenario or loaded now)."""
        from robpath.io.maps import map_grid

        grid = map_grid(obstacle)
        return cls(grid.occupied, grid.cell_size, obstacle.origin, grid.cache)

    @property
    def bounds(self) -> np.ndarray:
        """(4,) xmin, ymin, xmax, ymax [m] of the map."""
        x0, y0 = self.origin
        return np.array([x0, y0, x0 + self.cols * self.cell, y0 + self.rows * self.cell], DTYPE)

    def query(self, pos: np.ndarray, reach: np.ndarray, exact: float, precise: float = np.inf):
        """Distances from points to the occupied cells, for the points within ``reach`` of them.

        pos : (N, 2) [m]; reach : (N,) [m]; exact : [m] below this distance the answer is exact; precise : [m]
        below this the 3 × 3 cells' candidates are measured, beyond it only the point's own cell's (still never
        short, at most 2.2 cells long on the map: enough where no force acts).
        Returns (index (P,), distance (P,), nearest (P, 2), normal (P, 2)): distance is negative inside an occupied
        cell; normal is the unit vector from the nearest occupied point toward the point (out of the cell when
        inside).
        """
        empty = (np.empty(0, np.intp), np.empty(0), np.empty((0, 2)), np.empty((0, 2)))
        if not self.any or len(pos) == 0:
            return empty
        c = self.cell
        local = (np.asarray(pos, DTYPE) - self.origin) / c                  # in cells
        col = np.clip(np.floor(local[:, 0]).astype(np.intp), 0, self.cols - 1)
        row = np.clip(np.floor(local[:, 1]).astype(np.intp), 0, self.rows - 1)
        # a lower bound of the distance to every occupied square, from the point's own cell's nearest centre
        near_r, near_c = np.divmod(self.nearest[row, col], self.cols)
        centre_gap = length(near_c - col, near_r - row)
        off = length(local[:, 0] - (col + 0.5), local[:, 1] - (row + 0.5))
        lower = (centre_gap - off - SQRT_HALF) * c
        keep = np.flatnonzero(lower <= np.maximum(reach, exact))
        if len(keep) == 0:
            return empty
        local, row, col = local.take(keep, axis=0), row.take(keep), col.take(keep)
        dist, foot = self._candidates(local, row, col, lower.take(keep) <= precise)
        # exact where it matters: every occupied cell of the block around the point that reaches as far as the
        # candidate found, for points that may lie within ``exact``. The candidate is at most 2·off + √½ cells
        # longer than the truth (off: the point's distance from its cell's centre), which bounds the truth from
        # below once more; the block grows with the candidate's distance, so points near a wall measure few cells
        lower = np.maximum(lower.take(keep), (dist - 2 * off.take(keep) - SQRT_HALF) * c)
        inside = self.occupied[row, col] & (local[:, 0] >= 0) & (local[:, 1] >= 0) \
            & (local[:, 0] < self.cols) & (local[:, 1] < self.rows)
        close = np.flatnonzero((lower < exact) & ~inside)
        if len(close):
            widest = min(int(math.ceil(exact / c)) + 1, MAX_EXACT_BLOCK // 2)
            halves = np.minimum(np.ceil(dist.take(close)).astype(np.intp) + 1, widest)
            for half in np.unique(halves):
                group = close[halves == half]
                d_block, f_block = self._block(local.take(group, axis=0), row.take(group), col.take(group),
                                               int(half), True)
                better = d_block < dist.take(group)
                dist[group[better]] = d_block[better]
                foot[group[better]] = f_block[better]
        depth_rows = np.flatnonzero(inside)
        normal_from = local - foot                                          # from the occupied point to the point
        d = dist.copy()
        if len(depth_rows):
            half = min(int(math.ceil(max(exact, c) / c)) + 1, MAX_EXACT_BLOCK // 2)
            depth, exit_point = self._block(local.take(depth_rows, axis=0), row.take(depth_rows),
                                            col.take(depth_rows), half, False)
            d[depth_rows] = -np.where(np.isfinite(depth), depth, half)
            foot[depth_rows] = exit_point
            normal_from[depth_rows] = exit_point - local.take(depth_rows, axis=0)
        normal = unit_rows(normal_from, length(normal_from[:, 0], normal_from[:, 1]))
        d_m = d * c
        report = (d_m <= reach.take(keep)) | (d_m < 0)
        return (keep.compress(report), d_m.compress(report), (foot * c + self.origin).compress(report, axis=0),
                normal.compress(report, axis=0))

    def _candidates(self, local, row, col, wide):
        """Exact distance [cells] to the best of the 3 × 3 cells' nearest occupied cells (the point's own cell's
        alone where ``wide`` is False), and its point."""
        d, f = _to_square(local, *np.divmod(self.nearest[row, col], self.cols))
        rows = np.flatnonzero(wide)
        if len(rows) == 0:
            return d, f
        # the eight neighbours of every wide point at once: (P, 8) cells, one gather each of rows and columns
        r = np.clip(row.take(rows)[:, None] + _RING_R[None, :], 0, self.rows - 1)
        k = np.clip(col.take(rows)[:, None] + _RING_C[None, :], 0, self.cols - 1)
        near_r, near_c = np.divmod(self.nearest[r, k], self.cols)
        px, py = local[rows, 0:1], local[rows, 1:2]
        fx = np.clip(px, near_c, near_c + 1)
        fy = np.clip(py, near_r, near_r + 1)
        ring = (px - fx) ** 2 + (py - fy) ** 2
        pick = np.argmin(ring, axis=1)
        best = np.sqrt(ring[np.arange(len(rows)), pick])
        better = np.flatnonzero(best < d.take(rows))
        at, chosen = rows[better], pick[better]
        d[at] = best[better]
        f[at, 0] = fx[better, chosen]
        f[at, 1] = fy[better, chosen]
        return d, f

    def cells_within(self, pos: np.ndarray, reach: np.ndarray):
        """Every occupied cell within ``reach`` of each point, each as its own square: the contacts of the speed
        cap, which must see every part of the map a robot could reach in a step (the nearest cell alone misses
        the wall ahead of a robot sliding along another wall into a corner).

        pos : (N, 2) [m]; reach : (N,) [m]. Returns (index (P,), distance (P,), normal (P, 2)), as ``query``
        but one row per (point, cell); a point inside an occupied cell is left to ``query`` (its depth).
        """
        empty = (np.empty(0, np.intp), np.empty(0), np.empty((0, 2)))
        if not self.any or len(pos) == 0:
            return empty
        c = self.cell
        local = (np.asarray(pos, DTYPE) - self.origin) / c
        col = np.clip(np.floor(local[:, 0]).astype(np.intp), 0, self.cols - 1)
        row = np.clip(np.floor(local[:, 1]).astype(np.intp), 0, self.rows - 1)
        near_r, near_c = np.divmod(self.nearest[row, col], self.cols)
        off = length(local[:, 0] - (col + 0.5), local[:, 1] - (row + 0.5))
        lower = (length(near_c - col, near_r - row) - off - SQRT_HALF) * c
        reach = np.asarray(reach, float)
        keep = np.flatnonzero(lower <= reach)
        if len(keep) == 0:
            return empty
        # the block around the point's cell that holds every square within reach (a cell's own half plus reach)
        half = min(int(math.ceil(float(np.max(reach.take(keep))) / c)) + 1, MAX_EXACT_BLOCK // 2)
        which, d, foot = self._block_cells(local.take(keep, axis=0), row.take(keep), col.take(keep), half, True)
        d_m = d * c
        near = np.flatnonzero((d_m <= reach.take(keep).take(which)) & (d > 0))
        which, d_m, foot = which.take(near), d_m.take(near), foot.take(near, axis=0)
        away = local.take(keep, axis=0).take(which, axis=0) - foot
        return keep.take(which), d_m, unit_rows(away, length(away[:, 0], away[:, 1]))

    def _block_cells(self, local, row, col, half: int, occupied: bool):
        """Every occupied (or free) cell of the (2·half + 1)² block around each point's cell: (which point (Q,),
        exact distance [cells] from it to the cell's square (Q,), the nearest point of the square (Q, 2))."""
        offsets = np.arange(-half, half + 1)
        r = row[:, None, None] + offsets[None, :, None]
        k = col[:, None, None] + offsets[None, None, :]
        valid = (r >= 0) & (r < self.rows) & (k >= 0) & (k < self.cols)
        state = self.occupied[np.clip(r, 0, self.rows - 1), np.clip(k, 0, self.cols - 1)]
        want = valid & (state if occupied else ~state)
        which, rr, kk = np.nonzero(want)
        cell_r, cell_k = r[which, rr, 0], k[which, 0, kk]
        d, f = _to_square(local.take(which, axis=0), cell_r, cell_k)
        return which, d, f

    def _block(self, local, row, col, half: int, occupied: bool):
        """Exact distance [cells] to the nearest occupied (or, for a point inside, free) cell of the
        (2·half + 1)² block around each point's cell, and its point; inf where the block has none."""
        which, d, f = self._block_cells(local, row, col, half, occupied)
        best = np.full(len(row), np.inf)
        foot = np.zeros((len(row), 2))
        if len(which) == 0:
            return best, foot
        np.minimum.at(best, which, d)
        hit = np.flatnonzero(d == best.take(which))
        foot[which[hit]] = f[hit]
        return best, foot


_RING_R = np.array([-1, -1, -1, 0, 0, 1, 1, 1])
_RING_C = np.array([-1, 0, 1, -1, 1, -1, 0, 1])


def _to_square(local: np.ndarray, r: np.ndarray, k: np.ndarray):
    """Distance [cells] from points (P, 2) in cell units to the squares of cells (r, k), and the nearest points."""
    fx = np.clip(local[:, 0], k, k + 1)
    fy = np.clip(local[:, 1], r, r + 1)
    return length(local[:, 0] - fx, local[:, 1] - fy), np.column_stack([fx, fy])


def feature_transform(occupied: np.ndarray, cache: dict | None = None) -> np.ndarray:
    """(rows, cols) int32: row · cols + col of the occupied cell nearest to each cell (by centres), one number
    per cell so that a look-up touches one place in memory.

    Computed once per grid: ``cache`` (the grid's own) keeps it. Without any occupied cell, every entry is 0.
    """
    if cache is not None and "nearest" in cache:
        return cache["nearest"]
    from scipy.ndimage import distance_transform_edt

    rows, cols = occupied.shape
    if occupied.any():
        both = np.empty((2, rows, cols), np.int32)
        distance_transform_edt(~occupied, return_distances=False, return_indices=True, indices=both)
        nearest = both[0]
        nearest *= cols
        nearest += both[1]
        del both
        nearest = nearest.copy()         # the row plane alone, not a view keeping both planes alive
    else:
        nearest = np.zeros((rows, cols), np.int32)
    if cache is not None:
        cache["nearest"] = nearest
    return nearest


# ------------------------------------------------------------------------------------------------ the hooks
class MapAwareIndex:
    """``ObstacleIndex``'s ``pairs`` over a geometry's shapes and its map obstacles together."""

    def __init__(self, geometry, reach: float, exact: float, precise: float = np.inf):
        self.geometry = geometry
        self.reach = float(reach)
        self.exact = float(exact)
        self.precise = float(precise)
        self.shapes = ObstacleIndex(geometry, reach)

    def pairs(self, pos: np.ndarray, reach: np.ndarray | float | None = None) -> ObstaclePairs:
        n = len(pos)
        reach = self.reach if reach is None else reach
        reach = np.full(n, float(reach)) if np.ndim(reach) == 0 else np.asarray(reach, float)
        base = self.shapes.pairs(pos, reach)
        parts = [(base.robot, base.obstacle, base.distance, base.nearest, base.normal)]
        inside = base.inside.copy()
        for k, raster in self.geometry.rasters:
            robot, dist, nearest, normal = raster.query(pos, reach, self.exact, self.precise)
            parts.append((robot, np.full(len(robot), k, np.intp), dist, nearest, normal))
            inside[robot.compress(dist < 0)] = True
        robot, obstacle, dist, nearest, normal = (np.concatenate(column) for column in zip(*parts))
        order = np.lexsort((obstacle, robot))
        return ObstaclePairs(robot.take(order), obstacle.take(order), dist.take(order), nearest.take(order, axis=0),
                             normal.take(order, axis=0), inside)

    def cap_contacts(self, pos: np.ndarray, reach: np.ndarray):
        """The maps' extra contacts for the speed cap: every occupied cell within ``reach`` (N,) [m] of each robot
        as (robot (P,), obstacle (P,), distance (P,), normal (P, 2)). The repulsion keeps one term per map."""
        parts = [(np.empty(0, np.intp), np.empty(0, np.intp), np.empty(0), np.empty((0, 2)))]
        for k, raster in self.geometry.rasters:
            robot, dist, normal = raster.cells_within(pos, reach)
            parts.append((robot, np.full(len(robot), k, np.intp), dist, normal))
        return tuple(np.concatenate(column) for column in zip(*parts))


def obstacle_index(geometry, reach: float, exact: float = 0.0, precise: float = np.inf):
    """The obstacle index of a geometry: ``ObstacleIndex``, or a ``MapAwareIndex`` when it holds maps.

    exact : [m] below this distance from a map its distances are exact (at least the robots' radius plus what a
    step covers, so the clearance the speed cap sees is the true one); precise : [m] below this they are within
    a small part of a cell (the repulsion's reach: ρ0 plus the radius)
    """
    if not getattr(geometry, "rasters", None):
        return ObstacleIndex(geometry, reach)
    return MapAwareIndex(geometry, reach, exact, precise)
