import os
import subprocess
import sys

import pytest

SCRIPT = """
import resource, sys
import numpy as np
from hri.perception.memory import keep_heap
kept = keep_heap()
def frame():  # ten 3 MB temporaries alive at once (a scale space), then all freed
    blocks = [np.ones(375_000) for _ in range(10)]  # below numpy's huge-page size (4 MB)
    del blocks
for _ in range(3):
    frame()
f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range(10):
    frame()
print(kept, resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0)
"""


def _faults(env_value):
    env = {**os.environ, "HRI_KEEP_HEAP": env_value}
    out = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, check=True).stdout
    kept, faults = out.split()
    return kept == "True", int(faults)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt")
def test_kept_heap_reuses_freed_blocks_without_page_faults():
    """With `keep_heap`, ten freed 3 MB blocks are reused without touching new pages; with
    HRI_KEEP_HEAP=off glibc gives them back and faults them in again each time (732 pages a block)."""
    kept, faults = _faults("")
    if not kept:
        pytest.skip("not glibc")
    assert faults < 200
    kept_off, faults_off = _faults("off")
    assert not kept_off and faults_off > 10 * 10 * 700
