"""Trajectory export: every robot's pose at every step, as CSV (long format) or NumPy NPZ."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from robpath.errors import RobpathError
from robpath.io.atomic import atomic_write


def write_trajectory(path: str | os.PathLike, arrays: dict[str, np.ndarray]) -> None:
    """arrays: step (T,), time (T,) [s], x, y, heading (T, N) [m, m, deg], ids (N,). Written atomically.

    CSV columns: step, time, id, x, y, heading — one row per robot per step.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".csv", ".npz"):
        raise RobpathError(f"{path}: expected a trajectory file ending in .csv or .npz, got '{suffix or path.name}'")
    if suffix == ".npz":
        def write(f):
            np.savez_compressed(f, **arrays)
        atomic_write(path, write, binary=True)
        return
    steps, times, ids = arrays["step"], arrays["time"], arrays["ids"]
    t_count, n = arrays["x"].shape

    def write_csv(f):
        f.write("step,time,id,x,y,heading\n")
        for t in range(t_count):          # rows are written per step; the format is one line per robot
            block = np.column_stack([arrays["x"][t], arrays["y"][t], arrays["heading"][t]])
            lines = [f"{steps[t]},{times[t]:.6f},{ids[k]},{block[k, 0]:.6f},{block[k, 1]:.6f},{block[k, 2]:.4f}\n"
                     for k in range(n)]
            f.writelines(lines)
    atomic_write(path, write_csv, binary=False)
