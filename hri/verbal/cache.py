"""On-disk cache of derived data that is slow to recompute and deterministic in its inputs
(generated command sets, the speech language model, transcripts of synthetic speech).

Use `cached(kind, inputs, compute)`: the JSON value ``compute()`` returns, stored under a key that
is the sha256 of ``kind`` and ``inputs``. ``inputs`` (a JSON-serialisable dict) must name
*everything* the value depends on: parameters, library versions, and `file_digest` of the source
and data files that produce it, so an edited generator, vocabulary or model file is a new key and
stale entries are never read. Values are JSON only (read back with `json`, never unpickled), and
a freshly computed value goes through the same JSON round trip, so a cold and a warm cache give
identical values.

Where: ``$HRI_CACHE_DIR``, else ``.cache/`` at the repository root (git-ignored); ``HRI_CACHE_DIR=off``
turns caching off. Entries are written atomically (temporary file + rename), so workers of one
run may fill the cache concurrently. Deleting the directory is always safe.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

REPO_ROOT = Path(__file__).resolve().parents[2]


def directory() -> Path | None:
    """The cache directory, or None when ``HRI_CACHE_DIR=off``."""
    env = os.environ.get("HRI_CACHE_DIR", "")
    if env.lower() == "off":
        return None
    return Path(env) if env else REPO_ROOT / ".cache"


def file_digest(*paths: str | Path) -> str:
    """sha256 over the bytes of the files (a directory: every file below it, sorted by path),
    each with its name relative to the path given."""
    h = hashlib.sha256()
    for p in map(Path, paths):
        files = sorted(f for f in p.rglob("*") if f.is_file()) if p.is_dir() else [p]
        for f in files:
            h.update(str(f.relative_to(p) if p.is_dir() else f.name).encode() + b"\0")
            h.update(hashlib.sha256(f.read_bytes()).digest())
    return h.hexdigest()


def python_identity() -> dict:
    """Interpreter and numpy versions, for ``inputs`` of values computed with numpy's generators."""
    import numpy

    return {"python": sys.version.split()[0], "numpy": numpy.__version__}


def key(kind: str, inputs: dict) -> str:
    """The sha256 (hex) naming the entry of ``kind`` with ``inputs``."""
    return hashlib.sha256(json.dumps({"kind": kind, "inputs": inputs}, sort_keys=True).encode()).hexdigest()


def cached(kind: str, inputs: dict, compute: Callable[[], Any]) -> Any:
    """``compute()`` (a JSON-serialisable value) for ``inputs``, from the cache when present.

    kind: a short name, also the entry's subdirectory (e.g. "verbal-test-sets"). inputs: see the
    module docstring. An unreadable or mismatching entry is recomputed and replaced.
    """
    root = directory()
    if root is None:
        return json.loads(json.dumps(compute()))
    path = root / kind / f"{key(kind, inputs)}.json"
    try:
        entry = json.loads(path.read_text())
        if entry.get("kind") == kind and entry.get("inputs") == json.loads(json.dumps(inputs)):
            return entry["value"]
    except (OSError, ValueError, KeyError, AttributeError):
        pass
    value = json.loads(json.dumps(compute()))
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=".json")
    try:
        with os.fdopen(fd, "w") as f:
            json.dump({"kind": kind, "inputs": inputs, "value": value}, f)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return value
