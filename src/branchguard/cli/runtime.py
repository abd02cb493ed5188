"""`branchguard fog serve` and `branchguard edge run`."""

from __future__ import annotations

import json
import logging
import math
import os
import signal
import sys
import time

import typer

from branchguard.cli import options
from branchguard.cli.common import (
    check_folder,
    check_payload,
    check_threads,
    event_writer,
    on_ready,
    parse_hostport,
    resolve_host,
)
from branchguard.engine import backends
from branchguard.errors import BranchguardError

BACKEND_HELP = backends.help_text()

fog_app = typer.Typer(no_args_is_help=True)
edge_app = typer.Typer(no_args_is_help=True)


def _fog_hook(qm, malicious, from_frame, to_frame, set_, switch=False):
    if not malicious:
        if switch:
            raise BranchguardError("--attack-switch needs --malicious MODE")
        return None
    from branchguard.attacks.transforms import MaliciousFog, attack_config

    return MaliciousFog(attack_config(malicious, from_frame, to_frame, set_, switch), qm)


@fog_app.command("serve")
def fog_serve(
    model: str = typer.Option(..., help="Integer model file (.bgm)."),
    host: str = typer.Option("127.0.0.1", help="Address to listen on."),
    port: int = typer.Option(5005, help="TCP port (0: any free port)."),
    key_file: str | None = typer.Option(None, help="Pre-shared key: authenticated mode only."),
    backend: str | None = typer.Option(None, help=BACKEND_HELP + " With --device cuda: "
                                                  "the GPU backend."),
    device: str = typer.Option("cpu", help="cpu, or cuda / cuda:N: the torch backend on a "
                                           "GPU (--pool ray: one GPU per replica)."),
    max_batch: int = typer.Option(16, help="Most trunk tensors computed in one batch."),
    budget_ms: float = typer.Option(200.0, help="A frame the fog cannot answer within this "
                                                "many ms of its arrival is declined (server "
                                                "busy); keep it below the edges' "
                                                "--deadline-ms by the link's round trip."),
    max_sessions: int = typer.Option(512, help="Sessions served at once; more edges are "
                                              "refused as busy."),
    max_payload: int = options.MAX_PAYLOAD,
    port_file: str | None = typer.Option(None, help="Write the bound port here once listening."),
    threads: int = options.ENGINE_THREADS,
    events: str | None = typer.Option(None, help="Append one JSON line per event here "
                                                 "(listening, accepted, refused, closed, "
                                                 "stopped)."),
    metrics_port: int | None = typer.Option(None, help="Serve Prometheus metrics on this port "
                                                       "(0: any free one; docs/fleet.md)."),
    metrics_host: str = typer.Option("127.0.0.1", help="Address of the metrics endpoint."),
    pool: str = typer.Option("local", help="Where branches are computed: local (this "
                                           "process) or ray (Ray Serve replicas; needs the "
                                           "fleet extra)."),
    replicas: int = typer.Option(1, help="--pool ray: replicas of the model."),
    ray_address: str | None = typer.Option(None, help="--pool ray: join this Ray cluster "
                                                      "(default: start a local one)."),
    malicious: str | None = typer.Option(None, help="Fault injection: act as a compromised "
                                                    "fog with this attack mode, e.g. "
                                                    "tamper-one (docs/security.md)."),
    from_frame: int = typer.Option(1, help="--malicious: first attacked frame (TRUNK seq)."),
    to_frame: int | None = typer.Option(None, help="--malicious: first frame after the attack "
                                                   "(default: never stops)."),
    set_: list[str] = typer.Option([], "--set", help="--malicious: attack parameter KEY=VALUE "
                                                     "(repeatable), e.g. magnitude=flip."),
    attack_switch: bool = typer.Option(False, help="--malicious: attack only between SIGUSR1 "
                                                   "and SIGUSR2 (the frame window is "
                                                   "ignored; an 'attack' event each time)."),
    transport: str = options.TRANSPORT,
    cost_scale: float = typer.Option(1.0, help="Fault injection: multiply the start-up cost "
                                               "measurement by this (the fog must heal from "
                                               "a wrong estimate; docs/runtime.md)."),
) -> None:
    """Serve all branches to edges over TCP (SIGINT/SIGTERM stop it cleanly)."""
    import asyncio

    from branchguard.engine import load_model
    from branchguard.protocol.crypto import load_key
    from branchguard.runtime.fog import FogConfig, FogServer
    from branchguard.runtime.transport import listen

    _check_fog_options(port, max_batch, max_sessions, budget_ms, cost_scale, backend,
                       max_payload, threads, transport, pool, replicas, metrics_port)
    check_folder(port_file, "--port-file")
    check_folder(events, "--events")
    qm = load_model(model)
    qm.check_split()
    key = load_key(key_file) if key_file else None
    hook = _fog_hook(qm, malicious, from_frame, to_frame, set_, attack_switch)
    _check_fog_device(device, backend, pool)
    sock = listen(host, port)
    metrics, bound_metrics = _fog_metrics(metrics_port, metrics_host)
    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(name)s: %(message)s")
    backend = _fog_backend(qm, backend, device, threads)   # the one place it is decided
    cfg = FogConfig(backend, key, max_batch, max_payload, budget_ms, max_sessions, threads,
                    transport, device, cost_scale)
    compute_pool = _compute_pool(pool, model, qm, replicas, backend, threads, ray_address,
                                 device)
    server = FogServer(qm, cfg, hook, event_writer(events), pool=compute_pool, metrics=metrics)
    server.metrics_port = bound_metrics
    try:
        asyncio.run(server.serve(sock, on_ready(port_file)))
    finally:
        server.close()


def _compute_pool(pool, model, qm, replicas, backend, threads, ray_address, device):
    """None (the fog computes in its own process) or the Ray Serve pool of --pool ray."""
    if pool != "ray":
        return None
    from branchguard.fleet.ray_pool import RayPool

    return RayPool(os.path.abspath(model), qm.fingerprint, replicas, backend, threads,
                   ray_address, device=device)


def _check_fog_options(port, max_batch, max_sessions, budget_ms, cost_scale, backend,
                       max_payload, threads, transport, pool, replicas, metrics_port) -> None:
    """`fog serve`'s numbers and choices, each one line naming the option (exit 2)."""
    if not 0 <= port < 65536:
        raise BranchguardError(f"--port must be 0..65535, got {port}")
    if max_batch < 1:
        raise BranchguardError(f"--max-batch must be at least 1, got {max_batch}")
    if max_sessions < 1:
        raise BranchguardError(f"--max-sessions must be at least 1, got {max_sessions}")
    if not (math.isfinite(budget_ms) and budget_ms > 0):
        raise BranchguardError(f"--budget-ms must be a positive number, got {budget_ms}")
    if not (math.isfinite(cost_scale) and cost_scale > 0):
        raise BranchguardError(f"--cost-scale must be a positive number, got {cost_scale}")
    if backend is not None:
        backends.get(backend)                     # one line naming the choices
    check_payload(max_payload)
    check_threads(threads)
    if transport not in ("tcp", "cpx"):
        raise BranchguardError(f"--transport must be tcp or cpx, got {transport!r}")
    if pool not in ("local", "ray"):
        raise BranchguardError(f"--pool must be local or ray, got {pool!r}")
    if replicas < 1:
        raise BranchguardError(f"--replicas must be at least 1, got {replicas}")
    if metrics_port is not None and not 0 <= metrics_port < 65536:
        raise BranchguardError(f"--metrics-port must be 0..65535, got {metrics_port}")


def _check_fog_device(device: str, backend: str | None, pool: str) -> None:
    from branchguard.engine.torch_backend import check_device, check_device_name

    check_device_name(device)
    if device != "cpu":
        if backend is not None and not backends.runs_on(backend, device):
            raise BranchguardError(f"--device {device}: only the {backends.gpu_backend()} "
                                   f"backend runs on a GPU, not {backend}")
        if pool == "local":  # a ray pool's GPUs are on its nodes, checked by RayPool
            check_device(device)


def _fog_backend(qm, backend: str | None, device: str, threads: int) -> str:
    """The user's --backend; torch on a GPU; else the fastest exact CPU backend, measured
    on this model here (engine/choose.py, which says why)."""
    if backend is not None:
        return backend
    from branchguard.engine import choose

    if device != "cpu":
        return backends.gpu_backend()

    choice = choose.choose(qm, threads)
    logging.getLogger("branchguard.fog").info("%s", choice.why)
    return choice.backend


def _fog_metrics(metrics_port: int | None, host: str):
    """(FogMetrics, bound port) serving on host:port, or (None, None) without --metrics-port."""
    if metrics_port is None:
        return None, None
    from branchguard.runtime.metrics import FogMetrics

    metrics = FogMetrics()
    try:
        return metrics, metrics.serve(host, metrics_port)
    except OSError as exc:
        raise BranchguardError(f"cannot serve metrics on {host}:{metrics_port}: "
                               f"{exc.strerror or exc}") from None


def _edge_frames(edge, src, report, recorder, fps: float, jsonl: bool) -> dict:
    """Every frame of ``src`` through the edge (paced at ``fps`` when given), each record to
    the report (and the recording, and stdout with --jsonl); SIGTERM or Ctrl-C end the run
    as after its last frame. The run's summary, with the report closed."""
    previous = signal.signal(signal.SIGTERM, _raise_stop)
    t0 = next_frame = time.perf_counter()
    try:
        for image, truth in src:
            if fps:  # a camera: the next frame exists only 1/fps after the last one
                time.sleep(max(0.0, next_frame - time.perf_counter()))
                next_frame = max(next_frame + 1 / fps, time.perf_counter() - 1 / fps)
            rec = report.add(edge.step(image, truth))
            if recorder is not None:
                recorder.frame(image, {"t_capture": rec["t"], "trust": rec["state"],
                                       "source": rec["source"], "pose": rec["pose"],
                                       "truth": rec["truth"], "error": rec["error"]})
            if jsonl:
                print(json.dumps(rec), flush=True)
    except (_Stop, KeyboardInterrupt):
        print(f"stopped after {report.frames} frames", file=sys.stderr)
    finally:
        signal.signal(signal.SIGTERM, previous)
        edge.close()
        if recorder is not None:
            recorder.close()
        summary = report.summary(edge.stats, time.perf_counter() - t0)
        report.close(summary)
    return summary


class _Stop(Exception):
    """SIGTERM: end the run as after its last frame (report written)."""


def _raise_stop(signum, frame):
    raise _Stop


def _check_edge_numbers(frames: int, seed: int, fps: float, max_payload: int,
                        threads: int) -> None:
    if frames < 1:
        raise BranchguardError(f"--frames must be at least 1, got {frames}")
    if seed < 0:
        raise BranchguardError(f"--seed must be 0 or more, got {seed}")
    if not (math.isfinite(fps) and fps >= 0):
        raise BranchguardError(f"--fps must be 0 or a positive number, got {fps}")
    check_payload(max_payload)
    check_threads(threads)


def _first_connect(edge, report, fog: str, on_alarm: str) -> None:
    """Connect before the first frame; a fog that is down or busy is flown through on the
    reaction (the edge reconnects by itself), a refusal that will not pass ends the run."""
    from branchguard.runtime.edge import FogRefused

    try:
        edge.connect()
    except FogRefused as exc:
        if not exc.transient:
            report.close(report.summary(edge.stats, 0.0))
            raise
        print(f"{exc}; starting on the {on_alarm}", file=sys.stderr)
    except OSError as exc:
        print(f"fog not reachable at {fog} ({exc}); starting on the {on_alarm}", file=sys.stderr)


@edge_app.command("run")
def edge_run(
    model: str = typer.Option(..., help="Integer model file (.bgm), the same as the fog's."),
    fog: str = typer.Option("127.0.0.1:5005", help="Fog address HOST:PORT."),
    source: str = typer.Option("synth", help="synth (rendered follow-me sequence in the first "
                                             "world), lab (held-out people in the held-out "
                                             "lab through the AI-deck camera model, as the "
                                             "models' test set) or a dataset file."),
    frames: int = typer.Option(300, help="Frames to process."),
    loop: bool = typer.Option(False, help="Replay the dataset from its start when it ends "
                                          "(long runs)."),
    fps: float = typer.Option(0.0, help="Frames per second, as a camera delivers them (0: "
                                        "each frame as soon as the last one is done)."),
    verify: int = options.VERIFY,
    deadline_ms: float = options.DEADLINE_MS,
    on_alarm: str = options.ON_ALARM,
    recovery_frames: int = options.RECOVERY_FRAMES,
    key_file: str | None = typer.Option(None, help="Pre-shared key: authenticated mode."),
    seed: int = typer.Option(0, help="Seed of the synthetic sequence."),
    json_out: str | None = typer.Option(None, "--json", help="Write every frame record and the "
                                                             "summary here (streamed)."),
    jsonl: bool = typer.Option(False, help="Print one JSON line per frame on stdout."),
    backend: str | None = typer.Option(None, help=BACKEND_HELP),
    threads: int = options.ENGINE_THREADS,
    max_payload: int = options.MAX_PAYLOAD,
    transport: str = options.TRANSPORT,
    record: str | None = typer.Option(None, help="Also write an MCAP recording here (camera, "
                                                 "poses, trust; the record extra)."),
) -> None:
    """Run the edge: verify the fog on random branches, fall back on mismatch or link loss.

    Exit status: 0 when the fog answered at least one frame in time; 3 when every frame ran
    but the fog never did (no fog, wrong key, overloaded); 2 for bad input or a refusal
    before the first frame."""
    from branchguard.engine import load_model
    from branchguard.protocol.crypto import load_key
    from branchguard.runtime.edge import EdgeConfig, EdgeRuntime
    from branchguard.runtime.report import RunReport
    from branchguard.sim.sources import dataset_frames, lab_frames, open_dataset, synth_sequence

    _check_edge_numbers(frames, seed, fps, max_payload, threads)
    host, port = parse_hostport(fog)
    resolve_host(host, port, f"--fog {fog}")
    dataset = None if source in ("synth", "lab") else open_dataset(source)
    if loop and dataset is None:
        raise BranchguardError(f"--loop replays a dataset file; --source {source} is endless")
    if backend is not None:
        backends.get(backend)                     # one line naming the choices
    qm = load_model(model)
    if backend is None:
        from branchguard.engine import fastest_cpu_backend

        backend = fastest_cpu_backend(qm, threads)
    cfg = EdgeConfig(host, port, verify, deadline_ms, on_alarm, recovery_frames,
                     load_key(key_file) if key_file else None, backend, max_payload=max_payload,
                     threads=threads, transport=transport)
    cfg.check(qm)
    recorder = None
    if record is not None:
        from branchguard.sim.record import Recorder, check_path

        check_path(record)
        recorder = Recorder(record)
    report = RunReport(json_out)  # opens the file now: a bad path fails before any frame
    logging.basicConfig(level=logging.WARNING, stream=sys.stderr,
                        format="branchguard edge: %(message)s")
    edge = EdgeRuntime(qm, cfg)
    _first_connect(edge, report, fog, on_alarm)
    src = dataset_frames(dataset, frames, loop) if dataset is not None else \
        (lab_frames if source == "lab" else synth_sequence)(frames, seed)
    summary = _edge_frames(edge, src, report, recorder, fps, jsonl)
    if not jsonl:
        print(f"{summary['frames']} frames: {summary['fog_frames']} from the fog, "
              f"{summary['mismatches']} mismatches, {summary['declined']} declined, "
              f"{summary['reconnects']} reconnects")
    if not summary["fog_usable"]:
        reasons = ", ".join(f"{n} {why}" for why, n in edge.stats.errors.most_common(3))
        print(f"error: the fog at {fog} never answered a frame in time ({reasons})",
              file=sys.stderr)
        raise typer.Exit(3)
