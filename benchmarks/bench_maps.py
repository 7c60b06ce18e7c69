"""Maps in the MovingAI format: wavefront against modified-escape and ORCA on the same agents.

    python benchmarks/bench_maps.py [--agents 10,25,50] [--steps 12000] [--variant K] [--out DIR] [--json FILE]

Writes its own maps (32 × 32 cells: 10 % and 20 % random blocks, a room map, a maze) and scenario files with
each agent's optimal length (an octile Dijkstra on the cells, diagonals only between two free orthogonal
neighbours, as MovingAI counts them), imports them with ``robpath import`` (cell 1 m, robot radius 0.3 m) and
runs every technique on every (map, agents) pair in one process. ORCA (RVO2 through ``pyrvo``) steers each agent
straight at its goal with the blocked cells as polygons (cells merged into rectangles).

Columns: arrived, last arrival [s], collisions (robot–obstacle + robot–robot contact episodes), path ratio (the
median over arrived agents of path length / optimal length), ms per step (median). A run stops when every agent
is home or after ``--steps`` (600 s: four times the longest optimal time in the maze). ``--variant K`` draws every
map and its agents with seeds K higher: neighbours of the same kinds, to see how far one draw's result carries.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time

import numpy as np

from robpath.io.occupancy import read_movingai_scen, write_movingai_map, write_movingai_scen

SIZE = 32
CELL = 1.0
RADIUS = 0.3
TECHNIQUES = ("wavefront", "modified-escape", "orca")


# ------------------------------------------------------------------------------------------------ maps
def random_map(density: float, seed: int) -> np.ndarray:
    """(rows, cols) bool, top row first: each cell blocked with probability ``density``."""
    return np.random.default_rng(seed).random((SIZE, SIZE)) < density


def room_map(seed: int, rooms: int = 4, door: int = 2) -> np.ndarray:
    """A 4 × 4 grid of rooms with one-cell walls and a door of ``door`` cells in every inner wall."""
    rng = np.random.default_rng(seed)
    grid = np.zeros((SIZE, SIZE), bool)
    span = SIZE // rooms
    for k in range(1, rooms):
        grid[k * span, :] = True
        grid[:, k * span] = True
    for k in range(1, rooms):
        for r in range(rooms):
            lo = r * span + 1
            at = rng.integers(lo, lo + span - 1 - door + 1)
            grid[k * span, at:at + door] = False        # a door in the horizontal wall
            at = rng.integers(lo, lo + span - 1 - door + 1)
            grid[at:at + door, k * span] = False        # and in the vertical one
    return grid


def maze_map(seed: int, corridor: int = 2) -> np.ndarray:
    """A perfect maze (depth-first carving) with corridors ``corridor`` cells wide and one-cell walls."""
    rng = np.random.default_rng(seed)
    pitch = corridor + 1
    n = (SIZE - 1) // pitch
    grid = np.ones((SIZE, SIZE), bool)
    seen = np.zeros((n, n), bool)
    stack = [(0, 0)]
    seen[0, 0] = True

    def open_cell(i, j):
        grid[1 + i * pitch:1 + i * pitch + corridor, 1 + j * pitch:1 + j * pitch + corridor] = False

    open_cell(0, 0)
    while stack:
        i, j = stack[-1]
        options = [(i + di, j + dj) for di, dj in ((0, 1), (1, 0), (0, -1), (-1, 0))
                   if 0 <= i + di < n and 0 <= j + dj < n and not seen[i + di, j + dj]]
        if not options:
            stack.pop()
            continue
        a, b = options[rng.integers(len(options))]
        seen[a, b] = True
        open_cell(a, b)
        r0, c0 = 1 + min(i, a) * pitch, 1 + min(j, b) * pitch
        grid[r0:r0 + (pitch + corridor if a != i else corridor), c0:c0 + (pitch + corridor if b != j else corridor)] \
            = False
        stack.append((a, b))
    return grid


# ------------------------------------------------------------------------------------------------ scens
def octile_lengths(blocked: np.ndarray, source: tuple[int, int]) -> np.ndarray:
    """(rows, cols) octile distance [cells] from ``source`` (x, y from the top) over the free cells (inf where
    unreachable); a diagonal step needs both orthogonal neighbours free."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    rows, cols = blocked.shape
    free = ~blocked
    node = np.arange(rows * cols).reshape(rows, cols)
    a_list, b_list, w_list = [], [], []
    for dy, dx in ((0, 1), (1, 0), (1, 1), (1, -1)):
        a = node[:rows - dy, max(0, -dx):cols - max(0, dx)].ravel()
        b = a + dy * cols + dx
        ok = free.ravel()[a] & free.ravel()[b]
        if dx and dy:
            ok &= free.ravel()[a + dx] & free.ravel()[a + dy * cols]
        w = np.full(int(ok.sum()), np.sqrt(2.0) if dx and dy else 1.0)
        a_list += [a[ok], b[ok]]
        b_list += [b[ok], a[ok]]
        w_list += [w, w]
    graph = coo_matrix((np.concatenate(w_list), (np.concatenate(a_list), np.concatenate(b_list))),
                       shape=(rows * cols, rows * cols)).tocsr()
    return dijkstra(graph, directed=True, indices=node[source[1], source[0]]).reshape(rows, cols)


def make_agents(blocked: np.ndarray, count: int, seed: int):
    """``count`` agents with distinct starts and distinct goals in the largest free component, at least 2 cells
    apart on the way: [((sx, sy), (gx, gy), optimal length)]."""
    from scipy.ndimage import label

    rng = np.random.default_rng(seed)
    labels, n = label(~blocked, structure=np.ones((3, 3)))
    largest = np.argmax(np.bincount(labels.ravel())[1:]) + 1
    ys, xs = np.nonzero(labels == largest)
    order = rng.permutation(len(xs))
    starts = [(int(xs[k]), int(ys[k])) for k in order[:count]]
    goals_order = rng.permutation(len(xs))
    agents = []
    used = set()
    for s in starts:
        lengths = octile_lengths(blocked, s)
        for k in goals_order:
            g = (int(xs[k]), int(ys[k]))
            if g in used or g == s or not np.isfinite(lengths[g[1], g[0]]) or lengths[g[1], g[0]] < 2:
                continue
            used.add(g)
            agents.append((s, g, float(lengths[g[1], g[0]])))
            break
    return agents


def write_world(folder: str, name: str, blocked: np.ndarray, counts, variant: int = 0) -> dict[int, str]:
    """The map and one .scen per agent count (the largest count's agents, the first K of them)."""
    map_path = os.path.join(folder, f"{name}.map")
    write_movingai_map(map_path, blocked)
    agents = make_agents(blocked, max(counts), seed=len(name) + variant)
    scen = os.path.join(folder, f"{name}.scen")
    write_movingai_scen(scen, f"{name}.map", (SIZE, SIZE), agents)
    return {"map": map_path, "scen": scen}


# ------------------------------------------------------------------------------------------------ runs
def run_robpath(scenario, technique: str, steps: int, optimal: np.ndarray) -> dict:
    from robpath.engine.simulation import Simulation

    sim = Simulation(scenario, technique=technique)
    times = []
    for _ in range(steps):
        t = time.perf_counter()
        sim.step()
        times.append(time.perf_counter() - t)
        if sim.all_arrived:
            break
    arrived = sim.arrived
    ratio = sim.path_length[arrived] / np.maximum(optimal[arrived], 1e-9)
    return {"arrived": int(arrived.sum()), "last_arrival_s": float(sim.arrival_step[arrived].max() * sim.dt)
            if arrived.any() else None,
            "collisions": int(sim.metrics.robot_obstacle + sim.metrics.robot_robot),
            "path_ratio": float(np.median(ratio)) if arrived.any() else None,
            "ms_per_step": float(np.median(times) * 1e3)}


def blocked_rectangles(blocked_bottom_up: np.ndarray, cell: float) -> list[tuple[float, float, float, float]]:
    """Blocked cells merged into rectangles (runs along rows, then equal runs stacked): (x0, y0, x1, y1) [m]."""
    rows, cols = blocked_bottom_up.shape
    runs: dict[tuple[int, int], int] = {}          # (c0, c1) → first row of the open rectangle
    out = []
    for r in range(rows + 1):
        row_runs = set()
        if r < rows:
            line = blocked_bottom_up[r]
            c = 0
            while c < cols:
                if line[c]:
                    c1 = c
                    while c1 < cols and line[c1]:
                        c1 += 1
                    row_runs.add((c, c1))
                    c = c1
                else:
                    c += 1
        for run in list(runs):
            if run not in row_runs:
                r0 = runs.pop(run)
                out.append((run[0] * cell, r0 * cell, run[1] * cell, r * cell))
        for run in row_runs:
            runs.setdefault(run, r)
    return out


def run_orca(scenario, steps: int, optimal: np.ndarray) -> dict:
    from robpath.engine.bench import orca_parameters, require_pyrvo
    from robpath.engine.raster import RasterObstacle

    pyrvo = require_pyrvo()
    grid = scenario.obstacles[0].grid
    raster = RasterObstacle(grid.occupied, grid.cell_size)
    sim = pyrvo.RVOSimulator()
    dt = scenario.sim.dt
    sim.set_time_step(dt)
    d = scenario.robot_defaults
    p = orca_parameters(d.sensor_range, d.radius, d.max_speed)
    start = np.array([r.position for r in scenario.robots], float)
    target_of = {t.id: t for t in scenario.targets}
    goal = np.array([target_of[r.target].position for r in scenario.robots], float)
    goal_r = np.array([target_of[r.target].radius for r in scenario.robots], float)
    for x, y in start:
        sim.add_agent((float(x), float(y)), p["neighbor_dist"], p["max_neighbors"], p["time_horizon"],
                      p["time_horizon_obst"], p["radius"], p["max_speed"])
    w, h = scenario.world.width, scenario.world.height
    for x0, y0, x1, y1 in blocked_rectangles(grid.occupied, grid.cell_size) + [
            (-1, -1, w + 1, 0), (-1, h, w + 1, h + 1), (-1, 0, 0, h), (w, 0, w + 1, h)]:
        sim.add_obstacle([(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
    sim.process_obstacles()
    n = len(start)
    pos = start.copy()
    arrived = np.zeros(n, bool)
    arrival = np.full(n, -1)
    path = np.zeros(n)
    contacts_o = np.zeros(n, bool)
    contacts_r: set = set()
    episodes = 0
    times = []
    for step in range(steps):
        to_goal = goal - pos
        dist = np.hypot(*to_goal.T)
        scale = np.where(~arrived & (dist > 0), np.minimum(p["max_speed"], dist / dt) / np.maximum(dist, 1e-12), 0)
        for i, v in enumerate((to_goal * scale[:, None]).tolist()):
            sim.set_agent_pref_velocity(i, v)
        t = time.perf_counter()
        sim.do_step()
        times.append(time.perf_counter() - t)
        new = np.array([sim.get_agent_position(i).to_tuple() for i in range(n)], float)
        path += np.hypot(*(new - pos).T)
        pos = new
        # contacts, counted as episodes like the engine's metrics: a new touch after being apart
        rows, dist_o, _, _ = raster.query(pos, np.full(n, d.radius), d.radius + grid.cell_size)
        touching = np.zeros(n, bool)
        touching[rows[dist_o <= d.radius]] = True
        outside = (pos[:, 0] < d.radius) | (pos[:, 1] < d.radius) | (pos[:, 0] > w - d.radius) \
            | (pos[:, 1] > h - d.radius)
        touching |= outside
        episodes += int((touching & ~contacts_o).sum())
        contacts_o = touching
        from scipy.spatial import cKDTree
        pairs = {tuple(x) for x in cKDTree(pos).query_pairs(2 * d.radius - 1e-9, output_type="ndarray").tolist()}
        episodes += len(pairs - contacts_r)
        contacts_r = pairs
        now = ~arrived & (np.hypot(*(goal - pos).T) <= goal_r)
        arrived |= now
        arrival[now] = step + 1
        if arrived.all():
            break
    ratio = path[arrived] / np.maximum(optimal[arrived], 1e-9)
    return {"arrived": int(arrived.sum()), "last_arrival_s": float(arrival[arrived].max() * dt) if arrived.any()
            else None, "collisions": episodes, "path_ratio": float(np.median(ratio)) if arrived.any() else None,
            "ms_per_step": float(np.median(times) * 1e3)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agents", default="10,25,50")
    parser.add_argument("--steps", type=int, default=12000)
    parser.add_argument("--maps", default="random-10,random-20,rooms,maze")
    parser.add_argument("--techniques", default=",".join(TECHNIQUES))
    parser.add_argument("--variant", type=int, default=0, help="draw the maps and agents with seeds this much higher")
    parser.add_argument("--out", default=None, help="keep the maps and scenario files here")
    parser.add_argument("--json", default=None, help="write the rows as JSON here")
    args = parser.parse_args(argv)
    counts = [int(x) for x in args.agents.split(",")]
    techniques = args.techniques.split(",")
    v = args.variant
    makers = {"random-10": lambda: random_map(0.10, 10 + v), "random-20": lambda: random_map(0.20, 20 + v),
              "rooms": lambda: room_map(3 + v), "maze": lambda: maze_map(4 + v)}
    from robpath.io import load_scenario, save_scenario
    from robpath.io.map_import import import_map

    folder = args.out or tempfile.mkdtemp(prefix="robpath-maps-")
    os.makedirs(folder, exist_ok=True)
    rows = []
    print(f"{'map':<10} {'agents':>6} {'technique':<16} {'arrived':>8} {'last [s]':>9} {'collisions':>10} "
          f"{'path ratio':>10} {'ms/step':>8}")
    for name in args.maps.split(","):
        files = write_world(folder, name, makers[name](), counts, v)
        for k in counts:
            out = os.path.join(folder, f"{name}-{k}.yaml")
            save_scenario(import_map(files["map"], out, scen=files["scen"], agents=k, cell_size=CELL,
                                     robot_radius=RADIUS), out)
            scenario = load_scenario(out)
            optimal = np.array([e.optimal for e in read_movingai_scen(files["scen"], agents=k)]) * CELL
            for technique in techniques:
                if technique == "orca":
                    result = run_orca(scenario, args.steps, optimal)
                else:
                    result = run_robpath(scenario, technique, args.steps, optimal)
                row = {"map": name, "agents": k, "technique": technique, **result}
                rows.append(row)
                last = "-" if row["last_arrival_s"] is None else f"{row['last_arrival_s']:.1f}"
                ratio = "-" if row["path_ratio"] is None else f"{row['path_ratio']:.2f}"
                print(f"{name:<10} {k:>6} {technique:<16} {row['arrived']:>4}/{k:<3} {last:>9} "
                      f"{row['collisions']:>10} {ratio:>10} {row['ms_per_step']:>8.2f}", flush=True)
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(rows, handle, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
