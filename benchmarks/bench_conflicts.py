"""Micro-benchmark of ConflictNet.update: milliseconds per update for 1,000 and 10,000 random robots.

Robots stand on a jittered grid (about one per 1.44 m², so most have several neighbours within R_c) and
drive toward random goals; held robots stand still. Only ``update`` is timed: the KD-tree query and the
crude motion between updates are not. Run from the repository root:

    python benchmarks/bench_conflicts.py [--steps 100] [--sizes 1000 10000]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from robpath.engine.conflicts import ConflictNet, ConflictSettings  # noqa: E402

SPACING = 1.2  # grid pitch [m]
JITTER = 0.25  # per-axis jitter [m]; pitch − 2·jitter = 0.7 m > 2r, so nobody overlaps at the start
RADIUS = 0.25  # [m]
SPEED = 1.0  # [m/s]
DT = 0.05  # [s]
WARMUP = 20  # updates before timing, so that the marking holds pairs and waiters


def grid(rng: np.random.Generator, n: int) -> np.ndarray:
    """(n, 2) [m] jittered grid points."""
    side = int(np.ceil(np.sqrt(n)))
    cells = rng.permutation(side * side)[:n]
    return np.stack((cells % side, cells // side), axis=1) * SPACING + rng.uniform(-JITTER, JITTER, (n, 2))


def bench(n: int, steps: int, seed: int = 0) -> dict:
    """Time ``steps`` updates of an n-robot net; returns ms per update and the load it saw."""
    rng = np.random.default_rng(seed)
    settings = ConflictSettings()
    pos, goal = grid(rng, n), grid(rng, n)
    radius = np.full(n, RADIUS)
    vel = np.zeros((n, 2))
    stuck = np.zeros(n, dtype=np.int64)
    reach = settings.rho0 + 2 * RADIUS  # max R_c
    net = ConflictNet(n, settings)
    net.start()
    times, n_pairs, n_records, n_waiting = [], [], [], []
    for step in range(WARMUP + steps):
        to_goal = goal - pos
        rho_g = np.hypot(to_goal[:, 0], to_goal[:, 1])
        arrived = rho_g < 1e-3
        pairs = cKDTree(pos).query_pairs(reach, output_type="ndarray").T
        t0 = time.perf_counter()
        net.update(step, pos, vel, radius, rho_g, arrived, stuck, pairs)
        elapsed = time.perf_counter() - t0
        if step >= WARMUP:
            times.append(elapsed)
            n_pairs.append(pairs.shape[1])
            n_records.append(net.n_records)
            n_waiting.append(int(np.count_nonzero(net.place == 5)))
        moving = ~net.hold() & ~arrived
        speed = np.where(moving, np.minimum(SPEED, rho_g / DT), 0.0)
        vel = to_goal / np.maximum(rho_g, 1e-12)[:, None] * speed[:, None]
        new_pos = pos + vel * DT
        stuck = np.where(np.hypot(*(goal - new_pos).T) < rho_g - 1e-9, 0, stuck + 1)
        pos = new_pos
    t = np.array(times) * 1e3
    return {"n": n, "median_ms": float(np.median(t)), "mean_ms": float(t.mean()), "min_ms": float(t.min()),
            "pairs": int(np.mean(n_pairs)), "records": int(np.mean(n_records)),
            "waiting": int(np.mean(n_waiting))}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=100, help="timed updates per size (default 100)")
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000], help="robot counts")
    args = parser.parse_args(argv)
    print(f"{'robots':>8} {'median ms':>10} {'mean ms':>8} {'min ms':>8} {'pairs':>8} {'records':>8} "
          f"{'waiting':>8}")
    for n in args.sizes:
        r = bench(n, args.steps)
        print(f"{r['n']:>8} {r['median_ms']:>10.2f} {r['mean_ms']:>8.2f} {r['min_ms']:>8.2f} {r['pairs']:>8} "
              f"{r['records']:>8} {r['waiting']:>8}")


if __name__ == "__main__":
    main()
