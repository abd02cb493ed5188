"""`branchguard fog serve` and `branchguard edge run`."""

from __future__ import annotations

import json
import logging
import os
import sys

import typer

from branchguard.errors import BranchguardError

BACKEND_HELP = ("Engine backend: fast (NumPy), int8 (fastest on a CPU; needs torch and "
                "numba), torch (CPU or CUDA) or reference.")

fog_app = typer.Typer(no_args_is_help=True)
edge_app = typer.Typer(no_args_is_help=True)


def _limit_threads(threads: int) -> None:
    """Cap BLAS/OpenMP and torch threads: edge and fog often share a machine's few cores, and
    oversubscribed BLAS threads that spin-wait are measured here to slow GEMMs 100-fold."""
    from threadpoolctl import threadpool_limits

    if threads < 1:
        raise BranchguardError(f"--threads must be at least 1, got {threads}")
    threadpool_limits(threads)
    if "torch" in sys.modules:
        sys.modules["torch"].set_num_threads(threads)


def _parse_hostport(value: str, option: str = "--fog", any_port: bool = False) -> tuple[str,
                                                                                      int]:
    host, _, port = value.rpartition(":")
    lowest = 0 if any_port else 1
    if not host or not port.isdigit() or not lowest <= int(port) < 65536:
        raise BranchguardError(f"{option} {value!r}: expected HOST:PORT, e.g. 127.0.0.1:5005")
    return host, int(port)


@fog_app.command("serve")
def fog_serve(
    model: str = typer.Option(..., help="Integer model file (.bgm)."),
    host: str = typer.Option("127.0.0.1", help="Address to listen on."),
    port: int = typer.Option(5005, help="TCP port (0: any free port)."),
    key_file: str | None = typer.Option(None, help="Pre-shared key: authenticated mode only."),
    backend: str = typer.Option("fast", help=BACKEND_HELP),
    max_batch: int = typer.Option(16, help="Most trunk tensors computed in one batch."),
    tamper_branch: int | None = typer.Option(None, help="Fault injection: alter this branch "
                                                        "of every reply (-1: a random one)."),
    tamper_from: int = typer.Option(1, help="Fault injection starts at this frame (seq)."),
    tamper_to: int = typer.Option(0, help="...and stops before this frame (0: never)."),
    port_file: str | None = typer.Option(None, help="Write the bound port here once listening."),
    threads: int = typer.Option(1, help="Compute threads (BLAS, torch)."),
    malicious: str | None = typer.Option(None, help="Act as a compromised fog with this attack "
                                                    "mode (docs/security.md)."),
    from_frame: int = typer.Option(1, help="--malicious: first attacked frame."),
    to_frame: int = typer.Option(0, help="--malicious: first frame after the attack (0 never)."),
    set_: list[str] = typer.Option([], "--set", help="--malicious: attack parameter KEY=VALUE "
                                                     "(repeatable)."),
) -> None:
    """Serve all branches to edges over TCP (SIGINT/SIGTERM stop it cleanly)."""
    import asyncio

    from branchguard.engine import load_model
    from branchguard.protocol.crypto import load_key
    from branchguard.runtime.fog import FogServer, Tamper

    if not 0 <= port < 65536:
        raise BranchguardError(f"--port must be 0..65535, got {port}")
    if max_batch < 1:
        raise BranchguardError(f"--max-batch must be at least 1, got {max_batch}")
    qm = load_model(model)
    if tamper_branch is not None and not -1 <= tamper_branch < qm.num_branches:
        raise BranchguardError(f"--tamper-branch must be -1..{qm.num_branches - 1}")
    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(name)s: %(message)s")
    tamper = None if tamper_branch is None else Tamper(tamper_branch, tamper_from, tamper_to)
    attack = None
    if malicious:
        from branchguard.attacks.transforms import attack_config

        attack = attack_config(malicious, from_frame, to_frame, set_)
    server = FogServer(qm, backend, load_key(key_file) if key_file else None, tamper, max_batch,
                       malicious=attack)
    _limit_threads(threads)

    def ready(bound: int) -> None:
        if port_file:
            tmp = port_file + ".partial"
            with open(tmp, "w") as f:
                f.write(str(bound))
            os.replace(tmp, port_file)

    asyncio.run(server.serve(host, port, ready))


@edge_app.command("run")
def edge_run(
    model: str = typer.Option(..., help="Integer model file (.bgm), the same as the fog's."),
    fog: str = typer.Option("127.0.0.1:5005", help="Fog address HOST:PORT."),
    source: str = typer.Option("synth", help="synth (rendered follow-me sequence) or a "
                                             "dataset file."),
    frames: int = typer.Option(300, help="Frames to process."),
    verify: int = typer.Option(1, help="Branches recomputed and compared per frame (K)."),
    deadline_ms: float = typer.Option(250.0, help="A later reply counts as link loss."),
    on_alarm: str = typer.Option("fallback", help="fallback (onboard Frontnet) or hover."),
    recovery_frames: int = typer.Option(30, help="Verified frames before trust returns."),
    key_file: str | None = typer.Option(None, help="Pre-shared key: authenticated mode."),
    seed: int = typer.Option(0, help="Seed of the synthetic sequence."),
    json_out: str | None = typer.Option(None, "--json", help="Write every frame record here."),
    jsonl: bool = typer.Option(False, help="Print one JSON line per frame on stdout."),
    backend: str = typer.Option("fast", help=BACKEND_HELP),
    threads: int = typer.Option(1, help="Compute threads (BLAS, torch)."),
) -> None:
    """Run the edge: verify the fog on random branches, fall back on mismatch or link loss."""
    from branchguard.engine import load_model
    from branchguard.protocol.crypto import load_key
    from branchguard.runtime.edge import EdgeConfig, EdgeRuntime, record_dict
    from branchguard.runtime.sources import dataset_frames, synth_sequence

    if frames < 1:
        raise BranchguardError(f"--frames must be at least 1, got {frames}")
    host, port = _parse_hostport(fog)
    qm = load_model(model)
    cfg = EdgeConfig(host, port, verify, deadline_ms, on_alarm, recovery_frames,
                     load_key(key_file) if key_file else None, backend)
    edge = EdgeRuntime(qm, cfg)
    _limit_threads(threads)
    try:
        edge.connect()
    except OSError as exc:
        print(f"fog not reachable at {fog} ({exc}); starting on the fallback", file=sys.stderr)
    src = synth_sequence(frames, seed) if source == "synth" else dataset_frames(source, frames)
    records = []
    try:
        for image, truth in src:
            rec = record_dict(edge.step(image, truth))
            records.append(rec)
            if jsonl:
                print(json.dumps(rec), flush=True)
    finally:
        edge.close()
    if json_out:
        with open(json_out, "w") as f:
            json.dump({"frames": records, "reconnects": edge.reconnects}, f)
    if not jsonl:
        fog_frames = sum(r["source"] == "fog" for r in records)
        alarms = sum(r["match"] is False for r in records)
        print(f"{len(records)} frames: {fog_frames} from the fog, {alarms} mismatches, "
              f"{edge.reconnects} reconnects")
