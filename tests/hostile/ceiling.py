"""Run a command in a child process under a memory ceiling, and measure what it took.

The ceiling is an address-space limit (``RLIMIT_AS``) set in the child before it starts, so a regression that
allocates by the world's area or by the square of a crowd fails at once with MemoryError instead of swapping the
machine. ``Outcome.peak_mb`` comes from the child's resource usage (``os.wait4``), which on Linux keeps the
peak of the forked process before its exec, this pytest process's size; a child reports its own with
``own_peak_mb``.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DEFAULT_CEILING_MB = 1500      # address space; a plain run needs about 600 MB of it (NumPy, SciPy, Shapely)


@dataclass
class Outcome:
    returncode: int
    stdout: str
    stderr: str
    seconds: float
    peak_mb: float             # the child's peak resident memory, at least its parent's at fork


def run_limited(argv: list[str], ceiling_mb: float = DEFAULT_CEILING_MB, timeout: float = 60.0,
                cwd: str | os.PathLike | None = None) -> Outcome:
    """Run ``argv`` with the address space limited to ``ceiling_mb`` [MB] for at most ``timeout`` [s].

    The environment asks the numeric libraries for one thread each: their thread pools reserve address space
    without using it, which would only blur the ceiling.
    """
    limit = int(ceiling_mb * 1024 * 1024)

    def limit_memory():
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    env = child_env()
    start = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL,
                            text=True, env=env, cwd=cwd, preexec_fn=limit_memory)
    streams = {"out": [], "err": []}
    readers = [threading.Thread(target=lambda f=f, k=k: streams[k].append(f.read()))
               for k, f in (("out", proc.stdout), ("err", proc.stderr))]
    for reader in readers:
        reader.start()
    killer = threading.Timer(timeout, proc.kill)
    killer.start()
    try:
        _, status, usage = os.wait4(proc.pid, 0)       # this child's own resource usage, peak memory included
    finally:
        killer.cancel()
    proc.returncode = os.waitstatus_to_exitcode(status)
    for reader in readers:
        reader.join()
    proc.stdout.close()
    proc.stderr.close()
    seconds = time.perf_counter() - start
    err = "".join(streams["err"])
    if seconds >= timeout:
        err += f"\n(killed after {timeout:g} s)"
    return Outcome(proc.returncode, "".join(streams["out"]), err, seconds, usage.ru_maxrss / 1024.0)


def own_peak_mb() -> float:
    """[MB] this process's peak resident memory since it started its program (``VmHWM``). ``ru_maxrss`` keeps the
    peak of the process before its exec: a child forked from a pytest process of 615 MB reported 615 MB of its
    own, and failed a 600 MB bound on a machine where pytest had grown that large."""
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def child_env() -> dict:
    return {**os.environ, "PYTHONPATH": str(REPO), "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
            "MKL_NUM_THREADS": "1", "QT_QPA_PLATFORM": "offscreen"}


def robpath(*args: str, **options) -> Outcome:
    """``python -m robpath ARGS`` under the ceiling."""
    return run_limited([sys.executable, "-m", "robpath", *args], **options)
