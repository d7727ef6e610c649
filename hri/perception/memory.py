"""The process's heap kept mapped between frames (issue 19, item 1): `keep_heap`, which
`hri.perception.detector.ObjectDetector` calls once per process.

By default glibc maps each allocation above its mmap threshold (128 KB, raised to the largest
block freed so far) on its own and unmaps it when freed, and gives the top of the heap back to the
system once more than its trim threshold (twice that) is free. A frame's detection allocates and
frees far more each time: SIFT's scale space of a 640x480 frame (float images at twice its size),
the frame's descriptors (836 KB for 1633 SIFT keypoints). Every frame then page-faults its scale
space in afresh, and every unmap of a multi-threaded process waits for the other cores to flush
their TLBs. Measured on the benchmark's frames (`python -m hri.perception.benchmark`'s scenes,
load average 12-16 on the 2 cores, 2026-12-18): SIFT's ``detectAndCompute`` on the 6-face frame
6024 page faults and 141 ms of CPU a call by default, 1 fault and 104 ms with the heap kept; the
whole 6-in-6 detection 194 -> 156 ms CPU; freeing the 1-face frame's descriptors 14 ms of wall
time (the unmap) against 0.005 ms. The benchmark, two rounds of each interleaved: 6-in-6 total
1062-1107 -> 719-775 ms wall, 199-212 -> 152-154 ms CPU; 1-in-1 816-912 -> 481-564 ms wall. Its
total / features rises (6 in 6: 1.26-1.32 -> 1.34-1.35; HRI_KEEP_HEAP=off 1.28, 1.28): the
feature stage gains more than the kNN search, which does not page-fault. The same arrays either
way: only where freed memory goes changes. Validation, every figure of summary.json the same
(rotation seed 1 with the hard textures' limits, 422 keys; seed 2 without, 357; multi_object
seed 1, 65), median CPU per rotation frame at seeds 1 / 2: sift 96.8 / 104.7 -> 57.9 / 55.4 ms,
asift 110 / 116 -> 71 / 68, kaze 201 / 214 -> 130 / 131, but sift_depth 26.0 / 25.9 -> 29.3 / 31.8
(not examined); runs 30-45 min apart on the shared machine.

The cost: freed memory stays with the process for its next allocations (its peak heap, plus at
most `TRIM_THRESHOLD_BYTES` free at the top) instead of going back to the system.
``HRI_KEEP_HEAP=off`` leaves glibc's defaults (to measure the difference).
"""

from __future__ import annotations

import ctypes
import functools
import os
import sys

_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3  # glibc's mallopt parameters (malloc.h)
MMAP_THRESHOLD_BYTES = 32 * 1024 * 1024  # glibc's largest on 64-bit (HEAP_MAX_SIZE / 2): bigger blocks are mapped
TRIM_THRESHOLD_BYTES = 256 * 1024 * 1024  # free heap top kept before any is given back (not tuned: above a frame's churn)

@functools.cache
def keep_heap() -> bool:
    """Once per process, glibc's mmap threshold to `MMAP_THRESHOLD_BYTES` and its trim threshold
    to `TRIM_THRESHOLD_BYTES` (module docstring). Returns whether they are set: False with
    ``HRI_KEEP_HEAP=off``, off Linux or with another C library (nothing is changed then)."""
    return os.environ.get("HRI_KEEP_HEAP", "").lower() != "off" and _mallopt()


def _mallopt() -> bool:
    if not sys.platform.startswith("linux"):
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):  # not glibc (musl has no mallopt)
        return False
    mallopt.argtypes, mallopt.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    return bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES)) and bool(mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES))
