"""How long a scenario file takes to load: the number behind ``robpath bench --load``."""

from __future__ import annotations

import os
import time
from pathlib import Path

from robpath.errors import RobpathError
from robpath.io import load_scenario, save_scenario
from robpath.model import Scenario


def time_load(scenario: Scenario, folder: str | os.PathLike) -> tuple[dict, Scenario]:
    """Save ``scenario`` into ``folder`` with the saver, then time ``load_scenario`` on that file.

    Returns ({"file_mb", "load_s"}, the loaded scenario), which must equal the saved one (the round trip).
    """
    path = Path(folder) / "benchmark.yaml"
    save_scenario(scenario, path)
    start = time.perf_counter()
    loaded = load_scenario(path)
    load_s = time.perf_counter() - start
    if loaded != scenario:
        raise RobpathError(f"{path}: the loaded scenario differs from the saved one")
    return {"file_mb": round(path.stat().st_size / 1e6, 2), "load_s": round(load_s, 3)}, loaded
