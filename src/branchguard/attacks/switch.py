"""``--attack-switch``: an attack that follows signals, for experiments that turn it on and
off mid-run (the closed-loop flight, docs/flight.md). Wired by the attack itself: the
malicious fog's reply hook (its ``start``) and the proxy."""

from __future__ import annotations

import signal


def install_switch(loop, cfg, emit) -> None:
    """``--attack-switch`` (fault injection, docs/security.md): SIGUSR1 turns the attack of
    ``cfg`` (an AttackConfig) on, SIGUSR2 off; each change is an ``attack`` event
    (``--events``), so a program that flips the switch can wait until the attacker has seen
    it (the closed-loop flight does, docs/flight.md). Used by the fog and the attack proxy."""

    def flip(on: bool) -> None:
        cfg.switched_on = on
        emit("attack", active=on, mode=cfg.mode.value)

    loop.add_signal_handler(signal.SIGUSR1, flip, True)
    loop.add_signal_handler(signal.SIGUSR2, flip, False)
