"""A sweep's folder: one JSON file per finished run (named by the run's key) and the table of them all.

Each run's report is written atomically as it arrives, so an interrupted sweep keeps every finished run and a
rerun computes only the missing ones. The table (``results.csv``) has one row per run in the sweep's order and
leaves out the wall-clock fields, so the same sweep gives the same table bit for bit wherever it ran.
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path
from typing import Any

from robpath.io.atomic import atomic_write_text
from robpath.sweep.spec import Run

RUNS = "runs"
TABLE = "results.csv"
WALL_CLOCK = ("wall_time", "steps_per_second")      # in each run's JSON only
IDENTITY = ("scenario", "technique", "seed")         # the table names these from the sweep, not the report
LEFT_OUT = ("per_robot",)                            # too wide for a table; in each run's JSON


class Store:
    """The folder ``root``: ``runs/<key>.json`` for every finished run."""

    def __init__(self, root: str | os.PathLike):
        self.root = Path(root)
        self.runs = self.root / RUNS
        try:
            self.runs.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            from robpath.errors import RobpathError
            raise RobpathError(f"{self.root}: cannot make the sweep folder: {err.strerror or err}") from None

    def done(self) -> set[str]:
        """Keys of the runs already on disk."""
        return {p.stem for p in self.runs.glob("*.json")}

    def save(self, run: Run, report: dict) -> None:
        record = {"run": {"scenario": run.scenario, "technique": run.technique, "seed": run.seed,
                          "overrides": dict(run.overrides), "max_steps": run.max_steps, "key": run.key},
                  "report": report}
        atomic_write_text(self.runs / f"{run.key}.json", json.dumps(record, indent=1) + "\n")

    def load(self, key: str) -> dict:
        with open(self.runs / f"{key}.json", encoding="utf-8") as handle:
            return json.load(handle)["report"]


def row(run: Run, report: dict) -> dict[str, Any]:
    """The run's table row: scenario, technique, seed, every varied key, then the report's metrics flattened
    (``collisions.robot_robot``), and ``arrival_time``: the simulated time until every robot had arrived (blank
    when some did not)."""
    out: dict[str, Any] = {"scenario": run.scenario, "technique": run.technique, "seed": run.seed}
    out.update(dict(run.overrides))
    for name, value in report.items():
        if name in WALL_CLOCK or name in IDENTITY or name in LEFT_OUT:
            continue
        if isinstance(value, dict):
            out.update({f"{name}.{inner}": v for inner, v in value.items()})
        else:
            out[name] = value
    out["arrival_time"] = report["sim_time"] if report["all_arrived"] else None
    return out


def table_text(rows: list[dict[str, Any]]) -> str:
    """The rows as CSV (columns in first-seen order; null is blank, booleans true/false, floats as repr)."""
    columns: dict[str, None] = {}
    for r in rows:
        columns.update(dict.fromkeys(r))
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns)
    for r in rows:
        writer.writerow([_cell(r.get(c)) for c in columns])
    return buffer.getvalue()


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


def write_table(root: str | os.PathLike, rows: list[dict[str, Any]]) -> Path:
    path = Path(root) / TABLE
    atomic_write_text(path, table_text(rows))
    return path
