"""Building the native library and keeping its cache (native/__init__.py's module doc): one
file per source version, compiler and flags, compiled atomically, pruned when stale."""

from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from branchguard.errors import BranchguardError

SOURCE = Path(__file__).with_name("bg_native.c")
INCLUDES = ("bg_portable.inc", "bg_ops.inc", "bg_x512.inc", "bg_x256.inc", "bg_neon.inc",
            "bg_pool.inc")
FLAGS = ["-O3", "-std=gnu11", "-fopenmp", "-fPIC", "-shared"]


def _cache_dir() -> Path:
    d = Path(os.environ.get("BRANCHGUARD_CACHE") or Path.home() / ".cache" / "branchguard")
    try:
        d.mkdir(parents=True, exist_ok=True)
        return d
    except OSError:
        return Path(tempfile.gettempdir())


STALE_S = 7 * 86400  # a library no process has loaded for a week is removed (prune)
KEEP_NEWEST = 4  # ... and of more than this many, those unused for an hour
TMP_STALE_S = 3600  # a half-written build older than an hour is a crashed one


def compile_library(cc: str, flags: list[str], so: Path) -> None:
    tmp = so.with_name(f"{so.name}.{os.getpid()}.tmp")
    r = subprocess.run([cc, *flags, "-o", str(tmp), str(SOURCE)], capture_output=True,
                       text=True)
    if r.returncode:
        raise BranchguardError(f"the native backend did not compile with {cc}: "
                               f"{(r.stderr.strip().splitlines() or ['?'])[-1]}")
    os.replace(tmp, so)  # atomic: a concurrent build leaves one complete file


CACHED = ("bg_native-*.so", "bg_native_main-*")  # libraries; qemu runners (crossrun.py)
BUILDING = ("bg_native-*.so.*.tmp", "bg_native_main-*.tmp")  # half-written builds


def cached_libraries(cache: Path | None = None) -> list[Path]:
    """The native libraries (and cross-built runners) in the cache directory, the most
    recently used first."""
    d = cache or _cache_dir()
    found = []
    for p in (q for pattern in CACHED for q in d.glob(pattern) if not q.name.endswith(".tmp")):
        with contextlib.suppress(FileNotFoundError):
            found.append((p.stat().st_mtime, p))
    return [p for _, p in sorted(found, reverse=True)]


def prune(keep: Path | None = None, cache: Path | None = None,
          now: float | None = None) -> list[Path]:
    """Remove stale native libraries and runners (one is built per source version, compiler
    and flags, so they pile up): those no process loaded for STALE_S, and past the
    KEEP_NEWEST most recently used, those unused for an hour; plus crashed half-written
    builds. ``keep``
    (the library this process uses) always stays. Safe beside other processes: a library
    already loaded stays mapped after its file is removed (POSIX unlink), every load marks
    its file as used first, and a process that loses the race builds it again (library()).
    Returns what was removed."""
    d = cache or _cache_dir()
    now = time.time() if now is None else now
    removed = []
    others = [p for p in cached_libraries(d) if p != keep]
    room = KEEP_NEWEST - (keep is not None)  # the one in use counts among the newest
    for i, p in enumerate(others):
        try:
            idle = now - p.stat().st_mtime
        except FileNotFoundError:
            continue
        if idle > STALE_S or (i >= room and idle > 3600):
            removed.append(p)
    for p in (q for pattern in BUILDING for q in d.glob(pattern)):
        try:
            if now - p.stat().st_mtime > TMP_STALE_S:
                removed.append(p)
        except FileNotFoundError:
            pass
    for p in removed:
        with contextlib.suppress(OSError):  # gone already, or not ours to remove
            p.unlink()
    return removed


def library_file() -> tuple[str, list[str], Path]:
    """(compiler, flags, the cached library for this source and command), compiled if it
    is not there yet."""
    cc = os.environ.get("CC", "cc")
    if not shutil.which(cc):
        raise BranchguardError(f"the native backend needs a C compiler ({cc!r} not found); "
                               "install gcc or use the int8 or fast backend")
    src = SOURCE.read_bytes() + b"".join(SOURCE.with_name(n).read_bytes() for n in INCLUDES)
    tag = hashlib.sha256(src + " ".join([cc, *FLAGS]).encode()).hexdigest()[:16]
    so = _cache_dir() / f"bg_native-{tag}.so"
    if not so.exists():
        compile_library(cc, FLAGS, so)
    return cc, FLAGS, so
