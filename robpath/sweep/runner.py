"""Running a sweep's runs: in this process, on local worker processes, or on an existing Dask cluster.

Runs that differ only by seed are cut into chunks and a chunk is one task: its worlds are stepped together in one
``WorldBatch`` when they are small (each world's report is the one it gives alone, so the chunking changes no
result), one after another otherwise. Tasks go to ``dask.distributed``: a ``LocalCluster`` of worker processes by
default, or the scheduler at an address. The scheduler hands the tasks of a worker that dies to the others
(``distributed.scheduler.allowed-failures`` times), so a killed worker costs only the chunks it was running;
``retries`` also reruns a chunk that raised for a passing reason (a worker out of memory).
"""

from __future__ import annotations

import hashlib
import logging
import math
from collections.abc import Callable, Iterable
from pathlib import Path

from robpath.errors import RobpathError
from robpath.model.entities import RobotGroup
from robpath.sweep.spec import Run

DEFAULT_BATCH = 32        # worlds stepped together at most
BATCH_ROBOTS = 640        # robots stepped together at most: about where a step's time starts to grow with them
RETRIES = 2
TASKS_PER_WORKER = 1      # tasks cut at least this many per worker, so that none idles while another works;
                          # more, smaller batches would cost more steps in all (a batch step costs about the same
                          # for 12 worlds as for 24)

Done = Callable[[list[tuple[Run, dict]]], None]


def chunks(runs: list[Run], batch: int = DEFAULT_BATCH, workers: int = 1) -> list[list[Run]]:
    """The runs cut into tasks: runs of one configuration (differing by seed) in pieces of at most ``batch``
    worlds and BATCH_ROBOTS robots, in the sweep's order, and small enough to give each of ``workers`` workers
    a task. (Every world's report is the one it gives alone, so no cut changes a result.)"""
    groups: dict[tuple, list[Run]] = {}
    for run in runs:
        groups.setdefault(run.config, []).append(run)
    share = math.ceil(len(runs) / (TASKS_PER_WORKER * workers)) if workers > 1 else len(runs)
    out = []
    for group in groups.values():
        size = max(1, min(batch, share, BATCH_ROBOTS // max(1, _robot_count(group[0]))))
        out += [group[k:k + size] for k in range(0, len(group), size)]
    return out


def _robot_count(run: Run) -> int:
    return sum(e.count if isinstance(e, RobotGroup) else 1 for e in run.load().robots)


def run_chunk(runs: list[Run]) -> list[tuple[Run, dict]]:
    """The ``robpath run --json`` report of every run of one chunk (runs of one configuration)."""
    from robpath.engine.batch import batchable, run_batch
    from robpath.engine.report import metrics_dict, run_to_end
    from robpath.engine.simulation import Simulation

    first = runs[0]
    name = Path(first.scenario).name
    scenario = first.load()
    if len(runs) > 1 and batchable(scenario) is None:
        reports = run_batch(scenario, [r.seed for r in runs], technique=first.technique,
                            max_steps=first.max_steps, name=name)
        return list(zip(runs, reports))
    out = []
    for run in runs:
        scenario = run.load()
        sim = Simulation(scenario, technique=run.technique)
        steps = scenario.sim.max_steps if run.max_steps is None else run.max_steps
        out.append((run, metrics_dict(sim, name, run_to_end(sim, steps))))
    return out


def execute(runs: list[Run], done: Done, batch: int = DEFAULT_BATCH, workers: int = 2,
            scheduler: str | None = None) -> None:
    """Run every run, in ``chunks``, and call ``done`` with each chunk's results as it finishes (in the order
    they finish).

    workers : local worker processes (0: run the chunks here, one after another); scheduler : the address of an
    existing Dask scheduler (``tcp://host:8786``), which then decides where the chunks run.
    """
    if not runs:
        return
    if scheduler is None and workers == 0:
        for task in chunks(runs, batch):
            done(run_chunk(task))
        return
    try:
        from distributed import Client, KilledWorker, LocalCluster, as_completed
    except ImportError:
        raise RobpathError("running on worker processes needs dask.distributed: pip install 'dask[distributed]'"
                           ) from None
    cluster = None
    try:
        if scheduler is not None:
            try:
                client = Client(scheduler, timeout="10s")
            except (OSError, TimeoutError, ValueError) as err:
                raise RobpathError(f"--scheduler: cannot reach the Dask scheduler at {scheduler}: {err}") from None
        else:
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=logging.ERROR)
            client = Client(cluster)
        try:
            tasks = chunks(runs, batch, workers=max(1, sum(client.nthreads().values())))
            futures = [client.submit(run_chunk, task, key=_task_key(task), retries=RETRIES, pure=False)
                       for task in tasks]
            try:
                for future in as_completed(futures):
                    try:
                        done(future.result())
                    except KilledWorker as err:
                        raise RobpathError(f"the workers running one chunk of runs died too often, so the "
                                           f"scheduler gave it up: {err}") from None
                    future.release()
            except BaseException:
                client.cancel(futures)
                raise
        finally:
            client.close()
    finally:
        if cluster is not None:
            cluster.close()


def _task_key(task: Iterable[Run]) -> str:
    digest = hashlib.sha256("".join(run.key for run in task).encode()).hexdigest()[:20]
    return f"robpath-runs-{digest}"
