"""Aggregates of a sweep's table: success rate, arrival time, path length and collisions, with 95 % intervals.

Success rates carry Wilson score intervals (``scipy.stats.binomtest``); means carry Student-t intervals over the
runs (arrival time over the runs in which every robot arrived). A group of one run has no interval.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy import stats

CONFIDENCE = 0.95


def success_interval(successes: int, runs: int) -> tuple[float, float]:
    """Wilson score interval of a success rate."""
    ci = stats.binomtest(successes, runs).proportion_ci(confidence_level=CONFIDENCE, method="wilson")
    return float(ci.low), float(ci.high)


def mean_interval(values: list[float]) -> tuple[float, float, float]:
    """(mean, low, high) of the values; low and high are nan for fewer than two values."""
    if not values:
        return math.nan, math.nan, math.nan
    x = np.asarray(values, float)
    mean = float(x.mean())
    if len(x) < 2:
        return mean, math.nan, math.nan
    sem = float(stats.sem(x))
    if sem == 0:
        return mean, mean, mean
    low, high = stats.t.interval(CONFIDENCE, len(x) - 1, loc=mean, scale=sem)
    return mean, float(low), float(high)


def aggregate(rows: list[dict[str, Any]], by: tuple[str, ...]) -> list[dict[str, Any]]:
    """One entry per distinct value of the columns ``by`` (in first-seen order) with the group's aggregates."""
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault(tuple(r.get(c) for c in by), []).append(r)
    out = []
    for key, group in groups.items():
        n = len(group)
        wins = sum(1 for r in group if r["all_arrived"])
        low, high = success_interval(wins, n)
        arrival = mean_interval([r["arrival_time"] for r in group if r["arrival_time"] is not None])
        path = mean_interval([r["path_length.mean"] for r in group])
        hits = [r["collisions.robot_obstacle"] + r["collisions.robot_robot"] for r in group]
        out.append({**dict(zip(by, key)), "runs": n, "successes": wins, "success_rate": wins / n,
                    "success_low": low, "success_high": high, "arrival_time": arrival[0],
                    "arrival_low": arrival[1], "arrival_high": arrival[2], "path_length": path[0],
                    "path_low": path[1], "path_high": path[2], "collisions_mean": float(np.mean(hits)),
                    "runs_with_collisions": sum(1 for h in hits if h)})
    return out


def _interval(mean: float, low: float, high: float, digits: int) -> str:
    if math.isnan(mean):
        return "-"
    if math.isnan(low):
        return f"{mean:.{digits}f}"
    return f"{mean:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


def markdown_table(groups: list[dict[str, Any]], by: tuple[str, ...]) -> str:
    head = [*by, "runs", "success rate [95 % CI]", "arrival time s [95 % CI]", "path length m [95 % CI]",
            "collisions per run", "runs with collisions"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for g in groups:
        cells = [str(g[c]) for c in by] + [
            str(g["runs"]),
            f"{g['success_rate']:.2f} [{g['success_low']:.2f}, {g['success_high']:.2f}]",
            _interval(g["arrival_time"], g["arrival_low"], g["arrival_high"], 1),
            _interval(g["path_length"], g["path_low"], g["path_high"], 2),
            f"{g['collisions_mean']:.2f}", str(g["runs_with_collisions"])]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def summary_markdown(rows: list[dict[str, Any]], varied: tuple[str, ...], title: str) -> str:
    """summary.md: the aggregates by scenario, technique and every varied value, then by technique and each
    varied key alone (over everything else)."""
    legend = (f"{len(rows)} runs. Success: every robot arrived. Arrival time: until the last robot arrived, over "
              f"the successful runs. Path length: the mean over a run's robots. Intervals: {CONFIDENCE:.0%}, Wilson "
              f"for rates, Student t for means.")
    parts = [f"# {title}", "", legend, "",
             "## By scenario, technique" + "".join(f", {v}" for v in varied), "",
             markdown_table(aggregate(rows, ("scenario", "technique", *varied)), ("scenario", "technique", *varied))]
    for name in varied:
        parts += ["", f"## By technique and {name}", "",
                  markdown_table(aggregate(rows, ("technique", name)), ("technique", name))]
    return "\n".join(parts) + "\n"
