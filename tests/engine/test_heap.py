"""The engine keeps freed memory for the next step (robpath.engine.heap): a step's temporary arrays reuse the
pages the last step used instead of faulting fresh ones in."""

import os
import platform
import subprocess
import sys

import pytest

from robpath.engine import heap

GLIBC = platform.system() == "Linux" and platform.libc_ver()[0] == "glibc"

# A step's pattern: many temporaries of a few hundred kilobytes, all freed by the step's end. It prints the page
# faults of the repeated steps after the first.
STEPS = """
import resource, sys
import numpy as np
if sys.argv[1] == "kept":
    from robpath.engine.heap import keep_freed_heap
    assert keep_freed_heap()

def step():
    arrays = [np.ones(50_000) for _ in range(40)]     # 400 kB each, 16 MB in all
    return sum(float(a[-1]) for a in arrays)

step()
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range(20):
    step()
print(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
"""


def _faults(mode: str) -> int:
    env = {k: v for k, v in os.environ.items() if k not in heap.USER_SETTINGS}
    out = subprocess.run([sys.executable, "-c", STEPS, mode], capture_output=True, text=True, env=env, check=True)
    return int(out.stdout)


@pytest.mark.skipif(not GLIBC, reason="the setting is glibc's")
def test_steps_reuse_the_pages_the_last_step_freed():
    pages = 16 * 2**20 // 4096 * 20          # every page of every repeated step faulted in afresh
    default, kept = _faults("default"), _faults("kept")
    assert default > pages / 2               # what the engine meets without the setting: the heap is trimmed
    assert kept < pages / 20


def test_the_user_s_own_glibc_settings_are_left_alone(monkeypatch):
    monkeypatch.setattr(heap, "_kept", False)
    monkeypatch.setenv("MALLOC_TRIM_THRESHOLD_", "131072")
    assert heap.keep_freed_heap() is False


def test_nothing_is_changed_outside_glibc(monkeypatch):
    monkeypatch.setattr(heap, "_kept", False)
    monkeypatch.setattr(heap.platform, "libc_ver", lambda: ("", ""))
    assert heap.keep_freed_heap() is False
