"""Experiments: a sweep file's runs (scenarios × techniques × varied values × seeds), their table, summary and plots.

    import robpath
    rows = robpath.sweep("dead_ends.sweep.yaml", out="results/dead-ends")   # a list of dicts, one per run

``robpath.sweep`` is this module, and calling it calls ``run_sweep``. The command line's ``robpath sweep`` is the
same function. Modules: ``spec`` (sweep files), ``runner`` (chunks and where they run), ``store`` (the folder and
the table), ``summary`` (aggregates) and ``plots``.
"""

from __future__ import annotations

import os
import sys
import types
from pathlib import Path
from typing import Any

from robpath.sweep.runner import DEFAULT_BATCH

__all__ = ["DEFAULT_BATCH", "run_sweep"]


def run_sweep(sweep: str | os.PathLike, out: str | os.PathLike | None = None, *, workers: int | None = None,
              scheduler: str | None = None, batch: int | None = None, progress: bool = False,
              report: list | None = None) -> list[dict[str, Any]]:
    """Run the sweep file ``sweep`` and return its table: one dict per run, in the sweep's order.

    out : the sweep's folder (``results.csv``, ``summary.md``, ``plots/``, ``runs/<key>.json``); runs already
    there are not computed again. None keeps nothing on disk.
    workers : local worker processes (default: one per core; 0: run here, one after another); scheduler : the
    address of an existing Dask scheduler instead. batch : worlds of one configuration stepped together at most
    (default DEFAULT_BATCH; 1: one at a time). progress : show a progress bar on stderr. report : if given, gets appended
    ``{"runs": ..., "computed": ..., "reused": ...}``.
    Raises ScenarioError for a bad sweep file (file, line and key), RobpathError for an unreachable scheduler.
    """
    from tqdm import tqdm

    from robpath.engine.techniques import technique_names
    from robpath.errors import RobpathError
    from robpath.sweep.runner import execute
    from robpath.sweep.spec import load_sweep
    from robpath.sweep.store import Store, write_table

    batch = DEFAULT_BATCH if batch is None else batch
    if batch < 1:
        raise RobpathError(f"batch: expected a positive number of worlds, got {batch}")
    if workers is not None and workers < 0:
        raise RobpathError(f"workers: expected a number of processes >= 0, got {workers}")
    spec, runs = load_sweep(sweep, known_techniques=technique_names())
    store = Store(out) if out is not None else None
    on_disk = store.done() if store is not None else set()
    reports: dict[str, dict] = {}
    todo = list({r.key: r for r in runs if r.key not in on_disk}.values())
    bar = tqdm(total=len(runs), initial=len(runs) - len(todo), unit="run", file=sys.stderr, disable=not progress,
               dynamic_ncols=True)

    def finished(results) -> None:
        for run, result in results:
            if store is not None:
                store.save(run, result)
            reports[run.key] = result
        bar.update(len(results))

    complete = False
    try:
        execute(todo, finished, batch=batch, workers=(os.cpu_count() or 1) if workers is None else workers,
                scheduler=scheduler)
        complete = True
    finally:
        bar.close()
        rows = _finished_rows(runs, reports, store)
        if store is not None:
            write_table(store.root, rows)       # also when interrupted: the finished rows
    if store is not None and complete and rows:
        _write_summary(store.root, rows, spec)
    if report is not None:
        report.append({"runs": len(runs), "computed": len(todo), "reused": len(runs) - len(todo)})
    return rows


def _finished_rows(runs: list, reports: dict[str, dict], store) -> list[dict[str, Any]]:
    """The table's rows of the runs finished now (``reports``) or before (in ``store``), in the sweep's order."""
    from robpath.sweep.store import row

    saved = store.done() if store is not None else set()     # an interrupt may fall between save and here
    return [row(run, reports[run.key]) if run.key in reports else row(run, store.load(run.key))
            for run in runs if run.key in reports or run.key in saved]


def _write_summary(root: Path, rows: list[dict[str, Any]], spec) -> None:
    """``summary.md`` and ``plots/`` of a complete sweep."""
    from robpath.io.atomic import atomic_write_text
    from robpath.sweep.plots import write_plots  # matplotlib and scipy.stats: seconds to import
    from robpath.sweep.summary import summary_markdown

    atomic_write_text(root / "summary.md", summary_markdown(rows, spec.varied, f"Sweep {Path(spec.path).name}"))
    write_plots(root, rows, spec.varied)


class _CallableModule(types.ModuleType):
    """``robpath.sweep(...)``: the package, called, runs a sweep."""

    def __call__(self, *args, **kwargs):
        return run_sweep(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
