"""Obstacles as arrays of boundary primitives, and the per-robot, per-obstacle nearest boundary point.

Every obstacle is a set of *capsules*: a segment [a, b] grown by a radius R. A polygon (rect, U, L, wall,
polygon) is its boundary edges with R = 0, a circle is one zero-length segment with R = its radius, a point one
zero-length segment with R = 0. One kernel then gives the exact distance for every kind. The segments of one
obstacle are contiguous, so an obstacle is the slice ``starts[k]:starts[k+1]``.

All arrays are float64 [m]; N robots, S segments, M obstacles, P candidate (robot, obstacle) pairs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robpath.model.obstacles import Obstacle
from robpath.model.params import World

DTYPE = np.float64
TINY = 1e-12              # below this a length is zero: no direction, no interaction
MIN_CELL = 0.5            # [m] smallest grid cell; smaller cells only multiply the (cell, segment) lists
CANDIDATE_SKIN = 0.5      # [m] margin of the cached candidate lists, found again once a point moved half of it

# NumPy idioms of the hot paths, measured on the benchmark machine at 10,000 robots: rows are gathered with
# ``a.take(index, axis=0)`` and filtered with ``a.compress(mask, axis=0)`` (5-20 times faster than ``a[index]`` and
# ``a[mask]`` on (P, 2) arrays), lengths are ``length(x, y)`` rather than np.hypot, and (P,) values meet (P, 2)
# vectors a column at a time (``scale_rows``, ``unit_rows``: broadcasting ``s[:, None] * v`` is 3-4 times slower).


def length(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """√(x² + y²) elementwise. np.hypot also guards against overflow, which metre-scale values never reach, and
    is about ten times slower.

    Parameters
    ----------
    x, y : ndarray
        Components, of one shape.

    Returns
    -------
    ndarray
        The lengths, of the same shape.

    Examples
    --------
    >>> length(np.array([3.0]), np.array([4.0])).tolist()
    [5.0]
    """
    return np.sqrt(x * x + y * y)


def scale_rows(s: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``s[:, None] * v`` for s (P,) and v (P, 2), computed a column at a time.

    Parameters
    ----------
    s : ndarray, shape (P,)
        Scale of each row.
    v : ndarray, shape (P, 2)
        Vectors.

    Returns
    -------
    ndarray, shape (P, 2)

    Examples
    --------
    >>> scale_rows(np.array([2.0, 0.5]), np.array([[1.0, 1.0], [4.0, 2.0]])).tolist()
    [[2.0, 2.0], [2.0, 1.0]]
    """
    out = np.empty(v.shape, DTYPE)
    np.multiply(v[:, 0], s, out=out[:, 0])
    np.multiply(v[:, 1], s, out=out[:, 1])
    return out


def unit_rows(v: np.ndarray, size: np.ndarray) -> np.ndarray:
    """``v / size[:, None]`` for v (P, 2) and its lengths size (P,), with the rows whose size is not above TINY
    (no direction) set to zero, computed a column at a time.

    Parameters
    ----------
    v : ndarray, shape (P, 2)
        Vectors.
    size : ndarray, shape (P,)
        Their lengths.

    Returns
    -------
    ndarray, shape (P, 2)
        Unit vectors; zero rows for vectors without a direction.

    Examples
    --------
    >>> unit_rows(np.array([[3.0, 4.0], [0.0, 0.0]]), np.array([5.0, 0.0])).tolist()
    [[0.6, 0.8], [0.0, 0.0]]
    """
    safe = np.maximum(size, TINY)
    out = np.empty(v.shape, DTYPE)
    np.divide(v[:, 0], safe, out=out[:, 0])
    np.divide(v[:, 1], safe, out=out[:, 1])
    no_direction = np.flatnonzero(~(size > TINY))
    if len(no_direction):
        out[no_direction] = 0.0
    return out



def first_of_each(group: np.ndarray, *by: np.ndarray) -> np.ndarray:
    """The row that comes first in each group, ordered by the keys ``by`` (the first key decides, the next break
    its ties, then the row order): the nearest obstacle of each robot, say.

    Parameters
    ----------
    group : ndarray, shape (P,)
        The group of each row (a robot index).
    *by : ndarray, shape (P,)
        The keys, the first the most significant.

    Returns
    -------
    ndarray of intp
        One row index per distinct group, in increasing group order.

    Examples
    --------
    >>> first_of_each(np.array([2, 0, 2, 0]), np.array([0.5, 0.3, 0.1, 0.3])).tolist()
    [1, 2]
    """
    order = np.lexsort(tuple(reversed(by)) + (group,))
    first = np.ones(len(order), bool)
    first[1:] = group[order][1:] != group[order][:-1]
    return order[first]

def max_moved(pos: np.ndarray, since: np.ndarray) -> float:
    """The largest distance any point moved from ``since`` to ``pos``.

    Parameters
    ----------
    pos, since : ndarray, shape (N, 2)
        Positions now and before [m].

    Returns
    -------
    float
        [m]; 0 for no points.

    Examples
    --------
    >>> max_moved(np.array([[1.0, 1.0], [3.0, 4.0]]), np.zeros((2, 2)))
    5.0
    """
    if len(pos) == 0:
        return 0.0
    d = pos - since
    return float(np.sqrt((d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]).max()))


@dataclass
class ObstacleGeometry:
    """Obstacle boundaries as capsule arrays.

    a, b : (S, 2) segment end points [m]; cap : (S,) capsule radius [m]; owner : (S,) obstacle index
    starts : (M + 1,) first segment of each obstacle; alpha : (M,) repulsive gain of each obstacle
    solid : (M,) bool, True for polygons (inside is decided by an even-odd test on their edges; circles and
    points are inside when the signed distance is negative)
    ids : obstacle ids, the world's border walls last ("border-bottom", ...)
    n_user : the number of obstacles from the scenario (the border walls come after them)
    rasters : [(obstacle index, RasterObstacle)] of the map obstacles, which have no segments
    (``robpath.engine.raster`` measures them)
    """

    a: np.ndarray
    b: np.ndarray
    cap: np.ndarray
    owner: np.ndarray
    starts: np.ndarray
    alpha: np.ndarray
    solid: np.ndarray
    ids: list[str]
    n_user: int
    rasters: list = field(default_factory=list)

    @property
    def n_obstacles(self) -> int:
        return len(self.alpha)

    def translate(self, k: int, dx: float, dy: float) -> None:
        """Move obstacle k by (dx, dy) [m] in place."""
        s = slice(self.starts[k], self.starts[k + 1])
        self.a[s] += (dx, dy)
        self.b[s] += (dx, dy)

    def bounds(self) -> np.ndarray:
        """(M, 4) bounding boxes (xmin, ymin, xmax, ymax) [m], capsule radii included."""
        lo = np.minimum(self.a, self.b) - self.cap[:, None]
        hi = np.maximum(self.a, self.b) + self.cap[:, None]
        out = np.empty((self.n_obstacles, 4), dtype=DTYPE)
        has = np.flatnonzero(self.starts[1:] > self.starts[:-1])      # a map has no segments
        if len(has):
            out[has, :2] = np.minimum.reduceat(lo, self.starts[has], axis=0)
            out[has, 2:] = np.maximum.reduceat(hi, self.starts[has], axis=0)
        for k, raster in self.rasters:
            out[k] = raster.bounds
        return out


def build_geometry(obstacles: tuple[Obstacle, ...] | list[Obstacle], world: World, default_alpha: float
                   ) -> ObstacleGeometry:
    """Capsule arrays for the scenario's obstacles, followed by the four border walls when ``world.walls``.

    Parameters
    ----------
    obstacles : sequence of Obstacle
        The scenario's obstacles.
    world : World
        Its size and whether the border is a wall.
    default_alpha : float
        α of the obstacles that do not set their own.

    Returns
    -------
    ObstacleGeometry

    Examples
    --------
    A 2 m square is four edges, a circle one zero-length capsule of its radius:

    >>> from robpath.model.obstacles import CircleObstacle, RectObstacle
    >>> from robpath.model.params import World
    >>> g = build_geometry([RectObstacle(id="box", center=(5.0, 5.0), size=(2.0, 2.0)),
    ...                     CircleObstacle(id="c", center=(0.0, 0.0), radius=1.0)], World(10, 10, walls=False), 1.0)
    >>> g.ids, len(g.a), g.bounds().tolist()
    (['box', 'c'], 5, [[4.0, 4.0, 6.0, 6.0], [-1.0, -1.0, 1.0, 1.0]])
    """
    a, b, cap, owner, alpha, solid, ids = [], [], [], [], [], [], []
    rasters = []
    for k, obstacle in enumerate(obstacles):
        alpha.append(default_alpha if obstacle.alpha is None else obstacle.alpha)
        ids.append(obstacle.id)
        if obstacle.ENGINE == "raster":       # a map: measured by its cells (robpath.engine.raster), no edges
            from robpath.engine.raster import RasterObstacle
            rasters.append((k, RasterObstacle.of(obstacle)))
            solid.append(False)
            continue
        capsules = obstacle.capsules()        # each kind knows its boundary (a circle is one capsule)
        a.append(capsules.a), b.append(capsules.b), cap.append(capsules.radius)
        owner.append(np.full(len(capsules.a), k)), solid.append(capsules.solid)
    n_user = len(ids)
    if world.walls:
        w, h = world.width, world.height
        corners = [((0, 0), (w, 0), "border-bottom"), ((w, 0), (w, h), "border-right"),
                   ((w, h), (0, h), "border-top"), ((0, h), (0, 0), "border-left")]
        for p, q, name in corners:
            k = len(ids)
            a.append(np.array([p], DTYPE)), b.append(np.array([q], DTYPE))
            cap.append([0.0]), owner.append([k]), alpha.append(default_alpha), solid.append(False), ids.append(name)
    if not ids:
        empty2 = np.empty((0, 2), DTYPE)
        return ObstacleGeometry(empty2, empty2.copy(), np.empty(0, DTYPE), np.empty(0, np.intp),
                                np.zeros(1, np.intp), np.empty(0, DTYPE), np.empty(0, bool), [], 0)
    if not a:                   # maps alone: no segments at all
        a, b, cap, owner = [np.empty((0, 2))], [np.empty((0, 2))], [np.empty(0)], [np.empty(0, np.intp)]
    owner_arr = np.concatenate([np.asarray(o, np.intp) for o in owner])
    starts = np.searchsorted(owner_arr, np.arange(len(ids) + 1))
    return ObstacleGeometry(
        a=np.concatenate(a).astype(DTYPE), b=np.concatenate(b).astype(DTYPE),
        cap=np.concatenate([np.asarray(c, DTYPE) for c in cap]), owner=owner_arr, starts=starts.astype(np.intp),
        alpha=np.asarray(alpha, DTYPE), solid=np.asarray(solid, bool), ids=ids, n_user=n_user, rasters=rasters)


def segment_nearest(q: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Nearest points on segments [a, b] to points q, elementwise.

    Parameters
    ----------
    q, a, b : ndarray, shape (P, 2)
        Points and segment end points [m].

    Returns
    -------
    ndarray, shape (P, 2)
        [m]. A zero-length segment gives its point.

    Examples
    --------
    >>> segment_nearest(np.array([[1.0, 2.0]]), np.array([[0.0, 0.0]]), np.array([[4.0, 0.0]])).tolist()
    [[1.0, 0.0]]
    """
    t = segment_parameter(q, a, b)
    np.clip(t, 0.0, 1.0, out=t)
    return a + scale_rows(t, b - a)


def segment_parameter(q: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Where the points q project onto the lines through segments [a, b], elementwise.

    Parameters
    ----------
    q, a, b : ndarray, shape (P, 2)
        Points and segment end points [m].

    Returns
    -------
    ndarray, shape (P,)
        t with a + t·(b − a) the projection: 0 at a, 1 at b, unclipped; 0 for a zero-length segment.

    Examples
    --------
    >>> segment_parameter(np.array([[1.0, 2.0], [6.0, 0.0]]), np.zeros((2, 2)), np.array([[4.0, 0.0]] * 2)).tolist()
    [0.25, 1.5]
    """
    ab = b - a
    aq = q - a
    len2 = ab[:, 0] * ab[:, 0] + ab[:, 1] * ab[:, 1]
    return (aq[:, 0] * ab[:, 0] + aq[:, 1] * ab[:, 1]) / np.where(len2 > TINY, len2, 1.0)


DENSE_MAX_CELLS = 1 << 20     # a uniform grid of more cells than this is kept sparse instead ...
DENSE_PER_BOX = 64            # ... as is one listing more than this many (cell, box) entries per box ...
DENSE_MIN_ENTRIES = 4096      # ... beyond these (a wall kilometres long would fill a whole row of cells)


class BoxGrid:
    """A grid over boxes, answering "which boxes can a point be in" as index pairs (point-major, boxes in
    ascending order for each point).

    Each box is listed in every cell it overlaps; a point then takes the boxes of its own cell only. Cells
    outside the covered area clamp to its edge, so a far point still meets the boxes on that side and its cell.
    When a uniform grid over the boxes would be large (a world of many kilometres, a wall kilometres long), the
    grid is sparse and hierarchical instead: each box goes to the level whose cells are about its size, and only
    the cells boxes occupy are kept, as sorted keys found with ``np.searchsorted``; memory and time then follow
    the number of boxes and points, not the area they span. Both forms give the same pairs for the same boxes.
    """

    def __init__(self, boxes: np.ndarray, cell: float, sparse: bool | None = None):
        """boxes : (B, 4) (xmin, ymin, xmax, ymax) [m]; cell : cell size [m]; sparse : force a form (tests)."""
        self.cell = max(float(cell), MIN_CELL)
        self.n_boxes = len(boxes)
        self.levels: list[_SparseLevel] = []
        self.sparse = False
        if len(boxes) == 0:
            self.origin = np.zeros(2)
            self.shape = (1, 1)
            self.cell_start = np.zeros(2, np.intp)
            self.items = np.empty(0, np.intp)
            return
        self.origin = boxes[:, :2].min(axis=0)
        top = boxes[:, 2:].max(axis=0)
        extent = np.ceil((top - self.origin) / self.cell)
        self.sparse = bool(sparse) if sparse is not None else not self._dense_fits(boxes, extent)
        if self.sparse:
            self._build_levels(boxes)
            return
        nx, ny = np.maximum(extent.astype(np.intp), 1)
        self.shape = (int(nx), int(ny))
        lo = self._cell_xy(boxes[:, :2])
        hi = self._cell_xy(boxes[:, 2:])
        span_x = hi[:, 0] - lo[:, 0] + 1
        span_y = hi[:, 1] - lo[:, 1] + 1
        box_of, local = _expand(np.zeros(len(boxes), np.intp), span_x * span_y)
        cx = lo[box_of, 0] + local % span_x[box_of]
        cy = lo[box_of, 1] + local // span_x[box_of]
        cell_id = cx * self.shape[1] + cy
        order = np.argsort(cell_id, kind="stable")
        self.items = box_of[order]
        self.cell_start = np.searchsorted(cell_id[order], np.arange(self.shape[0] * self.shape[1] + 1))

    def _dense_fits(self, boxes: np.ndarray, extent: np.ndarray) -> bool:
        """Whether the uniform grid and its (cell, box) lists stay small, judged before allocating either."""
        if not np.all(np.isfinite(extent)) or float(extent[0]) * float(extent[1]) > DENSE_MAX_CELLS:
            return False
        spans = np.floor((boxes[:, 2:] - boxes[:, :2]) / self.cell) + 2     # cells per axis, at most
        return float((spans[:, 0] * spans[:, 1]).sum()) <= max(DENSE_MIN_ENTRIES, DENSE_PER_BOX * len(boxes))

    def _build_levels(self, boxes: np.ndarray) -> None:
        size = np.maximum(boxes[:, 2] - boxes[:, 0], boxes[:, 3] - boxes[:, 1])
        # level L has cells of cell * 2**L, at least the size of its boxes: each box covers at most 2 x 2 cells
        level = np.ceil(np.log2(np.maximum(size / self.cell, 1.0))).astype(np.intp)
        for value in np.unique(level):
            chosen = np.flatnonzero(level == value)
            self.levels.append(_SparseLevel(boxes.take(chosen, axis=0), chosen, self.cell * 2.0 ** int(value)))

    def _cell_xy(self, xy: np.ndarray) -> np.ndarray:
        ij = np.floor((xy - self.origin) / self.cell)
        return np.clip(ij, 0, np.array(self.shape) - 1).astype(np.intp)

    def query(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(point index (P,), box index (P,)) for every box listed in each point's cell."""
        if self.sparse:
            return self._query_levels(points)
        ij = self._cell_xy(points)
        cid = ij[:, 0] * self.shape[1] + ij[:, 1]
        point_of, slot = _expand(self.cell_start[cid], self.cell_start[cid + 1] - self.cell_start[cid])
        return point_of, self.items[slot]

    def _query_levels(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        found = [level.query(points) for level in self.levels]
        if len(found) == 1:
            return found[0]
        point_of = np.concatenate([f[0] for f in found])
        box = np.concatenate([f[1] for f in found])
        order = np.argsort(point_of.astype(np.int64) * self.n_boxes + box, kind="stable")
        return point_of.take(order), box.take(order)


class _SparseLevel:
    """One level of a sparse BoxGrid: boxes no larger than its cells, listed under the keys of the (at most
    four) cells each overlaps; only those keys are stored, sorted."""

    def __init__(self, boxes: np.ndarray, ids: np.ndarray, cell: float):
        self.cell = cell
        self.origin = boxes[:, :2].min(axis=0)
        lo = np.floor((boxes[:, :2] - self.origin) / cell)
        hi = np.floor((boxes[:, 2:] - self.origin) / cell)
        self.top = hi.max(axis=0)                    # the last occupied cell on each axis (as floats)
        self.rows = int(self.top[1]) + 3             # rows -1 .. top + 1: the cells around are keys too
        lo, hi = lo.astype(np.int64), hi.astype(np.int64)
        span_x, span_y = hi[:, 0] - lo[:, 0] + 1, hi[:, 1] - lo[:, 1] + 1
        box_of, local = _expand(np.zeros(len(boxes), np.intp), span_x * span_y)
        key = (lo[box_of, 0] + local % span_x[box_of]) * self.rows + lo[box_of, 1] + local // span_x[box_of] + 1
        order = np.argsort(key, kind="stable")       # stable: boxes stay in ascending order within a cell
        key = key.take(order)
        self.items = ids.take(box_of.take(order))
        first = np.flatnonzero(np.concatenate(([True], key[1:] != key[:-1])))
        self.keys = key.take(first)
        self.starts = np.append(first, len(key))

    def query(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # a point beyond the occupied cells goes to a cell just outside them, which holds no box
        ij = np.clip(np.floor((points - self.origin) / self.cell), -1, self.top + 1).astype(np.int64)
        key = ij[:, 0] * self.rows + ij[:, 1] + 1
        at = np.minimum(np.searchsorted(self.keys, key), len(self.keys) - 1)
        hit = self.keys.take(at) == key
        first = np.where(hit, self.starts.take(at), 0)
        count = np.where(hit, self.starts.take(at + 1) - self.starts.take(at), 0)
        point_of, slot = _expand(first, count)
        return point_of, self.items.take(slot)


@dataclass
class ObstaclePairs:
    """For each (robot, obstacle) pair in reach: the signed distance and the direction away from the obstacle.

    robot, obstacle : (P,) int; distance : (P,) [m] from the robot's centre to the obstacle's boundary, negative
    inside; nearest : (P, 2) the nearest boundary point [m]; normal : (P, 2) unit vector from the obstacle toward
    free space at the robot (zero where undefined); inside : (N,) bool, the robot's centre is inside some obstacle.
    """

    robot: np.ndarray
    obstacle: np.ndarray
    distance: np.ndarray
    nearest: np.ndarray
    normal: np.ndarray
    inside: np.ndarray


class ObstacleIndex:
    """Spatial index over an ObstacleGeometry for queries within a fixed reach; rebuild it when obstacles move.

    The (point, segment) and (point, polygon) candidates of a query are kept, with a skin, and reused while no
    point has moved more than half the skin (a Verlet list): robots move a few centimetres a step.
    """

    def __init__(self, geometry: ObstacleGeometry, reach: float):
        """reach : the largest centre-to-boundary distance any query needs [m]."""
        self.geometry = geometry
        self.reach = float(reach)
        g = geometry
        grow = (g.cap + self.reach + CANDIDATE_SKIN)[:, None]
        seg_boxes = np.hstack([np.minimum(g.a, g.b) - grow, np.maximum(g.a, g.b) + grow])
        self.segment_grid = BoxGrid(seg_boxes, self.reach)
        self.solid_ids = np.flatnonzero(g.solid)
        self.solid_boxes = g.bounds()[self.solid_ids] if len(self.solid_ids) else np.empty((0, 4))
        self.solid_grid = BoxGrid(self.solid_boxes, max(self.reach, 1.0))
        self._cached_at: np.ndarray | None = None

    def _candidates(self, pos: np.ndarray):
        """(robot, segment) candidates within reach + skin, and (robot, polygon) with the robot near its box:
        (_SegmentCandidates, _PolygonCandidates)."""
        at = self._cached_at
        if at is not None and len(at) == len(pos) and max_moved(pos, at) <= CANDIDATE_SKIN / 2:
            return self._cached
        g = self.geometry
        robot, seg = self.segment_grid.query(pos)
        q = pos.take(robot, axis=0)
        foot = segment_nearest(q, g.a.take(seg, axis=0), g.b.take(seg, axis=0))
        near = length(*(q - foot).T) - g.cap.take(seg) <= self.reach + CANDIDATE_SKIN
        robot, seg = robot.compress(near), seg.compress(near)
        s_robot, box = self.solid_grid.query(pos)
        lo, hi = self.solid_boxes[box, :2] - CANDIDATE_SKIN, self.solid_boxes[box, 2:] + CANDIDATE_SKIN
        q = pos.take(s_robot, axis=0)
        in_box = np.all((q >= lo) & (q <= hi), axis=1)
        self._cached = (_SegmentCandidates.of(robot, seg, g),
                        _PolygonCandidates.of(s_robot.compress(in_box), self.solid_ids.take(box.compress(in_box)), g))
        self._cached_at = pos.copy()
        return self._cached

    def pairs(self, pos: np.ndarray, reach: np.ndarray | float | None = None) -> ObstaclePairs:
        """The nearest boundary point of every obstacle within ``reach`` of each robot centre.

        Parameters
        ----------
        pos : ndarray, shape (N, 2)
            Robot centres [m].
        reach : float or ndarray, shape (N,), optional
            [m], at most the index's reach (its default). An obstacle containing the robot's centre is always
            reported, at any depth.

        Returns
        -------
        ObstaclePairs

        Examples
        --------
        >>> from robpath.model.obstacles import CircleObstacle, RectObstacle
        >>> from robpath.model.params import World
        >>> g = build_geometry([RectObstacle(id="box", center=(5.0, 5.0), size=(2.0, 2.0)),
        ...                     CircleObstacle(id="c", center=(0.0, 0.0), radius=1.0)], World(10, 10, False), 1.0)
        >>> p = ObstacleIndex(g, reach=3.0).pairs(np.array([[8.0, 5.0], [2.0, 0.0]]))
        >>> p.robot.tolist(), p.obstacle.tolist(), p.distance.tolist(), p.nearest.tolist()
        ([0, 1], [0, 1], [2.0, 1.0], [[6.0, 5.0], [1.0, 0.0]])
        """
        g = self.geometry
        n = len(pos)
        reach = self.reach if reach is None else reach
        reach = np.full(n, float(reach)) if np.ndim(reach) == 0 else np.asarray(reach, float)
        segments, polygons = self._candidates(pos)
        robot, owner, foot = _nearest_per_pair(pos, segments)
        diff = pos.take(robot, axis=0) - foot
        centre_dist = length(diff[:, 0], diff[:, 1])
        unit = unit_rows(diff, centre_dist)
        cap = g.cap.take(g.starts.take(owner))
        nearest = foot + scale_rows(cap, unit)
        dist = centre_dist - cap                        # negative inside a circle
        normal = unit                                   # a circle's outward direction holds inside it too

        in_robot, in_obstacle = self._solid_containing(pos, polygons)
        if len(in_robot):
            # inside a polygon: the candidates may miss its nearest edge (they are only the edges near the
            # robot's cell), so take the exit from all of its edges; such pairs are rare
            n_obs = g.n_obstacles
            keep = ~np.isin(robot * n_obs + owner, in_robot * n_obs + in_obstacle)
            robot, owner, dist, nearest, normal = robot[keep], owner[keep], dist[keep], nearest[keep], normal[keep]
            seg_of, segs = _expand(g.starts[in_obstacle], g.starts[in_obstacle + 1] - g.starts[in_obstacle])
            d_robot, d_owner, d_foot = _nearest_per_pair(pos, _SegmentCandidates.of(in_robot[seg_of], segs, g))
            to_boundary = d_foot - pos[d_robot]
            depth = length(to_boundary[:, 0], to_boundary[:, 1])
            d_normal = unit_rows(to_boundary, depth)
            robot, owner = np.concatenate([robot, d_robot]), np.concatenate([owner, d_owner])
            dist, nearest = np.concatenate([dist, -depth]), np.concatenate([nearest, d_foot])
            normal = np.concatenate([normal, d_normal])
            order = np.lexsort((owner, robot))          # keep pairs sorted by robot, then obstacle
            robot, owner, dist, nearest, normal = robot[order], owner[order], dist[order], nearest[order], normal[order]
        inside = np.zeros(n, bool)
        inside[robot.compress(dist < 0)] = True
        keep = (dist <= reach.take(robot)) | (dist < 0)
        return ObstaclePairs(robot.compress(keep), owner.compress(keep), dist.compress(keep),
                             nearest.compress(keep, axis=0), normal.compress(keep, axis=0), inside)

    def cap_contacts(self, pos: np.ndarray, reach: np.ndarray):
        """The speed cap's contacts that ``pairs`` leaves out: every edge within ``reach`` (N,) [m] of each robot
        centre other than its obstacle's nearest, as (robot (E,), obstacle (E,), distance (E,) [m] from the centre
        to the edge's capsule, normal (E, 2) unit vector away from it).

        ``pairs`` gives one point per obstacle, which the repulsion wants, but at a concave corner the other edge
        is as near: a robot following one wall of a U into its inner corner stepped 4 cm into the other one. The
        edges of a polygon that holds the robot's centre are left out: their normals point inward, and the way
        out is ``pairs``' own.
        """
        segments, polygons = self._candidates(pos)
        empty = np.empty(0, np.intp)
        if len(segments.robot) == 0:
            return empty, empty, np.empty(0), np.empty((0, 2))
        q = pos.take(segments.robot, axis=0)
        t = segment_parameter(q, segments.a, segments.b)
        # an edge whose nearest point is an end (a zero-length one has nothing else): the neighbouring edge, or the
        # obstacle's nearest point, holds the robot off that corner already, and a second contact there only
        # slows robots rounding convex corners
        beside = (t > 0.0) & (t < 1.0)
        diff = q - segments.a - scale_rows(np.clip(t, 0.0, 1.0), segments.b - segments.a)
        centre = length(diff[:, 0], diff[:, 1])
        dist = centre - segments.cap
        other = beside.copy()
        other[_nearest_of_each(dist, segments)] = False
        rows = np.flatnonzero(other & (dist <= reach.take(segments.robot)))
        robot, owner = segments.robot.take(rows), segments.owner.take(rows)
        in_robot, in_obstacle = self._solid_containing(pos, polygons)
        if len(in_robot):
            n_obs = self.geometry.n_obstacles
            outside = ~np.isin(robot * n_obs + owner, in_robot * n_obs + in_obstacle)
            rows, robot, owner = rows.compress(outside), robot.compress(outside), owner.compress(outside)
        return robot, owner, dist.take(rows), unit_rows(diff.take(rows, axis=0), centre.take(rows))

    def _solid_containing(self, pos: np.ndarray, c: "_PolygonCandidates") -> tuple[np.ndarray, np.ndarray]:
        """(robot, obstacle) for every polygon obstacle that contains the robot centre (even-odd rule)."""
        if len(self.solid_ids) == 0:
            return np.empty(0, np.intp), np.empty(0, np.intp)
        q = pos.take(c.edge_robot, axis=0)
        qx, qy = q[:, 0], q[:, 1]
        straddles = (c.ay > qy) != (c.by > qy)
        dy = np.where(straddles, c.by - c.ay, 1.0)
        x_cross = c.ax + (qy - c.ay) * (c.bx - c.ax) / dy
        crossings = np.bincount(c.pair_of, weights=straddles & (qx < x_cross), minlength=len(c.robot))
        odd = crossings.astype(np.intp) % 2 == 1
        return c.robot.compress(odd), c.obstacle.compress(odd)


def _expand(first: np.ndarray, counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Ranges [first, first + count) laid end to end: (range index (T,), element (T,))."""
    range_of = np.repeat(np.arange(len(first)), counts)
    element = np.repeat(first, counts) + np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    return range_of, element


@dataclass
class _SegmentCandidates:
    """(robot, segment) candidates with what does not depend on the robots' positions gathered once: the
    segments' ends and radii, their obstacles, and the (robot, obstacle) groups (start and size of each)."""

    robot: np.ndarray
    a: np.ndarray
    b: np.ndarray
    cap: np.ndarray
    owner: np.ndarray
    starts: np.ndarray
    counts: np.ndarray
    group: np.ndarray

    @classmethod
    def of(cls, robot: np.ndarray, seg: np.ndarray, g: ObstacleGeometry) -> "_SegmentCandidates":
        owner = g.owner.take(seg)
        key = robot * g.n_obstacles + owner
        starts = np.flatnonzero(np.r_[True, key[1:] != key[:-1]]) if len(seg) else np.empty(0, np.intp)
        counts = np.diff(np.r_[starts, len(key)])
        return cls(robot, g.a.take(seg, axis=0), g.b.take(seg, axis=0), g.cap.take(seg), owner, starts, counts,
                   np.repeat(np.arange(len(starts)), counts))


@dataclass
class _PolygonCandidates:
    """(robot, polygon) candidates of the inside test, with every edge of each pair gathered once."""

    robot: np.ndarray
    obstacle: np.ndarray
    pair_of: np.ndarray          # (E,) the pair of each edge row
    edge_robot: np.ndarray       # (E,) its robot
    ax: np.ndarray
    ay: np.ndarray
    bx: np.ndarray
    by: np.ndarray

    @classmethod
    def of(cls, robot: np.ndarray, obstacle: np.ndarray, g: ObstacleGeometry) -> "_PolygonCandidates":
        pair_of, seg = _expand(g.starts.take(obstacle), g.starts.take(obstacle + 1) - g.starts.take(obstacle))
        return cls(robot, obstacle, pair_of, robot.take(pair_of), g.a[:, 0].take(seg), g.a[:, 1].take(seg),
                   g.b[:, 0].take(seg), g.b[:, 1].take(seg))


def _nearest_per_pair(pos, c: _SegmentCandidates):
    """Reduce (robot, segment) candidates to (robot, obstacle) with the foot on the obstacle's nearest segment.

    The candidates must come grouped by robot and, within a robot, by obstacle (as BoxGrid.query and _expand
    give them: segments of one obstacle are contiguous). Returns robot (P,), obstacle (P,), foot (P, 2): the
    nearest point of the segment axis (capsule radius not yet applied).
    """
    q = pos.take(c.robot, axis=0)
    foot = segment_nearest(q, c.a, c.b)
    if len(c.robot) == 0:
        return c.robot, c.owner, foot
    diff = q - foot
    pick = _nearest_of_each(length(diff[:, 0], diff[:, 1]) - c.cap, c)
    return c.robot.take(pick), c.owner.take(pick), foot.take(pick, axis=0)


def _nearest_of_each(dist: np.ndarray, c: _SegmentCandidates) -> np.ndarray:
    """The candidate rows (one per (robot, obstacle) group of ``c``, the first of ties) with the least ``dist``."""
    group_min = np.minimum.reduceat(dist, c.starts)
    is_min = np.flatnonzero(dist == np.repeat(group_min, c.counts))
    group = c.group.take(is_min)
    return is_min[np.concatenate(([True], group[1:] != group[:-1]))]     # np.r_ costs ~10 µs more
