"""The native backend's worker pool (bg_pool.inc): at batch < threads every
op is shared between the caller and workers that join each call while their core is free; at
batch >= threads each takes whole samples. Whatever joins, and whenever, the bytes are one
thread's."""

import os
import threading

import numpy as np
import pytest

from branchguard.engine import Engine


def _native(int_model, threads):
    from branchguard.engine import native

    if not native.available():
        pytest.skip("no C compiler for the native backend")
    return Engine(int_model, "native", threads=threads)


def _images(n, seed=0):
    return np.random.default_rng(seed).integers(0, 256, (n, 96, 160), dtype=np.uint8)


def test_many_calls_at_batch_one_equal_one_thread(int_model):
    one, two = _native(int_model, 1), _native(int_model, 2)
    images = _images(40)
    want = [one.trunk(im[None]) for im in images]
    for _ in range(5):  # back to back: the worker spins between calls and joins most
        for im, w in zip(images, want, strict=True):
            assert np.array_equal(two.trunk(im[None]), w)
    t = want[0]
    assert np.array_equal(two.branches(t), one.branches(t))


def test_the_pool_counts_its_jobs_and_what_each_worker_did(int_model):
    """native.pool_stats: every call of two threads is one job; each job the worker either
    joined, left to the caller (cold: the cores were taken) or came to late, or it never
    saw it (asleep cold) - never more than once."""
    from branchguard.engine import native

    two = _native(int_model, 2)
    images = _images(12, 5)
    two.trunk(images[:1])
    before = native.pool_stats()
    for im in images:
        two.trunk(im[None])
    after = native.pool_stats()
    d = {k: after[k] - before[k] for k in before}
    assert d["jobs"] == len(images)
    assert d["joined"] + d["cold"] + d["late"] <= d["jobs"]
    assert all(v >= 0 for v in d.values())


def test_batches_of_samples_on_the_pool_equal_one_thread(int_model):
    one, two = _native(int_model, 1), _native(int_model, 2)
    images = _images(7, 3)
    want_t = one.trunk(images)
    want_b = one.branches(want_t)
    for batch in (2, 3, 7):  # every sample taken once, by whichever thread got there first
        for _ in range(6):
            assert np.array_equal(two.trunk(images[:batch]), want_t[:batch])
    for _ in range(3):
        assert np.array_equal(two.branches(want_t), want_b)
        assert np.array_equal(two.trunk(images[:1]), want_t[:1])  # shared ops between


def test_callers_on_several_threads_at_once(int_model):
    """ctypes lets go of the GIL: a second caller while the pool is busy gets an OpenMP team,
    and every caller still gets its own bytes (an engine per caller: an engine's buffers are
    its own, one call at a time)."""
    one = _native(int_model, 1)
    images = _images(12, 1)
    want = [one.trunk(im[None]) for im in images]
    engines = [_native(int_model, 2) for _ in range(3)]
    bad = []

    def run(k):
        for _ in range(10):
            for i in range(k, len(images), 3):
                if not np.array_equal(engines[k].trunk(images[i][None]), want[i]):
                    bad.append(i)
            pair = [k, (k + 3) % len(images)]  # a batch: samples on the pool or OpenMP
            if not np.array_equal(engines[k].trunk(images[pair]), np.stack([want[i][0]
                                                                            for i in pair])):
                bad.append(pair)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert not any(t.is_alive() for t in threads), "a caller never returned"
    assert bad == []


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")
def test_a_forked_child_starts_its_own_workers(int_model):
    """The workers are threads of the parent: a child (fork after they started) must not wait
    for them."""
    one, two = _native(int_model, 2), _native(int_model, 1)
    im = _images(1, 2)
    want = two.trunk(im)
    assert np.array_equal(one.trunk(im), want)  # the parent's workers are running now
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: one byte, 1 if its calls were right, then out without cleanup
        ok = all(np.array_equal(one.trunk(im), want) for _ in range(20))
        os.write(w, b"1" if ok else b"0")
        os._exit(0)
    os.close(w)
    got = os.read(r, 1)
    os.close(r)
    _, status = os.waitpid(pid, 0)
    assert got == b"1" and os.WEXITSTATUS(status) == 0
