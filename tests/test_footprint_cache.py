"""Footprint tables stored on disk: the same tables as computed, rebuilt from a bad file, keyed by their inputs."""

from __future__ import annotations

import pickle

from fleetpark_cosim.config import load_config
from fleetpark_cosim.context import build_context
from fleetpark_cosim.footprint_cache import FOLDER, cache_key, cached
from fleetpark_cosim.paths import DEFAULT_CONFIG


def test_a_value_is_built_once_and_read_back(tmp_path):
    calls = []

    def build():
        calls.append(1)
        return {"bits": [1 << 100, 3]}

    assert cached(tmp_path, "t", "k", build) == {"bits": [1 << 100, 3]}
    assert cached(tmp_path, "t", "k", build) == {"bits": [1 << 100, 3]}
    assert len(calls) == 1
    assert [p.name for p in (tmp_path / FOLDER).iterdir()] == ["t-k.pickle"]  # no temporary file left


def test_an_unreadable_file_is_computed_again_and_replaced(tmp_path):
    (tmp_path / FOLDER).mkdir()
    (tmp_path / FOLDER / "t-k.pickle").write_bytes(b"not a pickle")
    assert cached(tmp_path, "t", "k", lambda: 7) == 7
    assert pickle.loads((tmp_path / FOLDER / "t-k.pickle").read_bytes()) == 7


def test_the_key_depends_on_every_part():
    assert cache_key("a", "b") != cache_key("a", "c") != cache_key("ab") != cache_key("a", "b", "")
    assert cache_key("a", "b") == cache_key("a", "b")


def test_a_context_from_the_cache_has_the_tables_of_one_computed(tmp_path):
    cfg = load_config(DEFAULT_CONFIG).with_overrides(maneuvers={"cache_dir": str(tmp_path)})
    computed = build_context(cfg)           # computes and stores the tables
    assert sorted(p.name.split("-")[0] for p in (tmp_path / FOLDER).iterdir()) == ["lanes", "maneuvers"]
    loaded = build_context(cfg)             # reads them
    for lane, table in computed.paths.items():
        assert loaded.paths[lane]._bodies == table._bodies
        assert loaded.paths[lane]._levels == table._levels
    assert computed.maneuvers._cache.keys() == loaded.maneuvers._cache.keys()
    for key, (poses, fps) in computed.maneuvers._cache.items():
        other_poses, other = loaded.maneuvers._cache[key]
        assert (other_poses == poses).all() and other_poses.dtype == poses.dtype
        assert other.body == fps.body and other.remaining == fps.remaining


def test_only_the_files_used_last_are_kept(tmp_path, monkeypatch):
    import os

    import fleetpark_cosim.footprint_cache as fc

    for i, key in enumerate("abc"):
        cached(tmp_path, "t", key, lambda: key)
        os.utime(tmp_path / FOLDER / f"t-{key}.pickle", (i, i))   # a, b, c: used in this order
    monkeypatch.setattr(fc, "KEEP", 2)
    assert cached(tmp_path, "t", "a", lambda: "not read") == "a"     # a read again: now the newest
    cached(tmp_path, "t", "d", lambda: "d")                           # a fourth: b and c the oldest
    assert sorted(p.name for p in (tmp_path / FOLDER).iterdir()) == ["t-a.pickle", "t-d.pickle"]
