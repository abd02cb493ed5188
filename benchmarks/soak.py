"""Soak: many verified frames through a real fog, with reconnects and a fog restart.

    python benchmarks/soak.py --frames 1000000 --edges 4 --json runs/soak.json
    python benchmarks/soak.py --frames 10000 --edges 2          # the size tests/ runs

A fog process (`branchguard fog serve`, the default backend) and one edge process holding
``--edges`` edges (one thread each, real TCP on loopback) that verify **every** branch of
every frame (K = N), so a single wrong byte anywhere is a mismatch. Each edge closes and
reconnects every ``--reconnect-every`` frames; the fog is stopped (SIGTERM) and started
again on the same port when half the frames are done, and the edges fly through it on their
fallback and reconnect by themselves. Every ``--sample-every`` frames both processes' RSS
and open file descriptors are read from /proc.

Report: frames, false alarms (a mismatch or an alarm against an honest fog: must be 0),
frames without a fog reply (the restart; none otherwise), RSS growth per 10^5 frames after
warm-up (least squares over the samples past the first 20 %, fog and edge, each side of the
restart for the fog), fd counts at the first and last sample, frames/s, and the 50th, 99th
and 99.9th percentile e2e latency. The model is the tests' tiny split model (a few hundred
weights, so the run measures the system, not the network): ``--model`` takes another.
Exit status 1 on a false alarm or on growth over the limits (1 MB per 10^5 frames, fds).
The fog's logs go to a temporary directory, removed after a passing run and named after a
failing one.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import shutil
import sys
import tempfile
import threading
import time

import numpy as np

JUDGE_FROM = 200_000  # frames from which RSS and fd growth are held to the limits


def _proc_stats(pid: int) -> tuple[float, int]:
    """(RSS MiB, open fds) of a process, from /proc."""
    rss = 0.0
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                rss = int(line.split()[1]) / 1024
    return rss, len(os.listdir(f"/proc/{pid}/fd"))


def _edges(model_path, port_file, n_edges, frames, reconnect_every, conn, progress) -> None:
    """The edge process: n_edges threads, frames split between them."""
    from threadpoolctl import threadpool_limits

    from branchguard.engine import load_model
    from branchguard.runtime.edge import EdgeConfig, EdgeRuntime

    threadpool_limits(1)
    qm = load_model(model_path)
    images = np.random.default_rng(0).integers(0, 256, (64, 96, 160), dtype=np.uint8)
    results = [None] * n_edges

    def port() -> int:
        with open(port_file) as f:
            return int(f.read())

    def connect(edge, seconds: float = 60.0) -> None:
        """A fog that is (re)starting refuses connections for a moment: retry, bounded."""
        deadline = time.monotonic() + seconds
        while True:
            try:
                edge.connect()
                return
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.1)

    def fly(k: int) -> None:
        mine = frames // n_edges + (k < frames % n_edges)
        cfg = EdgeConfig("127.0.0.1", port(), verify=qm.num_branches, deadline_ms=2000,
                         backoff_s=(0.01, 0.2), backend="fast")
        edge = EdgeRuntime(qm, cfg)
        connect(edge)
        # preallocated: a list of 10^6 floats would itself grow the edge's RSS by ~3 MB per
        # 10^5 frames, as much as a leak the soak is there to find
        e2e = np.zeros(mine, np.float64)
        alarms, mismatches, no_fog, reconnects = 0, 0, 0, 0
        for i in range(mine):
            if i and i % reconnect_every == 0:
                edge.close()
                connect(edge)
                reconnects += 1
            r = edge.step(images[(k * 7 + i) % len(images)])
            mismatches += r.match is False
            alarms += r.state == "ALARM"
            no_fog += r.source != "fog"
            e2e[i] = r.ms.get("e2e", 0.0)
            progress[k] = i + 1
        edge.close()
        results[k] = {"frames": mine, "mismatches": mismatches, "alarms": alarms,
                      "no_fog": no_fog, "reconnects": reconnects,
                      "link_reconnects": edge.stats.reconnects, "e2e": e2e}

    threads = [threading.Thread(target=fly, args=(k,)) for k in range(n_edges)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    conn.send(results)


def _parse() -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=1_000_000)
    ap.add_argument("--edges", type=int, default=4)
    ap.add_argument("--reconnect-every", type=int, default=20_000)
    ap.add_argument("--sample-every", type=int, default=10_000)
    ap.add_argument("--model", default=None, help="a .bgm (default: the tiny split model)")
    ap.add_argument("--no-restart", action="store_true", help="keep one fog the whole run")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    if args.frames < 100 or args.edges < 1 or args.reconnect_every < 1:
        sys.exit("error: need --frames >= 100, --edges >= 1, --reconnect-every >= 1")
    return args


def _model(path: str | None, work: str) -> str:
    if path is not None:
        return path
    from branchguard.engine.fileformat import save_model
    from branchguard.engine.golden import tiny_split_model

    path = os.path.join(work, "tiny.bgm")
    save_model(tiny_split_model(2, 0), path)
    return path


def _sample(fog_pid: int, edges_pid: int, done: int, t: float, restarted) -> dict | None:
    """RSS and open fds of both processes now (None while one is exiting: a zombie has no
    VmRSS)."""
    try:
        f_rss, f_fd = _proc_stats(fog_pid)
        e_rss, e_fd = _proc_stats(edges_pid)
    except (FileNotFoundError, ProcessLookupError):
        return None
    if not (f_rss and e_rss):
        return None
    return {"frames": done, "t": round(t, 2), "fog_rss_mb": f_rss, "fog_fds": f_fd,
            "edge_rss_mb": e_rss, "edge_fds": e_fd, "fog": 0 if restarted is None else 1}


def _run(args, model: str, work: str):
    """The soak itself: (the edges' results, samples, the frame the fog restarted at, s)."""
    from tqdm import tqdm

    from branchguard.sim.launch import fog_process

    port_file = os.path.join(work, "port")
    fog = fog_process(model, work, "--threads", "1")
    with open(port_file, "w") as f:
        f.write(str(fog.port))
    progress = mp.Array("l", args.edges)
    parent, child = mp.Pipe()
    edges = mp.Process(target=_edges, args=(model, port_file, args.edges, args.frames,
                                            args.reconnect_every, child, progress))
    t0 = time.time()
    edges.start()
    samples, restarted, next_sample, results = [], None, 0, None
    bar = tqdm(total=args.frames, unit="frame", desc="soak", mininterval=5, file=sys.stderr)
    try:
        while edges.is_alive():
            # read the edges' results as soon as they come: a result larger than the pipe's
            # buffer (10^6 latencies are 8 MB) blocks the edges' process in send() until read
            if results is None and parent.poll():
                results = parent.recv()
            done = sum(progress[:])
            bar.update(done - bar.n)
            if done >= next_sample:
                sample = _sample(fog.proc.pid, edges.pid, done, time.time() - t0, restarted)
                if sample is not None:
                    samples.append(sample)
                next_sample += args.sample_every
            if not args.no_restart and restarted is None and done >= args.frames // 2:
                fog.stop()  # SIGTERM: CLOSE to every edge, then gone
                fog = fog_process(model, work, "--threads", "1", port=fog.port)
                with open(port_file, "w") as f:
                    f.write(str(fog.port))
                restarted = done
            time.sleep(0.05)
        edges.join()
        bar.update(sum(progress[:]) - bar.n)
        bar.close()
        if results is None:
            results = parent.recv() if parent.poll(5) else None
    finally:
        fog.stop()
        if edges.is_alive():
            edges.kill()
    return results, samples, restarted, time.time() - t0


def _growth(samples: list[dict], total: int, restarted, key: str,
            which: int | None = None) -> float | None:
    """MB per 10^5 frames past the first 20 % of the process's life (least squares)."""
    lo, hi = 0, total
    if which == 0 and restarted is not None:
        hi = restarted
    if which == 1:
        lo = restarted or 0
    pts = [s for s in samples if s["frames"] >= lo + 0.2 * (hi - lo)
           and (which is None or s["fog"] == which)]
    if len(pts) < 3:
        return None
    x = np.array([p["frames"] for p in pts]) / 1e5
    return float(np.polyfit(x, [p[key] for p in pts], 1)[0])


def _report(results: list[dict], samples: list[dict], restarted, seconds: float,
            n_edges: int) -> dict:
    e2e = np.concatenate([r["e2e"] for r in results])
    total = sum(r["frames"] for r in results)
    return {
        "frames": total, "edges": n_edges, "seconds": round(seconds, 1),
        "frames_per_s": round(total / seconds, 1),
        # the fog is honest: every mismatch is a false alarm (and every ALARM frame follows one)
        "false_alarms": sum(r["mismatches"] for r in results),
        "alarm_frames": sum(r["alarms"] for r in results),
        "frames_without_fog": sum(r["no_fog"] for r in results),
        "reconnects": sum(r["reconnects"] + r["link_reconnects"] for r in results),
        "fog_restarted_at": restarted,
        "e2e_ms": {q: round(float(np.percentile(e2e, p)), 3)
                   for q, p in (("p50", 50), ("p99", 99), ("p99.9", 99.9))},
        "rss_growth_mb_per_1e5": {
            "edge": _growth(samples, total, restarted, "edge_rss_mb"),
            "fog (first)": _growth(samples, total, restarted, "fog_rss_mb", 0),
            "fog (after the restart)": _growth(samples, total, restarted, "fog_rss_mb", 1)},
        "fds": {k: [samples[0][k], samples[-1][k]] if samples else None
                for k in ("edge_fds", "fog_fds")},
        "samples": samples,
    }


def main() -> None:
    args = _parse()
    work = tempfile.mkdtemp(prefix="bg-soak-")
    model = _model(args.model, work)
    results, samples, restarted, seconds = _run(args, model, work)
    if not results or any(r is None for r in results):
        sys.exit("error: an edge thread did not finish (see the fog log in " + work + ")")
    out = _report(results, samples, restarted, seconds, args.edges)
    print(json.dumps({k: v for k, v in out.items() if k != "samples"}, indent=1))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)
    # growth is judged on runs long enough for warm-up to be over (a 10^4-frame run's RSS
    # still climbs with first-time allocations)
    judged = out["frames"] >= JUDGE_FROM
    grew = [v for v in out["rss_growth_mb_per_1e5"].values() if v is not None and v > 1.0]
    fds = out["fds"]["edge_fds"]
    fds_grew = bool(fds) and fds[1] > fds[0] + 2
    out["growth_judged"] = judged
    if not judged:
        print(f"(growth not judged: fewer than {JUDGE_FROM:,} frames)")
    failed = bool(out["false_alarms"] or (judged and (grew or fds_grew)))
    if failed:
        print(f"the fog's logs and event files are kept in {work}")
    else:  # a passing run leaves nothing behind in the temporary directory
        shutil.rmtree(work, ignore_errors=True)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
