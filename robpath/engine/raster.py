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
  the zero-collision guarantee hold against a map as against a shape. The same block gives the speed cap its
  contacts (every occupied cell within a step's reach), so a step searches it once.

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
BLOCK_MARGIN = 1e-9           # [m] the exact block's reach beyond ``exact``: the speed cap's reach may exceed
                              # ``exact`` by a rounding error


class RasterObstacle:
    """One map obstacle at ``origin`` [m] (its bottom-left corner), cells of ``cell`` [m], row 0 at the bottom."""

    def __init__(self, occupied: np.ndarray, cell: float, origin=(0.0, 0.0), cache: dict | None = None):
        self.occupied = np.ascontiguousarray(occupied, dtype=bool)
        self.cell = float(cell)
        self.origin = np.asarray(origin, DTYPE).reshape(2)
        self.rows, self.cols = self.occupied.shape
        self.any = bool(self.occupied.any())
        self.nearest = feature_transform(self.occupied, cache)      # (rows, cols): row << shift | col
        self._shift = NEAREST_SHIFT[self.nearest.dtype.type]
        self._mask = (1 << self._shift) - 1
        # flat views: one gather from a 1-D array costs a quarter of a (row, col) gather from the 2-D one
        self._nearest_flat = self.nearest.reshape(-1)
        self._occupied_flat = self.occupied.reshape(-1)
        self._nine_flat = _NINE_R * self.cols + _NINE_C
        self._offsets: dict = {}
        self._near_cells = None     # the last query's exact block, which the speed cap's contacts reuse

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
        self._near_cells = None
        if not self.any or len(pos) == 0:
            return empty
        c = self.cell
        pos = np.asarray(pos, DTYPE)
        reach = np.broadcast_to(np.asarray(reach, DTYPE), (len(pos),))
        local, row, col, flat = self._cells_of(pos)
        # a lower bound of the distance to every occupied square, from the point's own cell's nearest centre
        near_r, near_c = self._unpack(self._nearest_flat.take(flat))
        off = length(local[:, 0] - (col + 0.5), local[:, 1] - (row + 0.5))
        lower = (length(near_c - col, near_r - row) - off - SQRT_HALF) * c
        block_reach = exact + BLOCK_MARGIN
        keep = np.flatnonzero(lower <= np.maximum(reach, block_reach))
        if len(keep) == 0:
            self._near_cells = _NearCells.none(pos, block_reach)
            return empty
        if len(keep) < len(pos):
            local, row, col, flat = local.take(keep, axis=0), row.take(keep), col.take(keep), flat.take(keep)
            lower, off, near_r, near_c = lower.take(keep), off.take(keep), near_r.take(keep), near_c.take(keep)
            reach = reach.take(keep)
        dist, foot = self._candidates(local, row, col, flat, near_r, near_c, lower <= precise)
        # exact where it matters: every occupied cell of the block around the point that reaches as far as the
        # candidate found, for points that may lie within ``exact``. The candidate is at most 2·off + √½ cells
        # longer than the truth (off: the point's distance from its cell's centre), which bounds the truth from
        # below once more. One block as wide as ``exact`` needs for all of them: a square nearer than the
        # candidate lies in the smaller block too, so the nearest found is the same, and the speed cap's
        # contacts (every cell within a step's reach) come from the same rows
        lower = np.maximum(lower, (dist - 2 * off - SQRT_HALF) * c)
        # an occupied cell is its own nearest: no second look-up (in another large array) to find the cells inside
        inside = (near_r == row) & (near_c == col) & (local[:, 0] >= 0) & (local[:, 1] >= 0) \
            & (local[:, 0] < self.cols) & (local[:, 1] < self.rows)
        # the block also serves reaches a rounding error beyond ``exact`` (r + 2·v·Δt summed in another order)
        close = np.flatnonzero((lower <= block_reach) & ~inside)
        if len(close):
            half = min(int(math.ceil(block_reach / c)) + 1, MAX_EXACT_BLOCK // 2)
            at = local.take(close, axis=0)
            which, d_cells, f_cells = self._block_cells(at, row.take(close), col.take(close), half, True)
            d_block, f_block = _nearest_of_block(which, d_cells, f_cells, len(close))
            better = np.flatnonzero((d_block < dist.take(close)) & (lower.take(close) < exact))
            dist[close[better]] = d_block.take(better)
            foot[close[better]] = f_block.take(better, axis=0)
            positive = np.flatnonzero(d_cells > 0)
            which = which.take(positive)
            self._near_cells = _NearCells(pos.copy(), block_reach, keep.take(close).take(which), d_cells.take(positive),
                                          at.take(which, axis=0) - f_cells.take(positive, axis=0),
                                          keep.compress(inside))
        else:
            self._near_cells = _NearCells.none(pos, block_reach, keep.compress(inside))
        depth_rows = np.flatnonzero(inside)
        normal_from = local - foot                                          # from the occupied point to the point
        d = dist
        if len(depth_rows):
            half = min(int(math.ceil(max(exact, c) / c)) + 1, MAX_EXACT_BLOCK // 2)
            depth, exit_point = self._block(local.take(depth_rows, axis=0), row.take(depth_rows),
                                            col.take(depth_rows), half, False)
            d[depth_rows] = -np.where(np.isfinite(depth), depth, half)
            foot[depth_rows] = exit_point
            normal_from[depth_rows] = exit_point - local.take(depth_rows, axis=0)
        normal = unit_rows(normal_from, length(normal_from[:, 0], normal_from[:, 1]))
        d_m = d * c
        report = np.flatnonzero((d_m <= reach) | (d_m < 0))
        return (keep.take(report), d_m.take(report), (foot.take(report, axis=0) * c + self.origin),
                normal.take(report, axis=0))

    def _cells_of(self, pos: np.ndarray):
        """Points (N, 2) [m] in cell units (N, 2), their cells' rows and columns (N,) (clamped to the map) and the
        cells' flat indices (N,)."""
        local = (pos - self.origin) / self.cell
        col = np.floor(local[:, 0]).astype(np.intp)
        row = np.floor(local[:, 1]).astype(np.intp)
        np.clip(col, 0, self.cols - 1, out=col)
        np.clip(row, 0, self.rows - 1, out=row)
        return local, row, col, row * self.cols + col

    def _unpack(self, packed: np.ndarray):
        """(row, col) of packed feature-transform entries."""
        return packed >> self._shift, packed & self._mask

    def _candidates(self, local, row, col, flat, near_r, near_c, wide):
        """Exact distance [cells] to the best of the 3 × 3 cells' nearest occupied cells (the point's own cell's
        alone where ``wide`` is False), and its point; near_r, near_c: the own cell's nearest occupied cell."""
        rows = np.flatnonzero(wide)
        if len(rows) == len(wide):
            return self._best_of_nine(local, row, col, flat)
        d, f = _to_square(local, near_r, near_c)
        if len(rows):
            d_wide, f_wide = self._best_of_nine(local.take(rows, axis=0), row.take(rows), col.take(rows),
                                                flat.take(rows))
            d[rows] = d_wide
            f[rows] = f_wide
        return d, f

    def _best_of_nine(self, local, row, col, flat):
        """The nearest of the 3 × 3 cells' nearest occupied cells of each point: distance [cells] and point.

        (P, 9) cells at once, the point's own cell first (it wins a tie), one gather of the flat transform; a
        cell on the map's edge clamps its neighbours to the map."""
        nine = flat[:, None] + self._nine_flat
        edge = np.flatnonzero((row == 0) | (col == 0) | (row == self.rows - 1) | (col == self.cols - 1))
        if len(edge):
            er = np.clip(row.take(edge)[:, None] + _NINE_R, 0, self.rows - 1)
            ek = np.clip(col.take(edge)[:, None] + _NINE_C, 0, self.cols - 1)
            nine[edge] = er * self.cols + ek
        near_r, near_c = self._unpack(self._nearest_flat.take(nine))
        near_r, near_c = near_r.astype(DTYPE), near_c.astype(DTYPE)       # one cast, not one in every ufunc
        px, py = local[:, 0:1], local[:, 1:2]
        fx = np.maximum(px, near_c)
        np.minimum(fx, near_c + 1.0, out=fx)
        fy = np.maximum(py, near_r)
        np.minimum(fy, near_r + 1.0, out=fy)
        gx, gy = px - fx, py - fy
        d2 = gx * gx
        d2 += gy * gy
        slot = np.argmin(d2, axis=1)
        slot += np.arange(0, 9 * len(slot), 9)
        f = np.empty((len(slot), 2))
        f[:, 0] = fx.take(slot)
        f[:, 1] = fy.take(slot)
        return np.sqrt(d2.take(slot)), f

    def cells_within(self, pos: np.ndarray, reach: np.ndarray):
        """Every occupied cell within ``reach`` of each point, each as its own square: the contacts of the speed
        cap, which must see every part of the map a robot could reach in a step (the nearest cell alone misses
        the wall ahead of a robot sliding along another wall into a corner).

        pos : (N, 2) [m]; reach : (N,) [m]. Returns (index (P,), distance (P,), normal (P, 2)), as ``query``
        but one row per (point, cell); a point inside an occupied cell is left to ``query`` (its depth).

        After a ``query`` of the same points whose ``exact`` exceeds every reach, its exact block already holds
        every such cell (a cell within reach lies within ``exact``): those rows are filtered, not searched again.
        """
        empty = (np.empty(0, np.intp), np.empty(0), np.empty((0, 2)))
        if not self.any or len(pos) == 0:
            return empty
        reach = np.asarray(reach, float)
        cells = self._near_cells
        if cells is not None and cells.covers(pos, reach):
            return self._cells_within_block(pos, reach, cells)
        return self._cells_within_search(pos, reach, np.arange(len(pos)))

    def _cells_within_search(self, pos, reach, rows):
        """``cells_within`` for the points ``rows`` of ``pos``, from their own block search."""
        empty = (np.empty(0, np.intp), np.empty(0), np.empty((0, 2)))
        c = self.cell
        local, row, col, flat = self._cells_of(np.asarray(pos, DTYPE).take(rows, axis=0))
        near_r, near_c = self._unpack(self._nearest_flat.take(flat))
        off = length(local[:, 0] - (col + 0.5), local[:, 1] - (row + 0.5))
        lower = (length(near_c - col, near_r - row) - off - SQRT_HALF) * c
        reach = reach.take(rows)
        keep = np.flatnonzero(lower <= reach)
        if len(keep) == 0:
            return empty
        # the block around the point's cell that holds every square within reach (a cell's own half plus reach)
        half = min(int(math.ceil(float(np.max(reach.take(keep))) / c)) + 1, MAX_EXACT_BLOCK // 2)
        at = local.take(keep, axis=0)
        which, d, foot = self._block_cells(at, row.take(keep), col.take(keep), half, True)
        d_m = d * c
        near = np.flatnonzero((d_m <= reach.take(keep).take(which)) & (d > 0))
        which, d_m, foot = which.take(near), d_m.take(near), foot.take(near, axis=0)
        away = at.take(which, axis=0) - foot
        return rows.take(keep.take(which)), d_m, unit_rows(away, length(away[:, 0], away[:, 1]))

    def _cells_within_block(self, pos, reach, cells: "_NearCells"):
        """``cells_within`` from the last query's exact block; points inside a cell (not in it) searched anew."""
        d_m = cells.distance * self.cell
        near = np.flatnonzero(d_m <= reach.take(cells.robot))          # the block holds only positive distances
        robot, d_m, away = cells.robot.take(near), d_m.take(near), cells.away.take(near, axis=0)
        normal = unit_rows(away, length(away[:, 0], away[:, 1]))
        if len(cells.inside):
            # a centre inside an occupied cell is not in the block (query measures its depth instead); its other
            # cells within reach are still contacts, in the order a search gives them: by point, then cell
            i_robot, i_dist, i_normal = self._cells_within_search(pos, reach, cells.inside)
            order = np.argsort(np.concatenate([robot, i_robot]), kind="stable")
            robot = np.concatenate([robot, i_robot]).take(order)
            d_m = np.concatenate([d_m, i_dist]).take(order)
            normal = np.concatenate([normal, i_normal]).take(order, axis=0)
        return robot, d_m, normal

    def _block_offsets(self, half: int):
        """Row and column offsets (B,) of the (2·half + 1)² block's cells, row by row, and their flat offsets."""
        got = self._offsets.get(half)
        if got is None:
            span = np.arange(-half, half + 1)
            dr, dc = np.repeat(span, len(span)), np.tile(span, len(span))
            got = self._offsets[half] = (dr, dc, dr * self.cols + dc)
        return got

    def _block_cells(self, local, row, col, half: int, occupied: bool):
        """Every occupied (or free) cell of the (2·half + 1)² block around each point's cell: (which point (Q,),
        exact distance [cells] from it to the cell's square (Q,), the nearest point of the square (Q, 2)); by
        point, then by cell row by row."""
        dr, dc, flat_offset = self._block_offsets(half)
        cells = (row * self.cols + col)[:, None] + flat_offset                # (P, B)
        edge = np.flatnonzero((row < half) | (col < half) | (row >= self.rows - half) | (col >= self.cols - half))
        if len(edge):
            # near the map's edge part of the block lies off the map, which holds no cell (occupied or free)
            r = row.take(edge)[:, None] + dr
            k = col.take(edge)[:, None] + dc
            off_map = (r < 0) | (r >= self.rows) | (k < 0) | (k >= self.cols)
            cells[edge] = np.clip(r, 0, self.rows - 1) * self.cols + np.clip(k, 0, self.cols - 1)
        want = self._occupied_flat.take(cells)
        if not occupied:
            np.logical_not(want, out=want)
        if len(edge):
            want[edge] &= ~off_map
        which, slot = np.divmod(np.flatnonzero(want), len(dr))              # one pass, then the few found
        cell_r, cell_k = row.take(which) + dr.take(slot), col.take(which) + dc.take(slot)
        d, f = _to_square(local.take(which, axis=0), cell_r, cell_k)
        return which, d, f

    def _block(self, local, row, col, half: int, occupied: bool):
        """Exact distance [cells] to the nearest occupied (or, for a point inside, free) cell of the
        (2·half + 1)² block around each point's cell, and its point; inf where the block has none."""
        return _nearest_of_block(*self._block_cells(local, row, col, half, occupied), len(row))


class _NearCells:
    """The occupied cells of a query's exact block: for the points ``pos`` it was asked about, one row per
    (point, cell) at a positive distance, with the point's index ``robot``, the distance [cells] to the cell's
    square and ``away`` (the vector from the square's nearest point to the point [cells]); ``inside``: the points
    inside an occupied cell, which the block leaves out. It lists every occupied cell within ``exact`` [m] of every
    other point (the block is as wide as that needs, below its cap)."""

    def __init__(self, pos, exact, robot, distance, away, inside):
        self.pos, self.exact = pos, exact
        self.robot, self.distance, self.away, self.inside = robot, distance, away, inside

    @classmethod
    def none(cls, pos, exact, inside=None) -> "_NearCells":
        """No point within ``exact`` of an occupied cell (but those of ``inside``)."""
        inside = np.empty(0, np.intp) if inside is None else inside
        return cls(pos.copy(), exact, np.empty(0, np.intp), np.empty(0), np.empty((0, 2)), inside)

    def covers(self, pos: np.ndarray, reach: np.ndarray) -> bool:
        """Whether these rows hold every occupied cell within ``reach`` of the points ``pos``: the same points,
        and no reach beyond ``exact`` (a point with a cell within its reach has a lower bound within ``exact``,
        so it is in the block)."""
        return (len(pos) == len(self.pos) and float(np.max(reach, initial=0.0)) <= self.exact
                and np.array_equal(pos, self.pos))


def _nearest_of_block(which, d, f, n: int):
    """The nearest of each point's block cells: (n,) distances (inf where a point has none) and (n, 2) points."""
    best = np.full(n, np.inf)
    foot = np.zeros((n, 2))
    if len(which) == 0:
        return best, foot
    np.minimum.at(best, which, d)
    hit = np.flatnonzero(d == best.take(which))
    foot[which.take(hit)] = f.take(hit, axis=0)
    return best, foot


_NINE_R = np.array([0, -1, -1, -1, 0, 0, 1, 1, 1])     # the own cell, then its eight neighbours
_NINE_C = np.array([0, -1, 0, 1, -1, 1, -1, 0, 1])
NEAREST_SHIFT = {np.int32: 16, np.int64: 32}        # bits of the column in a packed feature-transform entry


def _to_square(local: np.ndarray, r: np.ndarray, k: np.ndarray):
    """Distance [cells] from points (P, 2) in cell units to the squares of cells (r, k), and the nearest points."""
    fx = np.minimum(np.maximum(local[:, 0], k), k + 1)
    fy = np.minimum(np.maximum(local[:, 1], r), r + 1)
    f = np.empty((len(fx), 2))
    f[:, 0] = fx
    f[:, 1] = fy
    return length(local[:, 0] - fx, local[:, 1] - fy), f


def feature_transform(occupied: np.ndarray, cache: dict | None = None) -> np.ndarray:
    """(rows, cols) int32: row << 16 | col of the occupied cell nearest to each cell (by centres), one number
    per cell so that a look-up touches one place in memory, unpacked with a shift and a mask (a division is
    slower); int64 with a 32-bit column for a map of 32,768 rows or 65,536 columns or more.

    Computed once per grid: ``cache`` (the grid's own) keeps it. Without any occupied cell, every entry is 0.
    """
    if cache is not None and "nearest" in cache:
        return cache["nearest"]
    from scipy.ndimage import distance_transform_edt

    rows, cols = occupied.shape
    wide = rows >= 1 << 15 or cols >= 1 << 16
    if occupied.any():
        both = np.empty((2, rows, cols), np.int32)
        distance_transform_edt(~occupied, return_distances=False, return_indices=True, indices=both)
        if wide:
            nearest = both[0].astype(np.int64)
            nearest <<= NEAREST_SHIFT[np.int64]
        else:
            nearest = both[0]
            nearest <<= NEAREST_SHIFT[np.int32]
        nearest |= both[1]
        del both
        nearest = nearest.copy()         # the row plane alone, not a view keeping both planes alive
    else:
        nearest = np.zeros((rows, cols), np.int64 if wide else np.int32)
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
        filled = [k for k, part in enumerate(parts) if len(part[0])]
        if len(filled) == 1 and filled[0] > 0:
            # a map's pairs alone are sorted already: by robot, one pair each
            robot, obstacle, dist, nearest, normal = parts[filled[0]]
            return ObstaclePairs(robot, obstacle, dist, nearest, normal, inside)
        robot, obstacle, dist, nearest, normal = (np.concatenate(column) for column in zip(*parts))
        # (robot, obstacle) keys are unique: one stable sort of the key orders them as a sort by robot, obstacle
        order = np.argsort(robot * self.geometry.n_obstacles + obstacle, kind="stable")
        return ObstaclePairs(robot.take(order), obstacle.take(order), dist.take(order), nearest.take(order, axis=0),
                             normal.take(order, axis=0), inside)

    def cap_contacts(self, pos: np.ndarray, reach: np.ndarray):
        """The extra contacts for the speed cap: the shapes' (``ObstacleIndex.cap_contacts``) and every occupied
        cell of a map within ``reach`` (N,) [m] of each robot, as (robot (P,), obstacle (P,), distance (P,),
        normal (P, 2)). The repulsion keeps one term per map."""
        parts = [self.shapes.cap_contacts(pos, reach)]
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
