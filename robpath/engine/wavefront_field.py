"""Navigation fields: the distance to a target through free space, on a grid over the whole world.

The grid's nodes are the centres of square cells of side ``h``. A node is free when a robot of the largest radius
standing there keeps clear of every obstacle (shapes and maps, measured by the engine's own obstacle index, so
the two mix as they do in a step) and of a walled world's border. Free nodes are joined to their 8 neighbours
(a diagonal only where both orthogonal neighbours are free, so no path cuts a corner); an edge costs its length,
more near obstacles (up to 1 + CLEARANCE_WEIGHT times, fading out at ρ0 of clearance) so that paths keep off the
walls where there is room. SciPy's Dijkstra gives the distance from each target to every node: the only minimum
of each field is its target, so a robot that descends it cannot be trapped by any dead end.

Fields are sampled by bilinear interpolation of the node distances and of their central-difference gradients.
Nodes a robot cannot stand on take the distance of the nearest reachable neighbour plus the way there, so the
gradient points back into free space from a robot pressed against a wall.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from robpath.engine.geometry import DTYPE, TINY, build_geometry, length
from robpath.engine.raster import obstacle_index

MAX_NODES = 250_000            # nodes of one grid at most (the cell grows to fit): a rebuild stays a few seconds
MAX_VALUES = 8_000_000         # nodes × targets at most: the fields stay near 32 MB (float32) and one rebuild a few
                               # seconds, since a drag or a technique switch in the window waits for it
CELLS_PER_RADIUS = 3.0         # cell h = radius / this, where the budgets allow
MIN_CELL = 0.02                # [m]
CLEARANCE_WEIGHT = 2.0         # an edge touching the free space's rim costs this much more than in the open
FILL_ROUNDS = 4                # rings of blocked nodes around free space that get a distance (and a gradient)
CHUNK_POINTS = 65536           # nodes per obstacle query
DIJKSTRA_BATCH = 16            # targets per Dijkstra call (each gives one (nodes,) row of float64)
DISC_BATCH = 256               # discs measured against their windows at a time (bounded memory)


class NavigationFields:
    """One field per target over the world: ``sample(pos, target_index)`` → (distance (N,), direction (N, 2)).

    world : the scenario's World; obstacles : the obstacles the fields go round; targets (K, 2) [m];
    radius : the largest robot radius [m]; rho0 : the repulsion's influence distance [m] (the clearance cost's
    reach); alpha : the default repulsive gain (only for building the obstacle index).
    """

    def __init__(self, world, obstacles, targets: np.ndarray, radius: float, rho0: float, alpha: float = 1.0):
        self.width, self.height = float(world.width), float(world.height)
        targets = np.asarray(targets, DTYPE).reshape(-1, 2)
        k = max(len(targets), 1)
        area = self.width * self.height
        h = max(radius / CELLS_PER_RADIUS, MIN_CELL, math.sqrt(area / MAX_NODES), math.sqrt(area * k / MAX_VALUES))
        self.h = h
        self.nx = max(int(math.ceil(self.width / h)), 2)
        self.ny = max(int(math.ceil(self.height / h)), 2)
        self.targets, self.radius, self.rho0 = targets, float(radius), float(rho0)
        self.clearance = self._clearance(world, obstacles, radius, rho0, alpha)
        self.fields = np.empty((len(targets), self.ny, self.nx), np.float32)
        self._static: np.ndarray | None = None     # the fields as first solved, kept once a replan changes them
        if len(targets):
            self._solve(np.arange(len(targets)), self.clearance)

    def replan(self, indices: np.ndarray, discs: np.ndarray, disc_radius: np.ndarray, detour: float) -> None:
        """Solve the fields of targets ``indices`` again with discs (D, 2) [m] of radii (D,) as soft obstacles
        (robots parked or standing in a jam). A node a robot cannot stand on for a disc stays in the graph, but
        crossing a disc costs about ``detour`` [m] more: a way round that is shorter than that is taken where the
        world has one, and the field still reaches every node the static obstacles let it reach, so a robot whose
        only way is past standing robots keeps its way (and waits, or asks them to make way)."""
        if self._static is None:
            self._static = self.fields.copy()          # before the first replan the fields are the static ones
        clearance, surcharge = self.clearance, None
        if len(discs):
            gap = self._disc_gap(discs, disc_radius)
            covered = (gap <= 0) & (self.clearance > 0)
            # off a disc the clearance cost sees the disc; on one the node keeps a sliver of clearance, so it stays
            # in the graph
            clearance = np.where(self.clearance > 0, np.maximum(np.minimum(self.clearance, gap), 1e-6),
                                 self.clearance)
            # the way across a disc is about 2·(its radius + the robot's): a surcharge per metre that adds
            # ``detour`` over that chord
            chord = 2.0 * (float(np.max(disc_radius)) + self.radius)
            surcharge = np.where(covered, detour / max(chord, self.h), 0.0)
        self._solve(np.asarray(indices, np.intp), clearance, surcharge)

    @property
    def replanned(self) -> bool:
        """Whether some field has been solved again round discs since it was built."""
        return self._static is not None

    @property
    def static(self) -> np.ndarray:
        """(K, ny, nx) the fields round the static obstacles alone (what robots standing in the way change)."""
        return self.fields if self._static is None else self._static

    def _disc_gap(self, discs: np.ndarray, disc_radius: np.ndarray) -> np.ndarray:
        """(ny, nx) [m] the rim clearance of a robot of the largest radius to the nearest of the discs, over the
        nodes within the clearance cost's reach of one (ρ0 elsewhere)."""
        gap_all = np.full((self.ny, self.nx), float(self.rho0))
        # the nodes of a square window around each disc, as far as its clearance reaches
        reach = float(np.max(disc_radius)) + self.radius + self.rho0
        half = int(np.ceil(reach / self.h)) + 1
        offsets = np.arange(-half, half + 1)
        j = np.floor(discs[:, 0] / self.h).astype(np.intp)[:, None, None] + offsets[None, None, :]
        i = np.floor(discs[:, 1] / self.h).astype(np.intp)[:, None, None] + offsets[None, :, None]
        i, j = np.broadcast_arrays(i, j)
        disc = np.broadcast_to(np.arange(len(discs))[:, None, None], i.shape)
        inside = (i >= 0) & (i < self.ny) & (j >= 0) & (j < self.nx)
        i, j, disc = i[inside], j[inside], disc[inside]
        gap = length((j + 0.5) * self.h - discs[disc, 0], (i + 0.5) * self.h - discs[disc, 1]) \
            - disc_radius[disc] - self.radius
        np.minimum.at(gap_all, (i, j), gap)
        return gap_all

    # ------------------------------------------------------------------ building
    def node_xy(self) -> np.ndarray:
        """(ny·nx, 2) node centres [m], row by row from the bottom."""
        x = (np.arange(self.nx) + 0.5) * self.h
        y = (np.arange(self.ny) + 0.5) * self.h
        return np.column_stack([np.tile(x, self.ny), np.repeat(y, self.nx)])

    def _clearance(self, world, obstacles, radius, rho0, alpha) -> np.ndarray:
        """(ny, nx) rim clearance of a robot of ``radius`` at each node [m], capped at ρ0 (≤ 0: blocked).

        The nodes inside a polygon are found row by row (``_inside_polygons``) rather than by the index's inside
        test, which takes every edge of a polygon for every node in its bounding box (a polygon as large as the
        world cost tens of seconds); they are blocked whatever their depth, so only the distances outside are
        measured."""
        geometry = build_geometry(tuple(obstacles), world, alpha)
        xy = self.node_xy()
        clear = np.full(len(xy), float(rho0))
        if geometry.n_obstacles:
            inside = self._inside_polygons(geometry).ravel()
            outline = replace(geometry, solid=np.zeros_like(geometry.solid))     # distances to the edges only
            index = obstacle_index(outline, radius + rho0, radius + self.h)
            for lo in range(0, len(xy), CHUNK_POINTS):
                pts = xy[lo:lo + CHUNK_POINTS]
                pairs = index.pairs(pts, radius + rho0)
                part = np.full(len(pts), float(rho0))
                np.minimum.at(part, pairs.robot, pairs.distance - radius)
                clear[lo:lo + CHUNK_POINTS] = part
            clear[inside] = -radius
        if world.walls:
            edge = np.minimum.reduce([xy[:, 0], xy[:, 1], self.width - xy[:, 0], self.height - xy[:, 1]]) - radius
            clear = np.minimum(clear, edge)
        return clear.reshape(self.ny, self.nx)

    def _inside_polygons(self, g) -> np.ndarray:
        """(ny, nx) bool: the nodes whose centre lies inside a polygon obstacle, by the even-odd rule of the
        engine's own inside test (an edge counts for a node when it straddles the node's y and crosses to the
        right of it), evaluated along each row of nodes at once."""
        x = (np.arange(self.nx) + 0.5) * self.h
        y = (np.arange(self.ny) + 0.5) * self.h
        inside = np.zeros((self.ny, self.nx), bool)
        for k in np.flatnonzero(g.solid):
            a, b = g.a[g.starts[k]:g.starts[k + 1]], g.b[g.starts[k]:g.starts[k + 1]]
            if len(a) == 0:
                continue
            lo = max(int(np.searchsorted(y, min(a[:, 1].min(), b[:, 1].min()))) - 1, 0)
            hi = min(int(np.searchsorted(y, max(a[:, 1].max(), b[:, 1].max()))) + 1, self.ny)
            qy = y[lo:hi, None]
            ay, by, ax, bx = a[None, :, 1], b[None, :, 1], a[None, :, 0], b[None, :, 0]
            straddles = (ay > qy) != (by > qy)
            dy = np.where(straddles, by - ay, 1.0)
            x_cross = ax + (qy - ay) * (bx - ax) / dy
            row, edge = np.nonzero(straddles)
            # a node j is to the left of a crossing when x[j] < x_cross: the first node that is not
            first_not = np.searchsorted(x, x_cross[row, edge], side="left")
            right_of = np.zeros((hi - lo, self.nx + 1), np.int64)    # crossings at or left of each node
            np.add.at(right_of, (row, first_not), 1)
            crossings_left = np.cumsum(right_of, axis=1)[:, :self.nx]
            crossings_right = straddles.sum(axis=1)[:, None] - crossings_left
            inside[lo:hi] |= crossings_right % 2 == 1
        return inside

    def _solve(self, indices: np.ndarray, clearance: np.ndarray, surcharge: np.ndarray | None = None) -> None:
        """The fields of the targets ``indices`` over the nodes whose ``clearance`` (ny, nx) [m] is above 0; an
        edge costs ``surcharge`` (ny, nx) times its length more at nodes that have one (soft obstacles)."""
        from scipy.ndimage import grey_erosion
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import dijkstra

        ny, nx, h, rho0 = self.ny, self.nx, self.h, self.rho0
        targets = self.targets[indices]
        free = clearance > 0
        g = ny * nx
        node = np.arange(g).reshape(ny, nx)
        penalty = CLEARANCE_WEIGHT * np.clip(1.0 - clearance / max(rho0, 1e-9), 0.0, 1.0) ** 2
        if surcharge is not None:
            penalty = penalty + surcharge
        rows, cols, weights = [], [], []
        for dy, dx in ((0, 1), (1, 0), (1, 1), (1, -1)):
            a = node[:ny - dy, max(0, -dx):nx - max(0, dx)].ravel()
            b = a + dy * nx + dx
            ok = free.ravel()[a] & free.ravel()[b]
            if dx and dy:           # a diagonal only where both orthogonal neighbours are free
                ok &= free.ravel()[a + dx] & free.ravel()[a + dy * nx]
            a, b = a[ok], b[ok]
            step = h * math.hypot(dx, dy)
            w = step * (1.0 + 0.5 * (penalty.ravel()[a] + penalty.ravel()[b]))
            rows += [a, b]
            cols += [b, a]
            weights += [w, w]
        # one source node per target, joined to the free nodes around the target by their straight distance
        xy = self.node_xy()
        t_rows, t_cols, t_w = [], [], []
        for k, (tx, ty) in enumerate(targets):
            i0, j0 = int(np.clip(ty / h, 0, ny - 1)), int(np.clip(tx / h, 0, nx - 1))
            for reach in (2, 4, 8, 16, max(nx, ny)):
                win = node[max(0, i0 - reach):i0 + reach + 1, max(0, j0 - reach):j0 + reach + 1].ravel()
                win = win[free.ravel()[win]]
                if len(win):
                    break
            d = length(xy[win, 0] - tx, xy[win, 1] - ty)
            near = win[d <= d.min() + 1.5 * h] if len(win) else win
            t_rows.append(np.full(len(near), g + k))
            t_cols.append(near)
            t_w.append(length(xy[near, 0] - tx, xy[near, 1] - ty) + 1e-9)
        graph = coo_matrix((np.concatenate(weights + t_w), (np.concatenate(rows + t_rows),
                                                              np.concatenate(cols + t_cols))),
                           shape=(g + len(targets), g + len(targets))).tocsr()
        for lo in range(0, len(targets), DIJKSTRA_BATCH):
            sources = np.arange(g + lo, g + min(lo + DIJKSTRA_BATCH, len(targets)))
            dist = dijkstra(graph, directed=True, indices=sources)[:, :g]
            for r, k in enumerate(indices[lo:lo + len(sources)]):
                d = dist[r].reshape(ny, nx)
                for _ in range(FILL_ROUNDS):      # blocked nodes next to reachable ones: uphill, away from walls
                    grown = grey_erosion(np.where(np.isfinite(d), d, np.inf), size=(3, 3), mode="nearest") + h
                    d = np.where(np.isfinite(d), d, grown)
                self.fields[k] = d.astype(np.float32)

    # ------------------------------------------------------------------ passages
    def lowest_reachable(self, targets: np.ndarray, starts: np.ndarray, centres: np.ndarray, half: float,
                         disc_of: np.ndarray, disc_xy: np.ndarray, disc_radius: np.ndarray,
                         start_slack: float = 0.0) -> np.ndarray:
        """(M,) [m] the lowest static distance to target ``targets[m]`` that a robot of the largest radius standing
        at ``starts[m]`` reaches within the square window of half-width ``half`` [m] round ``centres[m]``, with
        the discs whose ``disc_of`` is m (centres ``disc_xy`` (E, 2), radii (E,)) as hard obstacles (inf: it
        cannot move at all). The robot starts from its own node and from every node within ``start_slack`` [m]
        of it: discs made larger than the robots for the question may cover the node of a robot standing close to
        one, which would leave it no way at all. Whether standing robots leave a way past them, asked of all
        windows at once: one labelling of the (M, W, W) stack, each window its own plane."""
        from scipy.ndimage import label, minimum

        m = len(targets)
        if m == 0:
            return np.zeros(0)
        k = int(np.ceil(half / self.h))
        ci, cj = self._node_of(centres)
        offsets = np.arange(-k, k + 1)
        i = ci[:, None, None] + offsets[None, :, None]          # (M, W, 1) rows, (M, 1, W) columns
        j = cj[:, None, None] + offsets[None, None, :]
        inside = (i >= 0) & (i < self.ny) & (j >= 0) & (j < self.nx)
        ii, jj = np.clip(i, 0, self.ny - 1), np.clip(j, 0, self.nx - 1)
        free = inside & (self.clearance[ii, jj] > 0) & ~self._covered(ii, jj, disc_of, disc_xy, disc_radius, m)
        structure = np.zeros((3, 3, 3), bool)
        structure[1] = True                 # 8-neighbours within a window, none across windows
        labels, count = label(free, structure=structure)
        if count == 0:
            return np.full(m, np.inf)
        values = self.static[np.asarray(targets)[:, None, None], ii, jj].astype(DTYPE)
        lowest = minimum(np.where(np.isfinite(values), values, np.inf), labels, index=np.arange(1, count + 1))
        lowest = np.concatenate([[np.inf], np.asarray(lowest, DTYPE)])     # label 0: covered, no way from there
        return lowest[self._start_labels(labels, starts, ci, cj, k, start_slack)].min(axis=1)

    def _start_labels(self, labels: np.ndarray, starts: np.ndarray, ci: np.ndarray, cj: np.ndarray, k: int,
                      slack: float) -> np.ndarray:
        """(M, S) the labels of each window's start nodes: the node of starts[m] and the nodes whose centres lie
        within ``slack`` [m] of it (0 outside the window)."""
        s = int(np.ceil(slack / self.h)) if slack > 0 else 0
        d = np.arange(-s, s + 1)
        di, dj = (a.ravel() for a in np.meshgrid(d, d, indexing="ij"))
        si, sj = self._node_of(starts)
        ni, nj = si[:, None] + di[None, :], sj[:, None] + dj[None, :]          # (M, S) candidate nodes
        gap = length((nj + 0.5) * self.h - starts[:, :1], (ni + 0.5) * self.h - starts[:, 1:])
        near = ((di == 0) & (dj == 0))[None, :] | (gap <= slack)
        wi, wj = ni - ci[:, None] + k, nj - cj[:, None] + k
        inside = near & (wi >= 0) & (wi <= 2 * k) & (wj >= 0) & (wj <= 2 * k)
        rows = np.broadcast_to(np.arange(len(starts))[:, None], wi.shape)
        return np.where(inside, labels[rows, np.clip(wi, 0, 2 * k), np.clip(wj, 0, 2 * k)], 0)

    def _covered(self, ii: np.ndarray, jj: np.ndarray, disc_of: np.ndarray, disc_xy: np.ndarray,
                 disc_radius: np.ndarray, m: int) -> np.ndarray:
        """(M, W, W) bool: the window nodes (rows ``ii`` (M, W, 1), columns ``jj`` (M, 1, W)) on which a robot of the
        largest radius would overlap one of its window's discs."""
        covered = np.zeros((m, ii.shape[1], jj.shape[2]), bool)
        x = (jj + 0.5) * self.h
        y = (ii + 0.5) * self.h
        for lo in range(0, len(disc_of), DISC_BATCH):        # bounded memory: (DISC_BATCH, W, W) at a time
            e = slice(lo, lo + DISC_BATCH)
            q = disc_of[e]
            gap = length(x[q] - disc_xy[e, 0, None, None], y[q] - disc_xy[e, 1, None, None]) \
                - disc_radius[e, None, None] - self.radius
            np.logical_or.at(covered, q, gap <= 0)
        return covered

    def static_at(self, pos: np.ndarray, target: np.ndarray) -> np.ndarray:
        """(N,) [m] the static field (round the obstacles alone) of targets ``target`` at the nodes of ``pos``."""
        i, j = self._node_of(pos)
        return self.static[target, i, j].astype(DTYPE)

    def clearance_at(self, pos: np.ndarray) -> np.ndarray:
        """(N,) [m] the rim clearance of a robot of the largest radius to the static obstacles at the nodes of
        ``pos`` (≤ 0 outside free space, −inf outside the world)."""
        i, j = self._node_of(pos)
        outside = (pos[:, 0] < 0) | (pos[:, 1] < 0) | (pos[:, 0] > self.width) | (pos[:, 1] > self.height)
        return np.where(outside, -np.inf, self.clearance[i, j])

    def _node_of(self, pos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(row (N,), column (N,)) of the cell that holds each point of ``pos`` (N, 2), clipped to the grid."""
        i = np.clip(np.floor(pos[:, 1] / self.h).astype(np.intp), 0, self.ny - 1)
        j = np.clip(np.floor(pos[:, 0] / self.h).astype(np.intp), 0, self.nx - 1)
        return i, j

    # ------------------------------------------------------------------ sampling
    def sample(self, pos: np.ndarray, target: np.ndarray, static: bool = False
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """At points pos (N, 2) toward targets target (N,) (indices into the targets given):
        (distance (N,) [m], unit direction of steepest descent (N, 2), known (N,) bool: the field reaches the
        point), of the fields as they are now or, with ``static``, as first solved (round the obstacles alone)."""
        n = len(pos)
        h = self.h
        fx = np.clip(pos[:, 0] / h - 0.5, 0.0, self.nx - 1.000001)
        fy = np.clip(pos[:, 1] / h - 0.5, 0.0, self.ny - 1.000001)
        j0, i0 = np.floor(fx).astype(np.intp), np.floor(fy).astype(np.intp)
        tx, ty = fx - j0, fy - i0
        f = self.static if static else self.fields
        dist = np.zeros(n)
        grad = np.zeros((n, 2))
        known = np.ones(n, bool)
        for di, dj, w in ((0, 0, (1 - tx) * (1 - ty)), (0, 1, tx * (1 - ty)), (1, 0, (1 - tx) * ty),
                          (1, 1, tx * ty)):
            # unreachable neighbours are inf: their differences are NaN and count as no slope
            i, j = i0 + di, j0 + dj
            d = f[target, i, j].astype(DTYPE)
            known &= np.isfinite(d)
            with np.errstate(invalid="ignore"):
                gx = (f[target, i, np.minimum(j + 1, self.nx - 1)] - f[target, i, np.maximum(j - 1, 0)]) / (2 * h)
                gy = (f[target, np.minimum(i + 1, self.ny - 1), j] - f[target, np.maximum(i - 1, 0), j]) / (2 * h)
            dist += w * np.where(np.isfinite(d), d, 0.0)
            grad[:, 0] += w * np.where(np.isfinite(gx), gx, 0.0)
            grad[:, 1] += w * np.where(np.isfinite(gy), gy, 0.0)
        size = length(grad[:, 0], grad[:, 1])
        direction = np.zeros((n, 2))
        ok = known & (size > TINY)
        direction[ok] = -grad[ok] / size[ok, None]
        return dist, direction, ok
