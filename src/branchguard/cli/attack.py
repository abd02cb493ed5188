"""`branchguard attack proxy`: a man in the middle between edge and fog (docs/security.md)."""

from __future__ import annotations

import contextlib
import logging
import sys

import typer

from branchguard.cli.common import check_folder, event_writer, on_ready, parse_hostport
from branchguard.errors import BranchguardError

attack_app = typer.Typer(no_args_is_help=True)


@attack_app.command("proxy")
def proxy(
    listen: str = typer.Option("127.0.0.1:5006", help="Where edges connect (HOST:PORT)."),
    upstream: str = typer.Option("127.0.0.1:5005", help="The real fog (HOST:PORT)."),
    mode: str = typer.Option(..., help="tamper-one, tamper-all, targeted, replay, reorder, "
                                       "stale, delay, drop or garbage."),
    from_frame: int = typer.Option(1, help="First attacked frame (reply seq)."),
    to_frame: int | None = typer.Option(None, help="First frame after the attack (default: "
                                                   "never stops)."),
    model: str | None = typer.Option(None, help="The model (.bgm): needed by targeted."),
    set_: list[str] = typer.Option([], "--set", help="Attack parameter KEY=VALUE, repeatable: "
                                                     "branch, magnitude, target_x, replay_lag, "
                                                     "delay_ms, jitter_ms, drop_fraction, "
                                                     "garbage, seed."),
    attack_switch: bool = typer.Option(False, help="Attack only between SIGUSR1 and SIGUSR2 "
                                                   "(the frame window is ignored)."),
    port_file: str | None = typer.Option(None, help="Write the bound port here."),
    events: str | None = typer.Option(None, help="Append one JSON line per event here "
                                                 "(listening, touched, attack)."),
) -> None:
    """A man in the middle between edge and fog (for your own test rigs on loopback)."""
    import asyncio

    from branchguard.attacks.proxy import MitmProxy
    from branchguard.attacks.transforms import attack_config
    from branchguard.runtime.transport import listen as listen_on

    cfg = attack_config(mode, from_frame, to_frame, set_, attack_switch)
    host, port = parse_hostport(listen, "--listen", any_port=True)
    check_folder(port_file, "--port-file")
    check_folder(events, "--events")
    qm = None
    if model:
        from branchguard.engine import load_model

        qm = load_model(model)
    if mode in ("targeted", "tamper-one", "tamper-all") and qm is None:
        raise BranchguardError(f"--mode {mode} needs --model (the attacker knows the model)")
    upstream_addr = parse_hostport(upstream, "--upstream")
    sock = listen_on(host, port)
    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(name)s: %(message)s")
    proxy_server = MitmProxy(cfg, upstream_addr, qm, event_writer(events))
    with contextlib.suppress(KeyboardInterrupt):
        asyncio.run(proxy_server.serve(sock, on_ready(port_file)))
