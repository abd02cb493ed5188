"""Helpers several command modules share: address and path checks, the port file and the
event log of a server, number lists, seeds, the split options of a flight."""

from __future__ import annotations

import json
import os
import socket

import typer

from branchguard.errors import BranchguardError


def check_threads(threads: int) -> None:
    if threads < 1:
        raise BranchguardError(f"--threads must be at least 1, got {threads}")


def parse_hostport(value: str, option: str = "--fog", any_port: bool = False) -> tuple[str,
                                                                                      int]:
    host, _, port = value.rpartition(":")
    host = host.strip("[]")  # [::1]:5005
    lowest = 0 if any_port else 1
    if not host or not port.isdigit() or not lowest <= int(port) < 65536:
        raise BranchguardError(f"{option} {value!r}: expected HOST:PORT, e.g. 127.0.0.1:5005")
    return host, int(port)


def resolve_host(host: str, port: int, option: str) -> None:
    """Fail now, not after warm-up, on an address that cannot be resolved."""
    try:
        socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except (socket.gaierror, UnicodeError) as exc:
        raise BranchguardError(f"{option}: cannot resolve host {host!r} ({exc})") from None


def check_folder(path: str | None, option: str, create: bool = False) -> None:
    """The folder ``path`` goes into exists and is writable (``create``: make it first, as
    for an output under runs/ that a fresh clone does not have yet)."""
    if path:
        folder = os.path.dirname(os.path.abspath(path))
        if create and not os.path.isdir(folder):
            try:
                os.makedirs(folder, exist_ok=True)
            except OSError as exc:
                raise BranchguardError(f"{option} {path}: cannot create folder {folder} "
                                       f"({exc.strerror or exc})") from None
        if not os.path.isdir(folder):
            raise BranchguardError(f"{option} {path}: folder {folder} does not exist")
        if not os.access(folder, os.W_OK):
            raise BranchguardError(f"{option} {path}: folder {folder} is not writable")


def write_port_file(port_file: str, port: int) -> None:
    """Write the bound port atomically (readers never see a half-written file)."""
    tmp = port_file + ".partial"
    with open(tmp, "w") as f:
        f.write(str(port))
    os.replace(tmp, port_file)


def event_writer(path: str | None):
    """``--events``: a callable appending each event as one JSON line (flushed), or None."""
    if not path:
        return None
    f = open(path, "a", buffering=1)  # noqa: SIM115 - open for the process's lifetime
    return lambda event: f.write(json.dumps(event) + "\n")


def on_ready(port_file: str | None):
    def ready(bound: int) -> None:
        if port_file:
            write_port_file(port_file, bound)
    return ready


def check_payload(max_payload: int) -> None:
    if not 1024 <= max_payload <= 2**32 - 1:
        raise BranchguardError(f"--max-payload must be 1024..4294967295 bytes, got {max_payload}")


def parse_ints(text: str, name: str) -> list[int]:
    try:
        vals = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise BranchguardError(f"{name} must be comma-separated integers, got {text!r}") from None
    if not vals or any(v < 1 for v in vals):
        raise BranchguardError(f"{name} must list positive integers, got {text!r}")
    return vals



RESERVED_SEEDS = range(10)  # the control experiment's flights (docs/flight.md): never data


def parse_seeds(spec: str, allow_low: bool = False) -> list[int]:
    """'40', '40,41,45' or '40-49' -> seeds; one line naming the problem otherwise. Seeds
    0-9 (the control experiment's flights) only with ``allow_low``."""
    seeds: list[int] = []
    try:
        for part in spec.split(","):
            lo, sep, hi = part.strip().partition("-")
            a = int(lo)
            b = int(hi) if sep else a
            if b < a or a < 0:
                raise ValueError
            seeds += range(a, b + 1)
    except ValueError:
        raise BranchguardError(f"--seeds {spec!r}: write a seed, a list (40,41) or a range "
                               f"(40-49)") from None
    if len(seeds) != len(set(seeds)):
        raise BranchguardError(f"--seeds {spec!r}: a seed appears twice")
    taken = [] if allow_low else [s for s in seeds if s in RESERVED_SEEDS]
    if taken:
        raise BranchguardError(f"--seeds {spec!r}: seeds 0-9 are the control experiment's "
                               f"flights ({taken[0]} is one); data flights use 10 and above")
    return seeds


def split_options(verify, on_alarm, deadline_ms, recovery_frames, key_file, attack, attack_via,
           set_, device, link):
    from branchguard.flightsim.predictors import SplitOptions

    return SplitOptions(verify=verify, on_alarm=on_alarm, deadline_ms=deadline_ms,
                        recovery_frames=recovery_frames, key_file=key_file, attack=attack,
                        attack_via=attack_via, attack_settings=tuple(set_), device=device,
                        link=link)


def warn_fog_share(share: float | None, what: str) -> None:
    from branchguard.experiments.flight import FOG_SHARE_MIN

    if share is not None and share < FOG_SHARE_MIN:
        typer.echo(f"warning: only {100 * share:.0f} % of {what}'s poses came from the fog; it "
                   "flew mostly on the fallback or hovered: not a split flight", err=True)
