"""The on-disk cache of derived data (`hri.verbal.cache`)."""

import json

import pytest

from hri.verbal import cache


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("HRI_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path / "cache"


def test_a_value_is_computed_once_and_read_back_identically(cache_dir):
    calls = []

    def compute():
        calls.append(1)
        return {"t": (1, 2.5), "s": "x"}

    cold = cache.cached("kind", {"n": 3}, compute)
    warm = cache.cached("kind", {"n": 3}, compute)
    assert cold == warm == {"t": [1, 2.5], "s": "x"}  # the cold value went through JSON too
    assert len(calls) == 1
    assert len(list((cache_dir / "kind").glob("*.json"))) == 1
    cache.cached("kind", {"n": 4}, compute)  # another input is another entry
    assert len(calls) == 2


def test_a_corrupt_entry_is_recomputed(cache_dir):
    cache.cached("kind", {"n": 1}, lambda: 1)
    (entry,) = (cache_dir / "kind").glob("*.json")
    entry.write_text("{not json")
    assert cache.cached("kind", {"n": 1}, lambda: 2) == 2
    assert json.loads(entry.read_text())["value"] == 2


def test_off_computes_every_time_and_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.setenv("HRI_CACHE_DIR", "off")
    monkeypatch.chdir(tmp_path)
    values = iter([1, 2])
    assert cache.cached("kind", {}, lambda: next(values)) == 1
    assert cache.cached("kind", {}, lambda: next(values)) == 2
    assert cache.directory() is None


def test_file_digest_follows_the_bytes(tmp_path):
    (tmp_path / "d").mkdir()
    f = tmp_path / "d" / "a.txt"
    f.write_text("one")
    before, before_dir = cache.file_digest(f), cache.file_digest(tmp_path / "d")
    f.write_text("two")
    assert cache.file_digest(f) != before and cache.file_digest(tmp_path / "d") != before_dir
    f.write_text("one")
    assert cache.file_digest(f) == before and cache.file_digest(tmp_path / "d") == before_dir
