"""A large map: loading a 4,000 × 4,000 ROS map with its distance transform, and a step of 1,000 robots on it
against the same robots among a handful of shapes, measured in one run.

    python benchmarks/bench_map_scale.py [--size 4000] [--robots 1000] [--steps 40] [--repeats 3]

The map is the SLAM-like office of ``tools/make_slam_map.py`` tiled to the size (0.05 m cells, 200 m square).
Loading = reading the YAML and PGM, the grid, and SciPy's Euclidean distance transform with indices. Three
worlds hold the same robots (2 m lattice points clear of both the map and the shapes) with the same targets: the
office map, the five rectangles as shapes, and the same five rectangles drawn into a map of the same size (what
the map itself costs, with the robots' surroundings unchanged); all step with ``modified-escape`` and the Petri
net, one step of each in turn. Prints per repeat the medians and the ratios to the shapes world by the wall
clock and by CPU time, and the office map's obstacle look-ups (the map's query and the speed cap's contacts) in
CPU time.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))


SHAPES = [((20.0 + 35 * k, 100.0), (6.0, 40.0)) for k in range(5)]     # the handful of shapes: centre, size [m]


def write_big_map(folder: str, size: int) -> str:
    from make_slam_map import slam_image

    tile = slam_image(1)
    reps = (size // tile.shape[0] + 1, size // tile.shape[1] + 1)
    return _write_map(folder, "big", np.tile(tile, reps)[:size, :size])


def write_shapes_map(folder: str, size: int) -> str:
    """The five rectangles of the shapes world drawn into a map of ``size`` cells a side, free elsewhere."""
    from make_slam_map import CELL, FREE, OCCUPIED

    image = np.full((size, size), FREE, np.uint8)
    y = size * CELL - (np.arange(size) + 0.5) * CELL          # the top row first
    x = (np.arange(size) + 0.5) * CELL
    for (cx, cy), (w, h) in SHAPES:
        rows = (np.abs(y - cy) <= h / 2)[:, None]
        cols = (np.abs(x - cx) <= w / 2)[None, :]
        image[rows & cols] = OCCUPIED
    return _write_map(folder, "shapes", image)


def _write_map(folder: str, name: str, image: np.ndarray) -> str:
    from make_slam_map import CELL

    from robpath.io.occupancy import write_pgm

    write_pgm(os.path.join(folder, f"{name}.pgm"), image)
    path = os.path.join(folder, f"{name}.yaml")
    with open(path, "w") as handle:
        handle.write(f"image: {name}.pgm\nresolution: {CELL}\norigin: [0, 0, 0]\nnegate: 0\n"
                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return path


def time_load(path: str) -> float:
    from robpath.engine.raster import feature_transform
    from robpath.io import occupancy

    occupancy._CACHE.clear()
    start = time.perf_counter()
    grid = occupancy.load_map(path)
    feature_transform(grid.occupied, grid.cache)
    return time.perf_counter() - start


def worlds(path: str, shapes_path: str, n_robots: int) -> dict:
    """{"map", "shapes", "shapes as a map"}: Scenarios with the same robots and targets."""
    from robpath.io.maps import clear_of_maps
    from robpath.io.occupancy import load_map
    from robpath.model import MapObstacle, RectObstacle, RobotSpec, Scenario, Target, World
    from robpath.model.shapes import clear_discs, obstacle_region

    grid = load_map(path)
    w, h = grid.size
    world = World(width=w, height=h)
    shapes = tuple(RectObstacle(id=f"s{k}", center=c, size=size) for k, (c, size) in enumerate(SHAPES))
    mapped = Scenario(world=world, obstacles=(MapObstacle(id="map", file=path, grid=grid),))
    drawn = Scenario(world=world, obstacles=(MapObstacle(id="map", file=shapes_path, grid=load_map(shapes_path)),))
    xs, ys = np.meshgrid(np.arange(1.0, w - 1, 2.0), np.arange(1.0, h - 1, 2.0))
    xy = np.column_stack([xs.ravel(), ys.ravel()])
    radius = 0.25
    ok = clear_of_maps(mapped, xy, radius + 0.05) & clear_discs([obstacle_region(o) for o in shapes], xy, radius)
    xy = xy[ok]
    rng = np.random.default_rng(0)
    xy = xy[rng.permutation(len(xy))[:2 * n_robots]]
    starts, goals = xy[:n_robots], xy[n_robots:2 * n_robots]
    robots = tuple(RobotSpec(id=f"r{k}", position=tuple(p), target=f"t{k}", radius=radius)
                   for k, p in enumerate(starts))
    targets = tuple(Target(id=f"t{k}", position=tuple(p), radius=0.5) for k, p in enumerate(goals))
    return {"map": mapped.with_(robots=robots, targets=targets),
            "shapes": Scenario(world=world, obstacles=shapes, robots=robots, targets=targets),
            "shapes as a map": drawn.with_(robots=robots, targets=targets)}


def time_steps(scenarios: dict, steps: int) -> dict:
    """One step of each world in turn (the shared machine's load then weighs on all alike). Returns for each
    world the median ms per step by the wall clock and by the process's own CPU time (which a busy machine's
    other processes do not lengthen), and the median CPU ms of the "map" world's obstacle look-ups (its index's
    pairs and the speed cap's contacts: the map's own query, with the border walls')."""
    from robpath.engine.simulation import Simulation

    names = list(scenarios)
    sims = [Simulation(scenarios[name], technique="modified-escape") for name in names]
    lookups = [0.0]
    index = sims[0].index
    for name in ("pairs", "cap_contacts"):
        method = getattr(index, name)

        def timed(*args, _method=method, **kwargs):
            t = time.thread_time()
            out = _method(*args, **kwargs)
            lookups[0] += time.thread_time() - t
            return out
        setattr(index, name, timed)
    for _ in range(5):
        for sim in sims:
            sim.step()
    wall, cpu, look = [[] for _ in sims], [[] for _ in sims], []
    for _ in range(steps):
        lookups[0] = 0.0
        for k, sim in enumerate(sims):
            t, c = time.perf_counter(), time.thread_time()
            sim.step()
            cpu[k].append(time.thread_time() - c)
            wall[k].append(time.perf_counter() - t)
        look.append(lookups[0])
    assert all(sim.metrics.robot_obstacle == 0 for sim in sims)
    return {"wall": {n: _ms(w) for n, w in zip(names, wall)}, "cpu": {n: _ms(c) for n, c in zip(names, cpu)},
            "lookups_cpu": _ms(look)}


def _ms(seconds: list[float]) -> float:
    """The median of step times [s], in ms."""
    return float(np.median(seconds) * 1e3)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=4000)
    parser.add_argument("--robots", type=int, default=1000)
    parser.add_argument("--steps", type=int, default=40)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as folder:
        path = write_big_map(folder, args.size)
        loads = [time_load(path) for _ in range(args.repeats)]
        print(f"load {args.size} × {args.size} with its distance transform: median {np.median(loads):.2f} s "
              f"[{min(loads):.2f}–{max(loads):.2f}]")
        scenarios = worlds(path, write_shapes_map(folder, args.size), args.robots)
        ratios = {(name, clock): [] for name in ("map", "shapes as a map") for clock in ("wall", "cpu")}
        for _ in range(args.repeats):
            t = time_steps(scenarios, args.steps)
            for name, clock in ratios:
                ratios[name, clock].append(t[clock][name] / t[clock]["shapes"])
            ms = ", ".join(f"{name} {t['wall'][name]:.2f} ms ({t['cpu'][name]:.2f} CPU)" for name in scenarios)
            print(f"{args.robots} robots, per step: {ms}; the office map's obstacle look-ups "
                  f"{t['lookups_cpu']:.2f} ms CPU", flush=True)
        for (name, clock), values in ratios.items():
            print(f"ratio {name} / shapes ({'CPU time' if clock == 'cpu' else 'wall clock'}): median "
                  f"{np.median(values):.2f} [{min(values):.2f}–{max(values):.2f}] over {len(values)} repeats")
    return 0


if __name__ == "__main__":
    sys.exit(main())
