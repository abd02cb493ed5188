"""Pose predictors for the closed-loop flight: one interface, three plug-ins (docs/flight.md).

``start(out)`` (the flight's output folder), then per captured image
``predict(image, truth, t) -> Prediction`` (the pose or None, where it came from, the trust
state, its latency in simulated seconds), and
``set_attack(on)`` / ``close()``. ``needs_image`` says whether the flight must render the
camera for it (mocap needs none).

- ``mocap``: the true relative pose at capture time plus Gaussian noise (the paper's
  perfect predictor), 100 Hz, 10 ms latency.
- ``frontnet``: the .bgm's integer fallback (PULP-Frontnet) through the engine, on the
  drone: latency = its time on the device profile.
- ``mbv2``: the split system for real: the EdgeRuntime (trunk, K verified branches, head,
  trust monitor, fallback or hover) and a fog server process on loopback; the fog can be
  malicious and the link attacked (an attack proxy in between), in plain or authenticated
  mode.
"""

from __future__ import annotations

import os
import signal
import time
from dataclasses import dataclass

import numpy as np

from branchguard.errors import BranchguardError

PREDICTORS = ("mocap", "frontnet", "mbv2")
MOCAP_NOISE = (0.01, 0.01, 0.01, 0.02)     # sd of x, y, z (m) and phi (rad)
# With model timing a slow or busy host must not change the flight: the edge waits this long
# (wall clock) for a reply and the fog's budget is the same, so only a lost link or an attack
# makes a frame late. A delay attack acts in wall clock, so it keeps --deadline-ms.
HOST_WAIT_MS = 2000.0


@dataclass
class Prediction:
    pose: np.ndarray | None
    source: str                   # mocap, fallback (Frontnet), fog, hover
    trust: str                    # TRUSTED, ALARM, RECOVERING, LINK_LOST (mbv2); "" otherwise
    latency_s: float
    verified: list | None = None
    error: str = ""
    host_ms: float = 0.0          # wall-clock time this host took


class Mocap:
    name, needs_image = "mocap", False

    def __init__(self, seed: int):
        from branchguard.flightsim.timing import MOCAP_PERIOD_S

        self.rng = np.random.default_rng([0x30CA9, seed])
        self.period = MOCAP_PERIOD_S

    def start(self, out: str) -> None:
        pass

    def describe_timing(self) -> dict:
        return {"period_ms": 1000 * self.period, "latency_ms": 1000 * self.period}

    def predict(self, image, truth, t) -> Prediction:
        pose = np.asarray(truth, dtype=np.float64) + self.rng.normal(0.0, MOCAP_NOISE)
        return Prediction(pose, "mocap", "", self.period)

    def set_attack(self, on: bool) -> None:
        raise BranchguardError("attacks act on the split system: use --predictor mbv2")

    def close(self) -> None:
        pass


class Frontnet:
    name, needs_image = "frontnet", True

    def __init__(self, model_path: str, timing: str, device: str):
        from branchguard.engine import Engine, fastest_cpu_backend, load_model
        from branchguard.flightsim.timing import frontnet_seconds

        self.model = load_model(model_path)
        if self.model.fallback is None:
            raise BranchguardError(f"{model_path}: the model file has no fallback (Frontnet)")
        self.engine = Engine(self.model, fastest_cpu_backend(self.model), threads=1)
        self.engine.warm_up()
        self.timing = timing
        self.onboard_s = frontnet_seconds(self.model, device)
        self.device = device

    def start(self, out: str) -> None:
        pass

    def describe_timing(self) -> dict:
        return {"device": self.device, "frontnet_ms": round(1000 * self.onboard_s, 3)}

    def predict(self, image, truth, t) -> Prediction:
        t0 = time.perf_counter()
        pose, _ = self.model.read(self.engine.fallback(image[None])[0], fallback=True)
        host = time.perf_counter() - t0
        latency = host if self.timing == "host" else self.onboard_s
        return Prediction(None if pose is None else np.asarray(pose, dtype=np.float64),
                          "fallback", "", latency,
                          host_ms=1000 * host)

    def set_attack(self, on: bool) -> None:
        raise BranchguardError("attacks act on the split system: use --predictor mbv2")

    def close(self) -> None:
        pass


@dataclass
class SplitOptions:
    verify: int = 1
    on_alarm: str = "fallback"
    deadline_ms: float = 250.0
    recovery_frames: int = 30
    key_file: str | None = None
    attack: str | None = None        # attack mode, switched on and off by the flight
    attack_via: str = "fog"          # fog (a compromised fog) or proxy (a man in the middle)
    attack_settings: tuple = ()
    device: str = "gap8"
    link: str = "aideck-wifi"
    fog_backend: str | None = None   # the fog's --backend (None: its default, the fastest)


class SplitMbv2:
    """The edge runtime in this process; the fog (and the attack proxy) as processes."""

    name, needs_image = "mbv2", True

    def __init__(self, model_path: str, timing: str, opts: SplitOptions):
        from branchguard.engine import load_model
        from branchguard.flightsim.timing import split_timing

        self.model_path, self.timing, self.opts = model_path, timing, opts
        self.model = load_model(model_path)
        self.split = split_timing(self.model, opts.verify, opts.device, opts.link)
        self.fog = self.proxy = self.edge = None
        self.problems: list[str] = []
        self._switches = 0

    def describe_timing(self) -> dict:
        return self.split.as_dict()

    def start(self, out: str) -> None:
        """Start the fog (and the attack proxy) with their logs in the flight's folder."""
        from branchguard.protocol.crypto import load_key
        from branchguard.runtime.edge import EdgeConfig, EdgeRuntime
        from branchguard.sim.launch import ServerProcess, fog_process

        o = self.opts
        work = out
        key_args = ["--key-file", o.key_file] if o.key_file else []
        wait_ms = self._host_wait_ms()
        fog_args = [*key_args, "--threads", "1", "--budget-ms", f"{wait_ms:g}"]
        if o.fog_backend:
            fog_args += ["--backend", o.fog_backend]
        if o.attack and o.attack_via == "fog":
            fog_args += ["--malicious", o.attack, "--attack-switch"]
            for s in o.attack_settings:
                fog_args += ["--set", s]
        self.fog = fog_process(self.model_path, work, *fog_args)
        port = self.fog.port
        if o.attack and o.attack_via == "proxy":
            args = ["attack", "proxy", "--listen", "127.0.0.1:0", "--upstream",
                    f"127.0.0.1:{self.fog.port}", "--mode", o.attack, "--model",
                    self.model_path, "--attack-switch"]
            for s in o.attack_settings:
                args += ["--set", s]
            self.proxy = ServerProcess(args, work, "proxy")
            port = self.proxy.port
        cfg = EdgeConfig(port=port, verify=o.verify, deadline_ms=wait_ms,
                         on_alarm=o.on_alarm, recovery_frames=o.recovery_frames,
                         key=load_key(o.key_file) if o.key_file else None,
                         backend=_edge_backend(self.model), name="flight")
        self.edge = EdgeRuntime(self.model, cfg, on_problem=self.problems.append)

    def _host_wait_ms(self) -> float:
        """The edge's wall-clock deadline and the fog's budget (see HOST_WAIT_MS)."""
        if self.timing == "host" or self.opts.attack == "delay":
            return self.opts.deadline_ms
        return max(self.opts.deadline_ms, HOST_WAIT_MS)

    def set_attack(self, on: bool) -> None:
        """Flip the attacker's switch and wait until it has seen it (no frame is in flight:
        the flight calls this between frames), so the attack window is exact in sim time."""
        target = self.proxy if self.proxy is not None else self.fog
        if not self.opts.attack:
            return
        self._switches += 1
        os.kill(target.proc.pid, signal.SIGUSR1 if on else signal.SIGUSR2)
        target.wait_count("attack", self._switches, timeout=15.0)

    def predict(self, image, truth, t) -> Prediction:
        rec = self.edge.step(image, truth)
        host = rec.ms.get("e2e", 0.0) / 1000
        if self.timing == "host":
            latency = host
        else:
            late = rec.error.startswith("late")
            sent = "tx" in rec.ms
            latency = self.split.latency(rec.source, rec.link or not late, sent,
                                         self.opts.deadline_ms / 1000)
        pose = None if rec.pose is None else np.asarray(rec.pose, dtype=np.float64)
        return Prediction(pose, rec.source, rec.state, latency, rec.verified, rec.error,
                          1000 * host)

    def report(self) -> dict:
        e = self.edge
        if e is None:
            return {}
        s = e.stats
        return {"frames": e.frames, "timely": s.timely, "declined": s.declined, "late": s.late,
                "reconnects": s.reconnects, "auth_failures": s.auth_failures,
                "refusals": dict(s.refusals), "problems": self.problems}

    def close(self) -> None:
        if self.edge is not None:
            self.edge.close()
        for server in (self.proxy, self.fog):
            if server is not None:
                server.stop()


def _edge_backend(model) -> str:
    from branchguard.engine import fastest_cpu_backend

    return fastest_cpu_backend(model)


def make_predictor(name: str, model_path: str, seed: int, timing: str,
                   opts: SplitOptions) -> Mocap | Frontnet | SplitMbv2:
    if name == "mocap":
        return Mocap(seed)
    if name == "frontnet":
        return Frontnet(model_path, timing, opts.device)
    if name == "mbv2":
        return SplitMbv2(model_path, timing, opts)
    raise BranchguardError(f"--predictor must be one of {', '.join(PREDICTORS)}, got {name!r}")
