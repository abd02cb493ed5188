"""The native backend's cache directory: stale libraries go, the ones in use stay."""

import os
import time

import pytest

from branchguard.engine import native

pytestmark = pytest.mark.skipif(not native.available(), reason="no C compiler")


def _file(d, name, age_s, now):
    p = d / name
    p.write_bytes(b"x")
    os.utime(p, (now - age_s, now - age_s))
    return p


def test_prune_removes_stale_and_surplus_libraries_but_never_the_one_in_use(tmp_path):
    now = time.time()
    day = 86400
    in_use = _file(tmp_path, "bg_native-inuse.so", 30 * day, now)  # old, but this process's
    fresh = [_file(tmp_path, f"bg_native-fresh{i}.so", 60 * i, now) for i in range(3)]
    week_old = _file(tmp_path, "bg_native-old.so", 8 * day, now)
    surplus = _file(tmp_path, "bg_native-surplus.so", 2 * 3600, now)  # 5th newest, 2 h idle
    runner = _file(tmp_path, "bg_native_main-aarch64-old", 9 * day, now)
    crashed = _file(tmp_path, "bg_native-x.so.123.tmp", 2 * 3600, now)
    building = _file(tmp_path, "bg_native-y.so.456.tmp", 10, now)  # another process, now
    other = _file(tmp_path, "backend-choice.json", 30 * day, now)
    removed = set(native.prune(keep=in_use, cache=tmp_path, now=now))
    assert removed == {week_old, runner, crashed, surplus}
    for p in (in_use, *fresh, building, other):
        assert p.exists(), p.name
    for p in removed:
        assert not p.exists(), p.name
    assert native.prune(keep=in_use, cache=tmp_path, now=now) == []  # idempotent


def test_loading_marks_the_library_used_so_that_no_other_process_prunes_it():
    native.library()
    path = native.library_path()
    assert path.name.startswith("bg_native-") and path in native.cached_libraries(path.parent)
    week_ago = time.time() - 8 * 86400
    os.utime(path, (week_ago, week_ago))
    prev, lib = native.isa(), native.loader._LIB.pop("lib")
    try:
        native.library()  # loads (the same file) again, as a new process would
    finally:
        native.loader._LIB["lib"] = lib
        native.set_isa(prev)
    assert time.time() - path.stat().st_mtime < 600
    assert path not in native.prune(cache=path.parent)  # in use: not stale
