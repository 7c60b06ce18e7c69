"""Keep the memory a step frees for the next step, on Linux with glibc.

A step allocates and frees hundreds of temporary arrays, tens of megabytes in all at 10,000 robots. glibc gives
the freed top of its heap back to the system as soon as more than twice its largest recent ``mmap`` chunk is
free, so every step faulted the same pages in again: two builds and 66 steps of the 10,000-robot benchmark world
took 141,800 page faults against 21,700 with this setting, and 18 ms a step against 11. Arrays of up to 32 MB
now come from the heap (glibc's largest threshold), and freed heap goes back only once more than 256 MB of it is
free, so the process holds on to what its largest step used; its peak memory is unchanged.

Elsewhere, or when the user has set glibc's own ``MALLOC_MMAP_THRESHOLD_`` or ``MALLOC_TRIM_THRESHOLD_``, nothing
is changed.
"""

from __future__ import annotations

import ctypes
import os
import platform

M_TRIM_THRESHOLD = -1         # glibc's mallopt parameters (malloc.h)
M_MMAP_THRESHOLD = -3
MMAP_THRESHOLD = 32 << 20     # [bytes] allocations below this come from the heap (glibc's largest, 64-bit)
TRIM_THRESHOLD = 256 << 20    # [bytes] free heap above this is returned to the system
USER_SETTINGS = ("MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_")

_kept = False


def keep_freed_heap() -> bool:
    """Ask glibc to keep freed memory for reuse (see the module's docstring), once per process. True when the
    setting is in force."""
    global _kept
    if _kept:
        return True
    if platform.system() != "Linux" or platform.libc_ver()[0] != "glibc":
        return False
    if any(name in os.environ for name in USER_SETTINGS):
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    _kept = bool(mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD))
    return _kept
